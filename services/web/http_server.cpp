#include "services/web/http_server.hpp"

#include <fmt/format.h>
#include <httplib.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "services/web/assets.hpp"
#include "services/web/core/state_json.hpp"

namespace shipauto::web {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kSendBufferBytes = 32 * 1024;  // per connection (the kernel doubles it)

SteadyNs steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// Set while a connection is handled on the accepting thread because the queue was full:
// the pre-routing handler then answers 503 at once.
thread_local bool t_overflow = false;

// httplib's connections run on this pool: `threads` workers and at most `max_queued`
// accepted connections waiting for one. A connection beyond that is handled on the
// accepting thread with a 503 (it waits at most the read timeout for the request line), so
// neither memory nor the number of threads grows with the number of clients.
class BoundedPool : public httplib::TaskQueue {
 public:
  BoundedPool(std::size_t threads, std::size_t max_queued, std::atomic<std::uint64_t>& overflowed)
      : max_queued_(max_queued), overflowed_(overflowed) {
    for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
  }
  ~BoundedPool() override = default;

  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!shutdown_ && jobs_.size() < max_queued_) {
        jobs_.push_back(std::move(fn));
        cv_.notify_one();
        return;
      }
    }
    ++overflowed_;
    t_overflow = true;
    fn();
    t_overflow = false;
  }

  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      shutdown_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return !jobs_.empty() || shutdown_; });
        if (shutdown_ && jobs_.empty()) return;
        fn = std::move(jobs_.front());
        jobs_.pop_front();
      }
      fn();
    }
  }

  std::size_t max_queued_;
  std::atomic<std::uint64_t>& overflowed_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  bool shutdown_ = false;
  std::vector<std::thread> threads_;
};

void refuse(httplib::Response& res, int status, const std::string& text) {
  res.status = status;
  res.set_header("Connection", "close");
  if (status == 405) res.set_header("Allow", "GET, HEAD");
  res.set_content(text + "\n", "text/plain; charset=utf-8");
}

std::pair<time_t, time_t> sec_usec(double s) {
  const auto us = static_cast<std::int64_t>(s * 1e6);
  return {static_cast<time_t>(us / 1000000), static_cast<time_t>(us % 1000000)};
}

}  // namespace

HttpServer::HttpServer(const HttpSettings& settings, const DisplaySettings& display, const Store& store)
    : settings_(settings),
      display_(display),
      store_(store),
      slots_(settings.max_event_clients),
      limiter_(settings.requests_per_s, settings.request_burst),
      server_(std::make_unique<httplib::Server>()) {
  const std::size_t threads = settings.worker_threads + settings.max_event_clients;
  const std::size_t queued = settings.max_queued_connections;
  server_->new_task_queue = [this, threads, queued] { return new BoundedPool(threads, queued, counters_.overflowed); };
  const auto [rs, ru] = sec_usec(settings.read_timeout_s);
  server_->set_read_timeout(rs, ru);
  const auto [ws, wu] = sec_usec(settings.write_timeout_s);
  server_->set_write_timeout(ws, wu);
  server_->set_keep_alive_timeout(std::max<time_t>(1, static_cast<time_t>(settings.keep_alive_s)));
  server_->set_keep_alive_max_count(100);  // requests per connection (cpp-httplib's default: 5)
  server_->set_payload_max_length(0);
  // Headers and body go out in separate writes: without TCP_NODELAY, Nagle's algorithm and
  // the client's delayed ACK hold every response ~40 ms (bench_web).
  server_->set_tcp_nodelay(true);
  // cpp-httplib's default sets SO_REUSEPORT: a second server (another shipauto-web, or any
  // process of this user) could then bind the same port and take half the connections, and
  // "port in use" would never be reported. SO_REUSEADDR only (a restart is not held up by
  // connections in TIME_WAIT). The send buffer, inherited by every accepted connection, is
  // kept small so that a client that stops reading blocks its stream's writes soon, and is
  // dropped after http.write_timeout_s, instead of the kernel buffering megabytes for it.
  server_->set_socket_options([](int sock) {
    const int yes = 1, send_buffer = kSendBufferBytes;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    ::setsockopt(sock, SOL_SOCKET, SO_SNDBUF, &send_buffer, sizeof send_buffer);
  });
  routes();
  if (settings.port == 0) {
    port_ = server_->bind_to_any_port(settings.address);
  } else {
    port_ = server_->bind_to_port(settings.address, settings.port) ? settings.port : -1;
  }
  if (port_ <= 0) {
    throw std::runtime_error(
        fmt::format("cannot listen on {}:{} (http.address, http.port): in use or not an "
                    "address of this machine",
                    settings.address, settings.port));
  }
  thread_ = std::thread([this] {
    if (!server_->listen_after_bind() && !stopping_) spdlog::error("the HTTP server stopped unexpectedly");
  });
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::stop() {
  if (stopping_.exchange(true)) {
    if (thread_.joinable()) thread_.join();
    return;
  }
  store_.notify_all();  // the streams see stopping_ and end
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string HttpServer::url() const {
  const bool v6 = settings_.address.find(':') != std::string::npos;
  return fmt::format("http://{}{}{}:{}/", v6 ? "[" : "", settings_.address, v6 ? "]" : "", port_);
}

std::string HttpServer::status() const {
  return fmt::format("{} request(s), {} refused, {} not found, {} /events client(s) ({} refused), {} event(s) sent",
                     counters_.requests.load(), counters_.refused.load() + counters_.overflowed.load(),
                     counters_.not_found.load(), slots_.active(), slots_.refused(), counters_.events_sent.load());
}

void HttpServer::routes() {
  using httplib::Request;
  using httplib::Response;
  using HR = httplib::Server::HandlerResponse;

  server_->set_pre_routing_handler([this](const Request& req, Response& res) {
    ++counters_.requests;
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Content-Security-Policy", "default-src 'self'; img-src 'self' data:");
    res.set_header("Referrer-Policy", "no-referrer");
    if (t_overflow) {
      ++counters_.refused;
      refuse(res, 503, "server busy: every worker is taken and the queue is full (http.max_queued_connections)");
      return HR::Handled;
    }
    std::size_t header_bytes = 0;
    for (const auto& [k, v] : req.headers) header_bytes += k.size() + v.size() + 4;
    const bool has_body = (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0") ||
                          req.has_header("Transfer-Encoding");
    const int refusal = request_refusal(req.method, req.target.size(), header_bytes, has_body, settings_.request);
    if (refusal != 0) {
      ++counters_.refused;
      switch (refusal) {
        case 405:
          refuse(res, 405, "method " + req.method + " not allowed: this server is read-only (GET, HEAD)");
          break;
        case 414:
          refuse(res, 414,
                 fmt::format("request target of {} bytes, at most {} (http.max_uri_bytes)", req.target.size(),
                             settings_.request.max_uri_bytes));
          break;
        case 431:
          refuse(res, 431,
                 fmt::format("request headers of {} bytes, at most {} (http.max_header_bytes)", header_bytes,
                             settings_.request.max_header_bytes));
          break;
        default: refuse(res, 413, "a request body is not accepted here"); break;
      }
      return HR::Handled;
    }
    if (!limiter_.allow(req.remote_addr, steady_now())) {
      ++counters_.refused;
      refuse(res, 429,
             fmt::format("too many requests from {} (http.requests_per_s {}, burst {})", req.remote_addr,
                         settings_.requests_per_s, settings_.request_burst));
      res.set_header("Retry-After", "1");
      return HR::Handled;
    }
    return HR::Unhandled;
  });

  server_->set_error_handler([this](const Request& req, Response& res) {
    if (res.status == 404) {
      ++counters_.not_found;
      res.set_content("not found: " + req.path + " (GET /, /api/state, /events)\n", "text/plain; charset=utf-8");
    } else if (res.body.empty()) {
      res.set_content(fmt::format("error {}\n", res.status), "text/plain; charset=utf-8");
    }
  });

  const auto serve_asset = [](const std::string& path) {
    return [path](const Request&, Response& res) {
      const auto& files = assets();
      const auto it = files.find(path);
      if (it == files.end()) {
        res.status = 404;
        return;
      }
      res.set_header("Cache-Control", "no-cache");
      res.set_content(it->second.body, it->second.content_type);
    };
  };
  // The page carries the state at the time it was served (a JSON data block, not a script),
  // so the first paint shows data at once; /events takes over from there.
  server_->Get("/", [this](const Request&, Response& res) {
    std::string page = assets().at("/index.html").body;
    std::string state = render_state(store_.snapshot(), display_, steady_now());
    for (std::size_t i = 0; (i = state.find("</", i)) != std::string::npos; i += 3) state.replace(i, 2, "<\\/");
    const std::string marker = "<!--INITIAL_STATE-->";
    const auto at = page.find(marker);
    if (at != std::string::npos) {
      page.replace(at, marker.size(), "<script id=\"initial-state\" type=\"application/json\">" + state + "</script>");
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(page, "text/html; charset=utf-8");
  });
  for (const auto& [path, asset] : assets()) {
    if (path != "/index.html") server_->Get(path, serve_asset(path));
  }

  server_->Get("/api/state", [this](const Request&, Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(render_state(store_.snapshot(), display_, steady_now()), "application/json");
  });

  server_->Get("/events", [this](const Request& req, Response& res) {
    auto token = slots_.try_acquire();
    if (!token) {
      ++counters_.refused;
      refuse(res, 503,
             fmt::format("too many /events clients: {} at most (http.max_event_clients)", settings_.max_event_clients));
      res.set_header("Retry-After", "5");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    if (req.method == "HEAD") {
      res.set_content("", "text/event-stream");
      return;
    }
    struct Stream {
      std::uint64_t seen = ~std::uint64_t{0};  // the first message goes out at once
      Clock::time_point last_sent{};
      bool first = true;
    };
    auto stream = std::make_shared<Stream>();
    const auto min_gap =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / settings_.events_max_rate_hz));
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings_.events_period_s));
    res.set_chunked_content_provider(
        "text/event-stream", [this, token, stream, min_gap, period](std::size_t, httplib::DataSink& sink) {
          // Latest wins: one snapshot per message, at most one message per min_gap, at least
          // one per period; nothing queues up behind a slow client.
          for (;;) {
            if (stopping_) return false;
            const auto now = Clock::now();
            const std::uint64_t version = store_.version();
            const bool due = stream->first || (now - stream->last_sent >= min_gap &&
                                               (version != stream->seen || now - stream->last_sent >= period));
            if (due) break;
            const auto next_allowed = stream->last_sent + min_gap;
            if (version != stream->seen) {
              // Changed, but too soon: wait out the gap (or a stop).
              store_.wait_for_change(version, next_allowed - now, &stopping_);
            } else {
              store_.wait_for_change(stream->seen, stream->last_sent + period - now, &stopping_);
            }
          }
          const Snapshot snapshot = store_.snapshot();
          std::string message = stream->first ? "retry: 2000\n" : "";
          message += "event: state\ndata: " + render_state(snapshot, display_, steady_now()) + "\n\n";
          stream->first = false;
          stream->seen = snapshot.version;
          stream->last_sent = Clock::now();
          if (!sink.write(message.data(), message.size())) return false;
          ++counters_.events_sent;
          return true;
        });
  });
}

}  // namespace shipauto::web
