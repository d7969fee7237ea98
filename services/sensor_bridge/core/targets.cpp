#include "services/sensor_bridge/core/targets.hpp"

#include <cmath>

namespace shipauto::sensor_bridge {

namespace {
constexpr double kKnot = 1852.0 / 3600.0;
}

nmea::Parsed<const Target*> TargetTable::position(const nmea::ais::Position& p, bool own, const LocalPlane& plane,
                                                  std::int64_t now_ns) {
  using nmea::Problem;
  using nmea::Reason;
  if (own && !own_mmsi_) own_mmsi_ = p.mmsi;
  if (own || (own_mmsi_ && p.mmsi == *own_mmsi_)) {
    return Problem{Reason::kUnknown, "MMSI " + std::to_string(p.mmsi) + " is own ship, not a target"};
  }
  if (p.mmsi == 0 || p.mmsi > 999999999u) {
    return Problem{Reason::kOutOfRange, "AIS MMSI " + std::to_string(p.mmsi) + " is not a 9-digit identity"};
  }
  if (!p.lat_deg || !p.lon_deg) {
    return Problem{Reason::kNotAvailable, "AIS type " + std::to_string(p.type) + " of MMSI " + std::to_string(p.mmsi) +
                                              ": position not available"};
  }
  if (std::abs(*p.lat_deg) > 90.0 || std::abs(*p.lon_deg) > 180.0) {
    return Problem{Reason::kOutOfRange, "AIS position " + std::to_string(*p.lat_deg) + ", " +
                                            std::to_string(*p.lon_deg) + " of MMSI " + std::to_string(p.mmsi)};
  }
  if (p.cog_deg && (*p.cog_deg < 0.0 || *p.cog_deg >= 360.0)) {
    return Problem{Reason::kOutOfRange,
                   "AIS course " + std::to_string(*p.cog_deg) + " of MMSI " + std::to_string(p.mmsi)};
  }
  if (p.heading_deg && (*p.heading_deg < 0 || *p.heading_deg >= 360)) {
    return Problem{Reason::kOutOfRange,
                   "AIS heading " + std::to_string(*p.heading_deg) + " of MMSI " + std::to_string(p.mmsi)};
  }
  Target& t = targets_[p.mmsi];
  t.mmsi = p.mmsi;
  t.geo = GeoPoint{*p.lat_deg, *p.lon_deg};
  t.position = plane.to_plane(t.geo);
  t.cog_deg = p.cog_deg;
  // 102.2 kn means "102.2 kn or more": not a speed.
  t.sog_mps = p.sog_kn && *p.sog_kn < 102.2 ? std::optional<double>(*p.sog_kn * kKnot) : std::nullopt;
  t.heading_deg = p.heading_deg ? std::optional<double>(*p.heading_deg) : std::nullopt;
  t.rot_dps = p.rot_dpm ? std::optional<double>(*p.rot_dpm / 60.0) : std::nullopt;
  t.message_type = p.type;
  t.heard_ns = now_ns;
  ++t.reports;
  if (p.name) names_[p.mmsi].first = p.name;
  const auto n = names_.find(p.mmsi);
  if (n != names_.end()) {
    t.name = n->second.first;
    t.callsign = n->second.second;
  }
  return &t;
}

void TargetTable::static_data(const nmea::ais::StaticData& s, bool own) {
  if (own && !own_mmsi_) own_mmsi_ = s.mmsi;
  auto& n = names_[s.mmsi];
  if (s.name) n.first = s.name;
  if (s.callsign) n.second = s.callsign;
  const auto t = targets_.find(s.mmsi);
  if (t != targets_.end()) {
    t->second.name = n.first;
    t->second.callsign = n.second;
  }
}

std::optional<nmea::Problem> TargetTable::incomplete(const Target& t) const {
  std::string missing;
  if (!t.cog_deg) missing += " course";
  if (!t.sog_mps) missing += " speed";
  if (!t.rot_dps && missing_rot_ == MissingRateOfTurn::kWithhold) missing += " rate_of_turn";
  if (missing.empty()) return std::nullopt;
  return nmea::Problem{nmea::Reason::kNotAvailable, "MMSI " + std::to_string(t.mmsi) + " has no" + missing};
}

std::vector<std::uint32_t> TargetTable::expire(std::int64_t now_ns, double timeout_s) {
  std::vector<std::uint32_t> out;
  for (auto it = targets_.begin(); it != targets_.end();) {
    if (static_cast<double>(now_ns - it->second.heard_ns) * 1e-9 > timeout_s) {
      out.push_back(it->first);
      it = targets_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

}  // namespace shipauto::sensor_bridge
