#include "services/sensor_bridge/core/own_ship.hpp"

#include <cstdio>

namespace shipauto::sensor_bridge {

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::kPosition: return "position";
    case Quantity::kCourse: return "course";
    case Quantity::kSpeed: return "speed";
    case Quantity::kHeading: return "heading";
    case Quantity::kRateOfTurn: return "rate_of_turn";
    case Quantity::kHeel: return "heel";
  }
  return "?";
}

const char* source_name(Source s) { return s == Source::kGpsd ? "gpsd" : "udp"; }

bool OwnShipFusion::update(Quantity q, Source s, double a, double b, std::int64_t received_ns) {
  const QuantityRule& r = rules_[static_cast<int>(q)];
  bool configured = false;
  for (Source x : r.sources) configured = configured || x == s;
  if (!configured) return false;
  latest_[static_cast<int>(q)][static_cast<int>(s)] = Value{a, b, s, received_ns, 0.0};
  return true;
}

std::optional<Value> OwnShipFusion::select(Quantity q, std::int64_t now_ns) const {
  const QuantityRule& r = rules_[static_cast<int>(q)];
  for (Source s : r.sources) {
    const auto& v = latest_[static_cast<int>(q)][static_cast<int>(s)];
    if (!v) continue;
    const double age = static_cast<double>(now_ns - v->received_ns) * 1e-9;
    if (age <= r.max_age_s) {
      Value out = *v;
      out.age_s = age;
      return out;
    }
  }
  return std::nullopt;
}

std::vector<std::string> OwnShipFusion::stale(std::int64_t now_ns) const {
  std::vector<std::string> out;
  for (int i = 0; i < kQuantityCount; ++i) {
    const auto q = static_cast<Quantity>(i);
    if (rules_[i].sources.empty() || select(q, now_ns)) continue;
    std::string s = std::string(quantity_name(q)) + " (";
    bool first = true;
    for (Source src : rules_[i].sources) {
      const auto& v = latest_[i][static_cast<int>(src)];
      char buf[48];
      if (v) {
        std::snprintf(buf, sizeof buf, "%s %.1f s", source_name(src),
                      static_cast<double>(now_ns - v->received_ns) * 1e-9);
      } else {
        std::snprintf(buf, sizeof buf, "%s never", source_name(src));
      }
      s += (first ? "" : ", ") + std::string(buf);
      first = false;
    }
    out.push_back(s + ")");
  }
  return out;
}

bool MonotonicTime::accept(std::int64_t t_ns) {
  if (last_ && t_ns + tolerance_ns_ < *last_) {
    if (++rejected_ < resync_) return false;
  }
  last_ = t_ns;
  rejected_ = 0;
  return true;
}

}  // namespace shipauto::sensor_bridge
