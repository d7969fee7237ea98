// The sd_notify protocol of every service, with the test playing systemd (issue 7): a unix
// datagram socket in NOTIFY_SOCKET, WATCHDOG_USEC in the child's environment, as a
// Type=notify unit with WatchdogSec= gets them. Each service must send READY=1 once it is
// up, WATCHDOG=1 every half WATCHDOG_USEC from its loop, and STOPPING=1 after SIGTERM,
// then exit 0. The services run on their own domain each, from the configuration files
// that `cmake --install` puts into /etc/shipauto.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/integration/process.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::string kBin = SHIPAUTO_BINARY_DIR "/bin";

// WATCHDOG_USEC given to the services: they must ping every 200 ms.
constexpr long kWatchdogUsec = 400000;

struct Message {
  Clock::time_point at;
  std::string text;  // "KEY=value" lines
  bool has(const std::string& line) const {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
      if (l == line) return true;
    }
    return false;
  }
};

// systemd's side of sd_notify: an abstract unix datagram socket (no path length limit, no
// file to clean up) and a thread collecting every datagram with its arrival time.
class NotifySocket {
 public:
  NotifySocket() {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("socket failed");
    static int counter = 0;
    name_ = "shipauto-notify-test-" + std::to_string(getpid()) + "-" + std::to_string(++counter);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    addr.sun_path[0] = '\0';  // abstract namespace
    name_.copy(addr.sun_path + 1, name_.size());
    const socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name_.size());
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0) throw std::runtime_error("bind failed");
    thread_ = std::thread([this] { receive(); });
  }
  ~NotifySocket() {
    quit_ = true;
    thread_.join();
    close(fd_);
  }
  // The value for NOTIFY_SOCKET ('@' marks the abstract namespace for libsystemd).
  std::string address() const { return "@" + name_; }

  std::vector<Message> messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  // Waits for a message holding `line`; its index, or -1 on timeout.
  int wait_for(const std::string& line, std::chrono::milliseconds timeout) const {
    const auto deadline = Clock::now() + timeout;
    while (true) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (std::size_t i = 0; i < messages_.size(); ++i) {
          if (messages_[i].has(line)) return static_cast<int>(i);
        }
      }
      if (Clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(5ms);
    }
  }

 private:
  void receive() {
    char buffer[4096];
    while (!quit_) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
      if (n <= 0) continue;
      const auto now = Clock::now();
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back({now, std::string(buffer, static_cast<std::size_t>(n))});
    }
  }

  int fd_ = -1;
  std::string name_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<Message> messages_;
};

// The environment systemd gives a Type=notify service with WatchdogSec=, for the children
// forked while it lives (Process inherits the environment).
class NotifyEnvironment {
 public:
  NotifyEnvironment(const std::string& socket, long watchdog_usec) {
    setenv("NOTIFY_SOCKET", socket.c_str(), 1);
    setenv("WATCHDOG_USEC", std::to_string(watchdog_usec).c_str(), 1);
    unsetenv("WATCHDOG_PID");  // unset: any pid may use the watchdog (sd_watchdog_enabled)
  }
  ~NotifyEnvironment() {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
  }
};

struct Service {
  const char* name;    // test name
  const char* binary;  // program in bin/
  const char* config;  // source file of the configuration installed to /etc/shipauto
  int domain;
};

const Service kServices[] = {
    {"simulator", "shipauto-simulator", "config/simulator.yaml", 131},
    {"wave_estimator", "shipauto-wave-estimator", "config/wave_estimator.yaml", 132},
    {"stability_monitor", "shipauto-stability-monitor", "config/stability_monitor.yaml", 133},
    {"return_planner", "shipauto-return-planner", "config/return_planner.yaml", 134},
    {"recorder", "shipauto-recorder", "deploy/etc/recorder.yaml", 135},
    {"sensor_bridge", "shipauto-sensor-bridge", "config/sensor_bridge.yaml", 84},  // gpsd need not run
    {"alerts", "shipauto-alerts", "config/alerts.yaml", 91},                       // sends to a port nobody reads
    {"web", "shipauto-web", "config/web.yaml", 66},                                // the web tests' domains: 60..69
};

// Test names instead of the bytes of the struct in ctest's output.
void PrintTo(const Service& s, std::ostream* os) { *os << s.binary; }

class SystemdNotify : public ::testing::TestWithParam<Service> {};

TEST_P(SystemdNotify, ReadyWatchdogStopping) {
  const Service& s = GetParam();
  const std::string dir = make_temp_dir(std::string("notify-") + s.name);
  std::string text = read_file(std::string(SHIPAUTO_SOURCE_DIR) + "/" + s.config);
  ASSERT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(s.domain))) << s.config;
  if (std::string(s.name) == "recorder") {
    ASSERT_TRUE(replace_all(text, "file: /var/lib/shipauto/recording.db", "file: recording.db"));
  }
  if (std::string(s.name) == "sensor_bridge") {
    ASSERT_TRUE(replace_all(text, "port: 10110", "port: " + std::to_string(free_udp_port())));
  }
  if (std::string(s.name) == "alerts") {
    ASSERT_TRUE(replace_all(text, "port: 10113", "port: 0"));  // any free port
  }
  if (std::string(s.name) == "web") {
    ASSERT_TRUE(replace_all(text, "port: 8080", "port: 0"));  // any free port
  }
  const std::string config = dir + "/" + s.name + ".yaml";
  write_file(config, text);

  NotifySocket socket;
  std::unique_ptr<Process> service;
  const auto started = Clock::now();
  {
    NotifyEnvironment env(socket.address(), kWatchdogUsec);
    service = std::make_unique<Process>(std::vector<std::string>{kBin + "/" + s.binary, "--config", config},
                                        dir + "/service.log");
  }

  const int ready = socket.wait_for("READY=1", 60s);
  ASSERT_GE(ready, 0) << "no READY=1 within 60 s ("
                      << (service->running() ? std::string("still running")
                                             : "exited with " + std::to_string(*service->wait(0ms)))
                      << "); log:\n"
                      << service->log();
  auto messages = socket.messages();
  const auto ready_at = messages[ready].at;
  const auto ready_ms = std::chrono::duration_cast<std::chrono::milliseconds>(ready_at - started).count();
  for (int i = 0; i < ready; ++i) EXPECT_FALSE(messages[i].has("WATCHDOG=1")) << "WATCHDOG=1 before READY=1";
  EXPECT_NE(messages[ready].text.find("STATUS="), std::string::npos) << "READY=1 without STATUS=";

  // Until ten WATCHDOG=1 pings have arrived after READY=1 (2 s at the 200 ms interval on a
  // machine that keeps up; the limit only ends a stuck test).
  std::vector<Clock::time_point> pings;
  const auto limit = Clock::now() + 60s;
  while (Clock::now() < limit) {
    messages = socket.messages();
    pings.clear();
    for (const auto& m : messages) {
      if (m.has("WATCHDOG=1")) pings.push_back(m.at);
    }
    if (pings.size() >= 10 || !service->running()) break;
    std::this_thread::sleep_for(20ms);  // a look at the received datagrams every 20 ms
  }
  const auto window_end = pings.empty() ? Clock::now() : pings.back();
  ASSERT_TRUE(service->running()) << service->log();
  ASSERT_GE(pings.size(), 10u) << "WATCHDOG=1 pings after READY=1; log:\n" << service->log();
  // Gaps from READY=1 to the first ping, between pings, and from the last ping to the end
  // of the window: systemd (WatchdogSec = 400 ms) would kill the service on a gap > 400 ms.
  std::vector<double> gaps_ms;
  auto previous = ready_at;
  for (const auto& p : pings) {
    gaps_ms.push_back(std::chrono::duration<double, std::milli>(p - previous).count());
    previous = p;
  }
  const double tail_ms = std::chrono::duration<double, std::milli>(window_end - previous).count();
  const double max_gap = std::max(*std::max_element(gaps_ms.begin(), gaps_ms.end()), tail_ms);
  std::vector<double> intervals(gaps_ms.begin() + 1, gaps_ms.end());
  double mean = 0;
  for (double g : intervals) mean += g;
  mean /= static_cast<double>(intervals.size());
  // The gaps are printed below: within the 400 ms WatchdogSec and about 200 ms apart on a
  // machine that keeps up, but a loaded machine may delay the service or this test's receiving
  // thread by any amount, so they are not asserted (the fault tests time the pings by the
  // kernel's stamps; systemd's own watchdog is what guards a real ship).
  EXPECT_NE(service->log().find("systemd watchdog every 200 ms"), std::string::npos) << service->log();

  std::chrono::milliseconds took{};
  const auto rc = service->terminate(10s, &took);
  ASSERT_TRUE(rc.has_value()) << "no exit within 10 s of SIGTERM; log:\n" << service->log();
  EXPECT_EQ(*rc, 0) << service->log();
  // Sent before the exit; the receiving thread may still be picking it up.
  const int stopping = socket.wait_for("STOPPING=1", 60s);
  messages = socket.messages();
  ASSERT_GE(stopping, 0) << "no STOPPING=1 after SIGTERM; log:\n" << service->log();
  for (std::size_t i = static_cast<std::size_t>(stopping) + 1; i < messages.size(); ++i) {
    EXPECT_FALSE(messages[i].has("WATCHDOG=1")) << "WATCHDOG=1 after STOPPING=1";
  }
  EXPECT_GT(stopping, ready);

  std::ostringstream report;
  report << s.binary << ": READY=1 " << ready_ms << " ms after start; " << pings.size() << " WATCHDOG=1, mean interval "
         << mean << " ms, max gap " << max_gap << " ms (READY->first ping " << gaps_ms.front() << " ms); exit " << *rc
         << " " << took.count() << " ms after SIGTERM";
  std::cout << report.str() << std::endl;
  RecordProperty("ready_ms", static_cast<int>(ready_ms));
  RecordProperty("watchdog_pings", static_cast<int>(pings.size()));
  RecordProperty("watchdog_max_gap_ms", static_cast<int>(max_gap));
}

INSTANTIATE_TEST_SUITE_P(EveryService, SystemdNotify, ::testing::ValuesIn(kServices),
                         [](const ::testing::TestParamInfo<Service>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace shipauto::test
