#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>

namespace shipauto::runtime {

class SystemdNotifier;

// The one loop of a service: it sleeps until woken (a sample arrived, a signal came) or
// until the next tick, then lets the node process; it pings the systemd watchdog from
// here, so a stuck loop stops the pings and systemd notices.
class RunLoop {
 public:
  struct Handlers {
    std::function<void()> on_wake;  // take and process what arrived
    std::function<void()> on_tick;  // periodic work (publishing at the configured rate)
    std::chrono::nanoseconds tick_period{std::chrono::milliseconds(100)};
  };

  // Thread-safe; callable from listeners and the signal thread.
  void wake();
  void request_stop(const std::string& reason, bool failure = false);
  bool stop_requested() const { return stop_.load(); }
  bool failed() const { return failed_.load(); }
  std::string stop_reason() const;

  // Runs until request_stop(); exceptions from handlers end the loop as a failure.
  void run(const Handlers& handlers, SystemdNotifier& notifier);

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool woken_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::string reason_;
};

}  // namespace shipauto::runtime
