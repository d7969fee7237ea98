#pragma once
// The input-driven modes' bound on work (monitor.publish_on_input, planner.replan_on_input):
// at most one output per `min_interval` of the service's steady clock; 0 = every input.
// Counts what it let through and what it skipped, for the status line and the stop line.

#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <string>

namespace shipauto::runtime {

class InputGate {
 public:
  explicit InputGate(double min_interval_ms)
      : min_interval_ms_(min_interval_ms),
        min_interval_(std::chrono::nanoseconds(static_cast<std::int64_t>(min_interval_ms * 1e6))) {}

  // True (counted as passed) if the previous pass is at least min_interval ago or there was
  // none; false (counted as skipped) otherwise.
  bool pass(std::chrono::steady_clock::time_point now) {
    if (passed_ > 0 && min_interval_.count() > 0 && now - last_ < min_interval_) {
      ++skipped_;
      return false;
    }
    last_ = now;
    ++passed_;
    return true;
  }
  std::uint64_t passed() const { return passed_; }
  std::uint64_t skipped() const { return skipped_; }
  // For the start-up line: "at most one per 300 ms, the others counted as skipped".
  std::string describe() const {
    if (min_interval_.count() <= 0) return "no rate limit";
    return fmt::format("at most one per {:g} ms, the others counted as skipped", min_interval_ms_);
  }

 private:
  double min_interval_ms_;
  std::chrono::nanoseconds min_interval_;
  std::chrono::steady_clock::time_point last_{};
  std::uint64_t passed_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace shipauto::runtime
