#pragma once

#include <pthread.h>

#include <atomic>
#include <functional>
#include <thread>

namespace shipauto::runtime {

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread (and so in every thread created
// after it: construct it before any DDS entity) and waits for them with sigwait on a
// thread of its own, which calls `on_signal` with the signal's name. SIGPIPE is ignored.
class SignalWatcher {
 public:
  explicit SignalWatcher(std::function<void(const char* signal_name)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

 private:
  std::function<void(const char*)> on_signal_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace shipauto::runtime
