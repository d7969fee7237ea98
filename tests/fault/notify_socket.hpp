#pragma once

// systemd's side of sd_notify for the fault tests: an abstract unix datagram socket whose
// datagrams carry the kernel's send time (SO_TIMESTAMPNS, CLOCK_REALTIME). With the kernel's
// time, "no WATCHDOG=1 while the process was stopped" is a comparison of two clock readings,
// not a guess about how late the test's receiving thread ran on a loaded machine; and the
// sender's pid (SO_PASSCRED), as systemd attributes messages, so that a datagram a killed
// instance sent just before it died is never taken for its successor's.
// (tests/deploy/systemd_notify_test.cpp has the same protocol with user-space arrival times.)

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace shipauto::test {

// CLOCK_REALTIME in ns: the clock SO_TIMESTAMPNS uses.
inline std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

struct NotifyMessage {
  std::int64_t sent_ns;  // kernel timestamp (CLOCK_REALTIME) of the datagram
  std::string text;      // "KEY=value" lines
  bool kernel_time;      // false: no timestamp came with it, sent_ns is the arrival time
  pid_t pid;             // sender (SCM_CREDENTIALS), -1 if none came
  bool has(const std::string& line) const {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
      if (l == line) return true;
    }
    return false;
  }
};

class NotifySocket {
 public:
  NotifySocket() {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("socket failed");
    const int on = 1;
    if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0) {
      throw std::runtime_error("SO_TIMESTAMPNS failed");
    }
    if (setsockopt(fd_, SOL_SOCKET, SO_PASSCRED, &on, sizeof(on)) != 0) throw std::runtime_error("SO_PASSCRED failed");
    static std::atomic<int> counter{0};
    name_ = "shipauto-fault-notify-" + std::to_string(getpid()) + "-" + std::to_string(++counter);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    addr.sun_path[0] = '\0';  // abstract namespace: no file to clean up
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
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  // The value for NOTIFY_SOCKET ('@': abstract namespace, as libsystemd reads it).
  std::string address() const { return "@" + name_; }

  std::vector<NotifyMessage> messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  std::size_t count(const std::string& line) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& m : messages_) n += m.has(line) ? 1 : 0;
    return n;
  }
  // Waits for a message holding `line` (from `pid` if > 0, sent after `after_ns`); its
  // index, or -1 on timeout.
  int wait_for(const std::string& line, std::chrono::milliseconds timeout, pid_t pid = -1,
               std::int64_t after_ns = 0) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (std::size_t i = 0; i < messages_.size(); ++i) {
          const auto& m = messages_[i];
          if (m.has(line) && (pid <= 0 || m.pid == pid) && m.sent_ns > after_ns) return static_cast<int>(i);
        }
      }
      if (std::chrono::steady_clock::now() >= deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_.size();
  }

 private:
  void receive() {
    char buffer[4096];
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(ucred))];
    while (!quit_) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      iovec iov{buffer, sizeof(buffer)};
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof(control);
      const ssize_t n = recvmsg(fd_, &msg, 0);
      if (n <= 0) continue;
      std::int64_t sent = realtime_ns();  // fallback: no timestamp attached
      bool stamped = false;
      pid_t pid = -1;
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
          sent = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
          stamped = true;
        } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_CREDENTIALS) {
          ucred cred{};
          std::memcpy(&cred, CMSG_DATA(c), sizeof(cred));
          pid = cred.pid;
        }
      }
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.push_back({sent, std::string(buffer, static_cast<std::size_t>(n)), stamped, pid});
    }
  }

  int fd_ = -1;
  std::string name_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::vector<NotifyMessage> messages_;
};

}  // namespace shipauto::test
