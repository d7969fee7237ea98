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
  t.nav_status = p.nav_status;
  t.heard_ns = now_ns;
  ++t.reports;
  if (p.name) {  // type 19 carries the name
    statics_[p.mmsi].name = p.name;
    statics_[p.mmsi].heard_ns = now_ns;
  }
  const auto n = statics_.find(p.mmsi);
  if (n != statics_.end()) t.info = n->second;
  return &t;
}

const Target* TargetTable::static_data(const nmea::ais::StaticData& s, bool own, std::int64_t now_ns) {
  if (own && !own_mmsi_) own_mmsi_ = s.mmsi;
  if (own || (own_mmsi_ && s.mmsi == *own_mmsi_)) return nullptr;
  if (statics_.size() >= kMaxStatics && statics_.count(s.mmsi) == 0) return nullptr;
  StaticInfo& n = statics_[s.mmsi];
  // A field this message does not carry (type 24 part A has no dimensions) keeps what an
  // earlier one said; 0 is AIS's "not available" for the type, the dimensions and the draught.
  const auto set = [](auto& field, const auto& value) {
    if (value) field = value;
  };
  const auto set_positive = [](auto& field, const auto& value) {
    if (value && *value > 0) field = value;
  };
  set(n.name, s.name);
  set(n.callsign, s.callsign);
  set(n.destination, s.destination);
  set_positive(n.ship_type, s.ship_type);
  set_positive(n.to_bow_m, s.to_bow_m);
  set_positive(n.to_stern_m, s.to_stern_m);
  set_positive(n.to_port_m, s.to_port_m);
  set_positive(n.to_starboard_m, s.to_starboard_m);
  set_positive(n.draught_m, s.draught_m);
  n.heard_ns = now_ns;
  const auto t = targets_.find(s.mmsi);
  if (t == targets_.end()) return nullptr;
  t->second.info = n;
  return &t->second;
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
      statics_.erase(it->first);
      it = targets_.erase(it);
    } else {
      ++it;
    }
  }
  for (auto it = statics_.begin(); it != statics_.end();) {
    const bool old = static_cast<double>(now_ns - it->second.heard_ns) * 1e-9 > timeout_s;
    it = old && targets_.count(it->first) == 0 ? statics_.erase(it) : std::next(it);
  }
  return out;
}

}  // namespace shipauto::sensor_bridge
