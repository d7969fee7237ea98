#pragma once
// How long a service takes from receiving an input sample to having written the output made
// from it (the input-driven modes: estimator.publish_on_sample, monitor.publish_on_input,
// planner.replan_on_input). Fast DDS stamps each sample when its receive thread gets it
// (SampleInfo::reception_timestamp, the system clock); the node records the time from there
// to the end of its write(). Shown in the status line, so an operator sees the service's own
// share of the end-to-end latency, and the latency bench splits the pipeline per stage.
//
// Quantiles come from a histogram of logarithmic buckets 1/32 of an octave wide (2.2 %),
// from 1 us to ~1.2 h; fixed size, no allocation after construction, O(1) per record.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace shipauto::runtime {

class ProcessingTime {
 public:
  static constexpr int kBucketsPerOctave = 32;
  static constexpr int kOctaves = 32;  // 1 us * 2^32 = 71 min
  static constexpr int kBuckets = kBucketsPerOctave * kOctaves;

  // One input: `ns` from its reception to its output written. Negative values (the system
  // clock stepped back between the two readings) are counted as 0.
  void record(std::int64_t ns) {
    const double us = static_cast<double>(std::max<std::int64_t>(ns, 0)) * 1e-3;
    ++counts_[static_cast<std::size_t>(bucket_of(us))];
    ++n_;
    max_us_ = std::max(max_us_, us);
    sum_us_ += us;
  }

  std::uint64_t count() const { return n_; }
  double max_us() const { return max_us_; }
  double mean_us() const { return n_ > 0 ? sum_us_ / static_cast<double>(n_) : 0.0; }

  // The q-quantile (0 < q <= 1) in us: the upper edge of the bucket holding it, capped at the
  // maximum seen (so never below the true value and at most 2.2 % above it; beyond the last
  // edge, the maximum); 0 with no record.
  double quantile_us(double q) const {
    if (n_ == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(n_)));
    std::uint64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
      seen += counts_[static_cast<std::size_t>(b)];
      if (seen >= std::max<std::uint64_t>(rank, 1)) {
        return b == kBuckets - 1 ? max_us_ : std::min(upper_edge_us(b), max_us_);  // the last one is open
      }
    }
    return max_us_;
  }

  // "p50 85 us, p99 240 us, max 1.2 ms over 1234 inputs", or "no input yet".
  std::string describe() const {
    if (n_ == 0) return "no input yet";
    return fmt::format("p50 {}, p99 {}, max {} over {} input(s)", format_us(quantile_us(0.5)),
                       format_us(quantile_us(0.99)), format_us(max_us_), n_);
  }

  static std::string format_us(double us) {
    if (us < 1000.0) return fmt::format("{:.0f} us", us);
    if (us < 1e6) return fmt::format("{:.3g} ms", us * 1e-3);
    return fmt::format("{:.3g} s", us * 1e-6);
  }

 private:
  // Bucket 0 holds [0, 1 us]; bucket b > 0 holds (2^((b-1)/32), 2^(b/32)] us.
  static int bucket_of(double us) {
    if (!(us > 1.0)) return 0;
    const int b = static_cast<int>(std::ceil(std::log2(us) * kBucketsPerOctave));
    return std::clamp(b, 0, kBuckets - 1);
  }
  static double upper_edge_us(int b) { return std::exp2(static_cast<double>(b) / kBucketsPerOctave); }

  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t n_ = 0;
  double max_us_ = 0.0;
  double sum_us_ = 0.0;
};

}  // namespace shipauto::runtime
