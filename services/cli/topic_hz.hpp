#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace shipauto::cli {

// The receive rate of a topic over a sliding window of the last `window` periods between
// consecutive samples (as `ros2 topic hz`): mean rate 1 / mean period, min, max and
// standard deviation of the period.
class RateWindow {
 public:
  struct Stats {
    double rate_hz = 0;
    double min_s = 0;
    double max_s = 0;
    double std_dev_s = 0;
    std::size_t window = 0;  // periods in the statistics
  };

  explicit RateWindow(std::size_t window) : window_(window < 1 ? 1 : window) {}

  // A sample received at `stamp_ns` (any clock, nanoseconds). A stamp earlier than the latest
  // (two writers, two receive threads) counts as a period of 0 and does not move the latest.
  void add(std::int64_t stamp_ns);
  // Needs two samples; nullopt before.
  std::optional<Stats> stats() const;
  std::uint64_t samples() const { return samples_; }

 private:
  std::size_t window_;
  std::deque<double> periods_;
  std::optional<std::int64_t> latest_ns_;
  std::uint64_t samples_ = 0;
};

// The two lines `topic hz` prints once a second (`average rate: 10.000` and
// `\tmin: 0.099s max: 0.101s std dev: 0.00045s window: 50`), or its --json line
// {"topic", "rate_hz", "min_s", "max_s", "std_dev_s", "window", "samples"}.
std::string format_rate(const std::string& topic, const RateWindow::Stats& s, std::uint64_t samples, bool json);

}  // namespace shipauto::cli
