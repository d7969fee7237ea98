#pragma once
// What the shipauto-web tests and the benchmark share: the service started as a process on
// a free port (http.port 0; the URL is read from its log), raw HTTP requests, Server-Sent
// Events clients on plain sockets (some of which never read), and the service's RSS.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>

#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"

namespace shipauto::test {

// shipauto-web with `yaml` (service:, dds:, web:, http: as the test needs; http.port 0).
class WebService {
 public:
  WebService(const std::string& name, const std::string& yaml) : dir_(make_temp_dir(name)) {
    write_file(dir_ + "/web.yaml", yaml);
    process_ = std::make_unique<Process>(
        std::vector<std::string>{SHIPAUTO_BINARY_DIR "/bin/shipauto-web", "--config", dir_ + "/web.yaml"},
        dir_ + "/web.log");
    const std::regex url(R"(bridge display on http://127\.0\.0\.1:(\d+)/)");
    eventually([&] {
      std::smatch m;
      const std::string log = process_->log();
      if (std::regex_search(log, m, url)) port_ = std::stoi(m[1]);
      return port_ > 0 || !process_->running();
    });
  }
  int port() const { return port_; }
  Process& process() { return *process_; }
  const std::string& dir() const { return dir_; }
  // Resident set of the service (kB), from /proc.
  long rss_kb() const {
    std::ifstream in("/proc/" + std::to_string(process_->pid()) + "/status");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
    }
    return -1;
  }
  int threads() const {
    std::ifstream in("/proc/" + std::to_string(process_->pid()) + "/status");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
    }
    return -1;
  }

 private:
  std::string dir_;
  std::unique_ptr<Process> process_;
  int port_ = 0;
};

inline int connect_loopback(int port, int rcvbuf = 0) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (rcvbuf > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  timeval tv{60, 0};  // a stuck server ends the test, not a hang
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}

inline bool send_all(int fd, const std::string& data) {
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::send(fd, data.data() + off, data.size() - off, MSG_NOSIGNAL);
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

// Sends `request` as is and returns the whole response (the server closes, or the
// Content-Length is reached; with `until_close`, everything until the server closes).
inline std::string raw_request(int port, const std::string& request, bool until_close = false) {
  const int fd = connect_loopback(port);
  if (fd < 0) return "";
  std::string out;
  if (send_all(fd, request)) {
    char buf[8192];
    for (;;) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
      const auto end = out.find("\r\n\r\n");
      if (end != std::string::npos && !until_close) {
        std::smatch m;
        const std::string head = out.substr(0, end);
        if (std::regex_search(head, m, std::regex("Content-Length: (\\d+)", std::regex::icase)) &&
            out.size() >= end + 4 + std::stoul(m[1])) {
          break;
        }
      }
    }
  }
  ::close(fd);
  return out;
}

// The status code of a response ("HTTP/1.1 404 Not Found" -> 404); 0 if none.
inline int status_of(const std::string& response) {
  std::smatch m;
  if (std::regex_search(response, m, std::regex("^HTTP/1\\.[01] (\\d{3})"))) return std::stoi(m[1]);
  return 0;
}

inline std::string get(int port, const std::string& path, const std::string& method = "GET",
                       const std::string& extra_headers = "") {
  return raw_request(
      port, method + " " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + extra_headers + "\r\n");
}

// The body of a response (after the header block; chunked bodies are not decoded).
inline std::string body_of(const std::string& response) {
  const auto end = response.find("\r\n\r\n");
  return end == std::string::npos ? "" : response.substr(end + 4);
}

// One /events client on a socket. A reading client counts the "event: state" messages on
// its own thread and keeps the data line of the last one; a stuck client sends the request
// and never reads (with a small receive buffer, so the server's writes back up soon).
class SseClient {
 public:
  using OnMessage = std::function<void(const std::string& data, std::chrono::steady_clock::time_point at)>;
  // `on_message` (optional) is called on the client's thread for every message.
  SseClient(int port, bool stuck, OnMessage on_message = nullptr)
      : fd_(connect_loopback(port, stuck ? 4096 : 0)), on_message_(std::move(on_message)) {
    if (fd_ < 0) return;
    if (!send_all(fd_, "GET /events HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: text/event-stream\r\n\r\n")) return;
    if (!stuck) thread_ = std::thread([this] { read_loop(); });
  }
  ~SseClient() {
    done_ = true;
    if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  long events() const { return events_.load(); }
  int status() const { return status_.load(); }
  bool closed() const { return closed_.load(); }
  std::string last_data() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_data_;
  }
  // When the last message arrived (steady clock).
  std::chrono::steady_clock::time_point last_at() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_at_;
  }

 private:
  void read_loop() {
    std::string buf;
    char chunk[16384];
    while (!done_) {
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) break;
      buf.append(chunk, static_cast<std::size_t>(n));
      if (status_ == 0 && buf.find("\r\n") != std::string::npos) status_ = status_of(buf);
      // Messages end with a blank line; each "data: " line is one JSON document.
      std::size_t pos;
      while ((pos = buf.find("event: state\ndata: ")) != std::string::npos) {
        const auto end = buf.find("\n\n", pos);
        if (end == std::string::npos) break;
        const auto now = std::chrono::steady_clock::now();
        {
          std::lock_guard<std::mutex> lock(mutex_);
          last_data_ = buf.substr(pos + 19, end - pos - 19);
          last_at_ = now;
        }
        if (on_message_) on_message_(buf.substr(pos + 19, end - pos - 19), now);
        ++events_;
        buf.erase(0, end + 2);
      }
      if (buf.size() > (1u << 20)) buf.erase(0, buf.size() - 4096);  // chunk framing only
    }
    closed_ = true;
  }
  int fd_ = -1;
  OnMessage on_message_;
  std::thread thread_;
  std::atomic<bool> done_{false}, closed_{false};
  std::atomic<long> events_{0};
  std::atomic<int> status_{0};
  mutable std::mutex mutex_;
  std::string last_data_;
  std::chrono::steady_clock::time_point last_at_{};
};

}  // namespace shipauto::test
