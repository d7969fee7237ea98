#include "services/cli/topic_hz.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace shipauto::cli {

void RateWindow::add(std::int64_t stamp_ns) {
  ++samples_;
  if (latest_ns_) {
    const double period = std::max<std::int64_t>(stamp_ns - *latest_ns_, 0) * 1e-9;
    periods_.push_back(period);
    if (periods_.size() > window_) periods_.pop_front();
  }
  if (!latest_ns_ || stamp_ns > *latest_ns_) latest_ns_ = stamp_ns;
}

std::optional<RateWindow::Stats> RateWindow::stats() const {
  if (periods_.empty()) return std::nullopt;
  Stats s;
  s.window = periods_.size();
  // Once a second over at most `window` periods: no running sums to drift.
  double sum = 0;
  s.min_s = periods_.front();
  s.max_s = periods_.front();
  for (double p : periods_) {
    sum += p;
    s.min_s = std::min(s.min_s, p);
    s.max_s = std::max(s.max_s, p);
  }
  const double mean = sum / static_cast<double>(s.window);
  double squares = 0;
  for (double p : periods_) squares += (p - mean) * (p - mean);
  s.std_dev_s = std::sqrt(squares / static_cast<double>(s.window));
  s.rate_hz = mean > 0 ? 1.0 / mean : 0.0;
  return s;
}

std::string format_rate(const std::string& topic, const RateWindow::Stats& s, std::uint64_t samples, bool json) {
  if (json) {
    return nlohmann::ordered_json{{"topic", topic},    {"rate_hz", s.rate_hz},     {"min_s", s.min_s},
                                  {"max_s", s.max_s},  {"std_dev_s", s.std_dev_s}, {"window", s.window},
                                  {"samples", samples}}
        .dump();
  }
  return fmt::format("average rate: {:.3f}\n\tmin: {:.3f}s max: {:.3f}s std dev: {:.5f}s window: {}", s.rate_hz,
                     s.min_s, s.max_s, s.std_dev_s, s.window);
}

}  // namespace shipauto::cli
