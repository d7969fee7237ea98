#include "services/sensor_bridge/core/own_ship.hpp"

#include <cmath>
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
    case Quantity::kPitch: return "pitch";
  }
  return "?";
}

const char* source_name(Source s) {
  switch (s) {
    case Source::kGpsd: return "gpsd";
    case Source::kUdp: return "udp";
    case Source::kSerial: return "serial";
    case Source::kTcp: return "tcp";
  }
  return "?";
}

std::optional<Source> source_from_name(const std::string& name) {
  for (Source s : {Source::kGpsd, Source::kUdp, Source::kSerial, Source::kTcp})
    if (name == source_name(s)) return s;
  return std::nullopt;
}

const char* status_name(Status s) {
  switch (s) {
    case Status::kValid: return "valid";
    case Status::kStale: return "stale";
    case Status::kMissing: return "missing";
    case Status::kNotUsed: return "not used";
  }
  return "?";
}

bool OwnShipFusion::update(Quantity q, Source s, double a, double b, std::int64_t received_ns) {
  const QuantityRule& r = rules_[static_cast<int>(q)];
  bool configured = false;
  for (Source x : r.sources) configured = configured || x == s;
  if (!configured) return false;
  if (r.negate[static_cast<int>(s)]) a = -a;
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

Assessment OwnShipFusion::assess(Quantity q, std::int64_t now_ns) const {
  Assessment out;
  const QuantityRule& r = rules_[static_cast<int>(q)];
  if (r.sources.empty()) {
    out.status = Status::kNotUsed;
    return out;
  }
  if (auto v = select(q, now_ns)) {
    out.status = Status::kValid;
    out.source = v->source;
    out.age_s = v->age_s;
    out.value = v;
    return out;
  }
  for (Source s : r.sources) {  // the freshest of the values that came, all too old
    const auto& v = latest_[static_cast<int>(q)][static_cast<int>(s)];
    if (!v) continue;
    const double age = static_cast<double>(now_ns - v->received_ns) * 1e-9;
    if (!out.source || age < out.age_s) {
      out.source = s;
      out.age_s = age;
    }
  }
  out.status = out.source ? Status::kStale : Status::kMissing;
  return out;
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

namespace {

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(int y, int m, int d) {
  y -= m <= 2;
  const int era = (y >= 0 ? y : y - 399) / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return static_cast<std::int64_t>(era) * 146097 + doe - 719468;
}

}  // namespace

std::optional<std::int64_t> TimeOfDay::unwrap(double seconds_of_day, std::optional<int> date_ddmmyy) {
  if (!(seconds_of_day >= 0.0 && seconds_of_day < 86401.0)) return std::nullopt;  // 86400.x: a leap second
  if (date_ddmmyy) {
    const int dd = *date_ddmmyy / 10000, mm = *date_ddmmyy / 100 % 100, yy = *date_ddmmyy % 100;
    if (dd < 1 || dd > 31 || mm < 1 || mm > 12) return std::nullopt;
    day_ = days_from_civil(yy >= 80 ? 1900 + yy : 2000 + yy, mm, dd);
  } else if (!day_) {
    day_ = 0;
  } else if (seconds_of_day + 43200.0 < last_s_) {
    ++*day_;  // past midnight
  } else if (seconds_of_day > last_s_ + 43200.0) {
    --*day_;  // a late sentence from before midnight
  }
  last_s_ = seconds_of_day;
  return *day_ * 86400000000000LL + static_cast<std::int64_t>(std::llround(seconds_of_day * 1e9));
}

}  // namespace shipauto::sensor_bridge
