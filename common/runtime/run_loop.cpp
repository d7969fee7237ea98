#include "common/runtime/run_loop.hpp"

#include <spdlog/spdlog.h>

#include "common/runtime/systemd_notifier.hpp"

namespace shipauto::runtime {

void RunLoop::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
  }
  cv_.notify_one();
}

void RunLoop::request_stop(const std::string& reason, bool failure) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stop_) reason_ = reason;
    if (failure) failed_ = true;
    stop_ = true;
    woken_ = true;
  }
  cv_.notify_one();
}

std::string RunLoop::stop_reason() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reason_;
}

void RunLoop::run(const Handlers& handlers, SystemdNotifier& notifier) {
  using Clock = std::chrono::steady_clock;
  auto next_tick = Clock::now();
  auto next_watchdog = Clock::now();
  const auto watchdog = notifier.watchdog_interval();
  while (!stop_) {
    try {
      const auto now = Clock::now();
      if (watchdog.count() > 0 && now >= next_watchdog) {
        notifier.watchdog();
        next_watchdog = now + watchdog;
      }
      if (handlers.on_wake) handlers.on_wake();
      if (now >= next_tick) {
        if (handlers.on_tick) handlers.on_tick();
        next_tick += handlers.tick_period;
        // After a stall, do not fire a burst of ticks to catch up.
        if (next_tick < now) next_tick = now + handlers.tick_period;
      }
    } catch (const std::exception& e) {
      spdlog::critical("stopping after an unexpected error in the service loop: {}", e.what());
      request_stop(e.what(), true);
      break;
    }
    auto until = next_tick;
    if (watchdog.count() > 0 && next_watchdog < until) until = next_watchdog;
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_until(lock, until, [this] { return woken_; });
    woken_ = false;
  }
}

}  // namespace shipauto::runtime
