#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace shipauto::runtime {

// Installs the process's logger: one line per event on stderr,
// "2026-12-13 12:00:00.123 [stability-monitor] [info] message", flushed at once so
// `shipauto launch` and journald show it live.
void setup_logging(const std::string& service_name, const std::string& level);

// Counts an event and says whether it may be logged now: at most once per `period`,
// so a flood of bad samples cannot flood the log. The count is never lost.
class RateLimiter {
 public:
  explicit RateLimiter(std::chrono::steady_clock::duration period = std::chrono::seconds(5)) : period_(period) {}
  // Counts one event; true when this one should be logged (with suppressed() since the last).
  bool count();
  std::uint64_t total() const { return total_; }
  std::uint64_t suppressed() const { return suppressed_; }

 private:
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point last_{};
  bool logged_once_ = false;
  std::uint64_t total_ = 0;
  std::uint64_t suppressed_ = 0;
  std::uint64_t suppressed_since_last_ = 0;
};

}  // namespace shipauto::runtime
