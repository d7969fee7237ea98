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

namespace {
// True on a thread while it runs a handler: a listener called from inside a handler (e.g. a
// write delivered to a reader of the same process) must not try the node lock it holds.
thread_local bool in_handler = false;
struct InHandler {
  InHandler() { in_handler = true; }
  ~InHandler() { in_handler = false; }
};
}  // namespace

void RunLoop::process_or_wake() {
  // The loop thread waiting for the node has priority: a burst of samples on a listener
  // must not starve the ticks (and the watchdog pings that follow them).
  if (!in_handler && !stop_ && !loop_wants_node_) {
    std::unique_lock<std::mutex> node(node_mutex_, std::try_to_lock);
    if (node.owns_lock() && handlers_ != nullptr && handlers_->on_wake && !stop_) {
      try {
        InHandler guard;
        handlers_->on_wake();
      } catch (const std::exception& e) {
        spdlog::critical("stopping after an unexpected error while processing a sample: {}", e.what());
        node.unlock();
        request_stop(e.what(), true);
      }
      return;
    }
  }
  wake();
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

bool RunLoop::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return idle_ && !woken_;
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
  {
    std::lock_guard<std::mutex> node(node_mutex_);
    handlers_ = &handlers;
  }
  while (!stop_) {
    try {
      const auto now = Clock::now();
      if (watchdog.count() > 0 && now >= next_watchdog) {
        notifier.watchdog();
        next_watchdog = now + watchdog;
      }
      loop_wants_node_ = true;
      std::lock_guard<std::mutex> node(node_mutex_);
      loop_wants_node_ = false;
      InHandler guard;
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
    idle_ = true;
    cv_.wait_until(lock, until, [this] { return woken_; });
    idle_ = false;
    woken_ = false;
  }
  // From here on no handler runs on a listener's thread: the caller stops and deletes the node.
  std::lock_guard<std::mutex> node(node_mutex_);
  handlers_ = nullptr;
}

}  // namespace shipauto::runtime
