#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "services/web/config.hpp"
#include "services/web/core/limits.hpp"
#include "services/web/core/store.hpp"

namespace httplib {
class Server;
}

namespace shipauto::web {

struct HttpCounters {
  std::atomic<std::uint64_t> requests{0};
  std::atomic<std::uint64_t> refused{0};      // 405, 413, 414, 429, 431, 503
  std::atomic<std::uint64_t> not_found{0};    // 404
  std::atomic<std::uint64_t> events_sent{0};  // SSE messages
  std::atomic<std::uint64_t> overflowed{0};   // connections answered 503 on the accepting thread
};

// The read-only HTTP side: GET / and its assets (embedded), /api/state, /events (SSE). It
// only reads Store snapshots; its threads never touch DDS.
class HttpServer {
 public:
  HttpServer(const HttpSettings& settings, const DisplaySettings& display, const Store& store);
  ~HttpServer();  // stops the streams and the server, joins its threads
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int port() const { return port_; }
  std::string url() const;
  void stop();
  const HttpCounters& counters() const { return counters_; }
  std::size_t event_clients() const { return slots_.active(); }
  std::string status() const;

 private:
  void routes();
  HttpSettings settings_;
  DisplaySettings display_;
  const Store& store_;
  ClientSlots slots_;
  RateLimiter limiter_;
  HttpCounters counters_;
  std::atomic<bool> stopping_{false};
  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace shipauto::web
