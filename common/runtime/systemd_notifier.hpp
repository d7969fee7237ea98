#pragma once

#include <chrono>
#include <string>

namespace shipauto::runtime {

// sd_notify through libsystemd: READY=1 once the DDS entities exist, WATCHDOG=1 from the
// run loop, STOPPING=1 on shutdown, STATUS= for `systemctl status`. Without NOTIFY_SOCKET
// every call is a no-op.
class SystemdNotifier {
 public:
  SystemdNotifier();
  void ready(const std::string& status);
  void watchdog();
  void stopping(const std::string& status);
  void status(const std::string& status);
  // Half of WATCHDOG_USEC, or zero when systemd asks for no watchdog.
  std::chrono::microseconds watchdog_interval() const { return interval_; }

 private:
  std::chrono::microseconds interval_{0};
};

}  // namespace shipauto::runtime
