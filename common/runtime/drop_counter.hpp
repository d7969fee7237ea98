#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/runtime/logging.hpp"

namespace shipauto::runtime {

// Counts dropped samples per reason (the fixed `check::Rejection::reason` texts) and says,
// through a RateLimiter, when one may be logged. At most kMaxReasons distinct reasons are
// kept; further ones are counted under "other", so memory stays bounded whatever arrives.
class DropCounter {
 public:
  static constexpr std::size_t kMaxReasons = 64;

  explicit DropCounter(std::chrono::steady_clock::duration log_period = std::chrono::seconds(5))
      : limiter_(log_period) {}

  // Counts one drop; true when it should be logged now (with suppressed() since the last).
  bool count(const std::string& reason) {
    auto it = by_reason_.find(reason);
    if (it != by_reason_.end()) {
      ++it->second;
    } else if (by_reason_.size() < kMaxReasons) {
      by_reason_.emplace(reason, 1);
    } else {
      ++other_;
    }
    return limiter_.count();
  }

  std::uint64_t total() const { return limiter_.total(); }
  std::uint64_t suppressed() const { return limiter_.suppressed(); }
  std::uint64_t count_of(const std::string& reason) const {
    auto it = by_reason_.find(reason);
    return it == by_reason_.end() ? 0 : it->second;
  }

  // "N samples dropped" and, when N > 0, the `top` most frequent reasons:
  // "12 samples dropped (WaveElevation.elevation_m not finite: 8, OwnShipState.speed_mps out of range: 4)".
  std::string summary(std::size_t top = 3) const {
    std::string out = std::to_string(total()) + " samples dropped";
    return total() == 0 ? out : out + " (" + breakdown(top) + ")";
  }

  // Every reason with its count, most frequent first ("" when none): for the line at stop.
  std::string breakdown(std::size_t top = kMaxReasons) const {
    std::vector<std::pair<std::string, std::uint64_t>> sorted(by_reason_.begin(), by_reason_.end());
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    std::string out;
    std::uint64_t rest = other_;
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      if (i < top) {
        out += (i ? ", " : "") + sorted[i].first + ": " + std::to_string(sorted[i].second);
      } else {
        rest += sorted[i].second;
      }
    }
    if (rest > 0) out += (out.empty() ? "" : ", ") + std::string("other reasons: ") + std::to_string(rest);
    return out;
  }

 private:
  RateLimiter limiter_;
  std::map<std::string, std::uint64_t> by_reason_;
  std::uint64_t other_ = 0;
};

// ", N more rejected by the DDS readers (resource limits)" when N > 0, for the status line:
// samples Fast DDS refused before the service saw them (a new key beyond the reader's
// max_instances: the SampleRejected status). "" when none.
inline std::string rejected_by_readers(std::uint64_t n) {
  return n == 0 ? "" : ", " + std::to_string(n) + " more rejected by the DDS readers (resource limits)";
}

}  // namespace shipauto::runtime
