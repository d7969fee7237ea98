#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace shipauto::web {

// At most `capacity` holders at once (the /events streams). A slot is held by its token and
// given back when the token is destroyed.
class ClientSlots {
 public:
  explicit ClientSlots(std::size_t capacity) : state_(std::make_shared<State>()) { state_->capacity = capacity; }
  using Token = std::shared_ptr<void>;
  // A token, or nullptr when every slot is taken.
  Token try_acquire();
  std::size_t active() const;
  std::size_t capacity() const { return state_->capacity; }
  std::uint64_t refused() const;

 private:
  struct State {
    mutable std::mutex mutex;
    std::size_t capacity = 0, active = 0;
    std::uint64_t refused = 0;
  };
  std::shared_ptr<State> state_;
};

// A token bucket per client address: `rate_per_s` requests per second on average, bursts
// of up to `burst`. At most `max_clients` addresses are tracked; beyond that the addresses
// not tracked share one bucket, so memory stays bounded whatever the number of clients.
// rate_per_s 0: no limit.
class RateLimiter {
 public:
  RateLimiter(double rate_per_s, double burst, std::size_t max_clients = 1024)
      : rate_(rate_per_s), burst_(burst), max_clients_(max_clients) {}
  // True if a request of `client` at `now_ns` (steady clock) is allowed.
  bool allow(const std::string& client, std::int64_t now_ns);
  std::uint64_t refused() const;
  std::size_t tracked() const;

 private:
  struct Bucket {
    double tokens = 0;
    std::int64_t last_ns = 0;
  };
  bool take(Bucket& b, std::int64_t now_ns);
  double rate_, burst_;
  std::size_t max_clients_;
  mutable std::mutex mutex_;
  std::map<std::string, Bucket> buckets_;
  Bucket shared_;
  bool shared_started_ = false;
  std::uint64_t refused_ = 0;
};

// What a read-only server accepts of a request before routing it.
struct RequestLimits {
  std::size_t max_uri_bytes = 2048;     // the request target (path and query)
  std::size_t max_header_bytes = 8192;  // all header names and values together
};

// 0 when the request may be routed; otherwise the status to answer with: 405 for a method
// other than GET and HEAD, 414 for a long target, 431 for large headers, 413 for any body
// (nothing here takes one).
int request_refusal(const std::string& method, std::size_t target_bytes, std::size_t header_bytes, bool has_body,
                    const RequestLimits& limits);

}  // namespace shipauto::web
