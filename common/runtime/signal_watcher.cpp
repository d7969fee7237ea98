#include "common/runtime/signal_watcher.hpp"

#include <csignal>

namespace shipauto::runtime {

namespace {
// SIGUSR2 only ends the watcher thread (sent by the destructor).
sigset_t watched_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGUSR2);
  return set;
}
}  // namespace

SignalWatcher::SignalWatcher(std::function<void(const char*)> on_signal) : on_signal_(std::move(on_signal)) {
  std::signal(SIGPIPE, SIG_IGN);
  sigset_t set = watched_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] {
    sigset_t waited = watched_signals();
    while (!quit_) {
      int sig = 0;
      if (sigwait(&waited, &sig) != 0) continue;
      if (sig == SIGUSR2) {
        if (quit_) break;
        continue;
      }
      on_signal_(sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP");
    }
  });
}

SignalWatcher::~SignalWatcher() {
  quit_ = true;
  pthread_kill(thread_.native_handle(), SIGUSR2);
  thread_.join();
}

}  // namespace shipauto::runtime
