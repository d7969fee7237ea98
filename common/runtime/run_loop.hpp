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
  // For the input-driven modes' readers: runs on_wake at once on the calling thread (Fast
  // DDS's receive thread, from a listener) when the node is free, which saves the hand-off to
  // the loop thread (a thread wake-up, ~100 us on a loaded 2-vCPU host); when the loop thread
  // (or another listener) is inside the node, or before run() / after it ended, it only
  // wake()s the loop, which then takes the sample. Never blocks: the node lock is only tried,
  // and not even that while the loop thread waits for it (its ticks come first).
  // The handlers never run on two threads at once.
  void process_or_wake();
  void request_stop(const std::string& reason, bool failure = false);
  bool stop_requested() const { return stop_.load(); }
  bool failed() const { return failed_.load(); }
  std::string stop_reason() const;
  // True while the loop thread sleeps with nothing to do: not woken, waiting for its next tick
  // or watchdog ping. For diagnostics and for tests, which wait for it instead of sleeping.
  bool idle() const;

  // Runs until request_stop(); exceptions from handlers end the loop as a failure.
  void run(const Handlers& handlers, SystemdNotifier& notifier);

 private:
  // Held while a handler runs (loop thread or process_or_wake()): the node's state is only
  // ever touched by one thread at a time.
  std::mutex node_mutex_;
  const Handlers* handlers_ = nullptr;        // set by run() while it runs, under node_mutex_
  std::atomic<bool> loop_wants_node_{false};  // the loop thread waits for node_mutex_

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool woken_ = false;
  bool idle_ = false;  // the loop thread waits in cv_ with woken_ false
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::string reason_;
};

// A node's reader callback: process_or_wake() when `in_listener` (the input-driven modes),
// else wake() (the periodic modes keep all node work on the loop thread).
inline std::function<void()> reader_callback(RunLoop& loop, bool in_listener) {
  if (in_listener) return [&loop] { loop.process_or_wake(); };
  return [&loop] { loop.wake(); };
}

}  // namespace shipauto::runtime
