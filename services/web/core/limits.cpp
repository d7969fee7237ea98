#include "services/web/core/limits.hpp"

#include <algorithm>

namespace shipauto::web {

ClientSlots::Token ClientSlots::try_acquire() {
  std::lock_guard<std::mutex> lock(state_->mutex);
  if (state_->active >= state_->capacity) {
    ++state_->refused;
    return nullptr;
  }
  ++state_->active;
  auto state = state_;
  return Token(static_cast<void*>(state.get()), [state](void*) {
    std::lock_guard<std::mutex> lock(state->mutex);
    --state->active;
  });
}

std::size_t ClientSlots::active() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->active;
}

std::uint64_t ClientSlots::refused() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->refused;
}

bool RateLimiter::take(Bucket& b, std::int64_t now_ns) {
  b.tokens =
      std::min(burst_, b.tokens + rate_ * static_cast<double>(std::max<std::int64_t>(0, now_ns - b.last_ns)) * 1e-9);
  b.last_ns = now_ns;
  if (b.tokens < 1) {
    ++refused_;
    return false;
  }
  b.tokens -= 1;
  return true;
}

bool RateLimiter::allow(const std::string& client, std::int64_t now_ns) {
  if (rate_ <= 0) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = buckets_.find(client);
  if (it == buckets_.end()) {
    if (buckets_.size() >= max_clients_) {
      // Forget the addresses whose bucket has refilled (idle long enough: nothing to remember).
      for (auto i = buckets_.begin(); i != buckets_.end();) {
        const double refilled = i->second.tokens + rate_ * static_cast<double>(now_ns - i->second.last_ns) * 1e-9;
        i = refilled >= burst_ ? buckets_.erase(i) : std::next(i);
      }
    }
    if (buckets_.size() >= max_clients_) {
      if (!shared_started_) {
        shared_ = Bucket{burst_, now_ns};
        shared_started_ = true;
      }
      return take(shared_, now_ns);
    }
    it = buckets_.emplace(client, Bucket{burst_, now_ns}).first;
  }
  return take(it->second, now_ns);
}

std::uint64_t RateLimiter::refused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

std::size_t RateLimiter::tracked() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return buckets_.size();
}

int request_refusal(const std::string& method, std::size_t target_bytes, std::size_t header_bytes, bool has_body,
                    const RequestLimits& limits) {
  if (method != "GET" && method != "HEAD") return 405;
  if (target_bytes > limits.max_uri_bytes) return 414;
  if (header_bytes > limits.max_header_bytes) return 431;
  if (has_body) return 413;
  return 0;
}

}  // namespace shipauto::web
