#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/nmea/ais.hpp"
#include "common/nmea/problem.hpp"
#include "services/sensor_bridge/core/plane.hpp"

namespace shipauto::sensor_bridge {

// One AIS target in the local plane. Values the transponder marks "not available" stay empty.
struct Target {
  std::uint32_t mmsi = 0;
  PlanePoint position;
  GeoPoint geo;
  std::optional<double> cog_deg, sog_mps, heading_deg, rot_dps;
  std::optional<std::string> name, callsign;
  int message_type = 0;
  std::int64_t heard_ns = 0;  // monotonic clock of the bridge, last position report
  std::int64_t reports = 0;
};

// What to do with a target whose rate of turn is not available (class B never sends one).
enum class MissingRateOfTurn { kWithhold, kStraight };

// AIS targets keyed by MMSI. Own ship (its MMSI, or every !xxVDO report) is never a target.
class TargetTable {
 public:
  TargetTable(std::optional<std::uint32_t> own_mmsi, MissingRateOfTurn missing_rot)
      : own_mmsi_(own_mmsi), missing_rot_(missing_rot) {}

  // A position report: a Problem (kNotAvailable without a position, kOutOfRange for an
  // impossible MMSI) or the updated target. `own` is true for !xxVDO.
  nmea::Parsed<const Target*> position(const nmea::ais::Position& p, bool own, const LocalPlane& plane,
                                       std::int64_t now_ns);
  // Static data (5, 24): name and call sign; the target need not have a position yet.
  void static_data(const nmea::ais::StaticData& s, bool own);
  // Whether the target has every TargetTrack field: position, COG, SOG, and a rate of turn
  // (or kStraight). The Problem names what is missing.
  std::optional<nmea::Problem> incomplete(const Target& t) const;
  // Removes and returns the targets not heard for longer than timeout_s.
  std::vector<std::uint32_t> expire(std::int64_t now_ns, double timeout_s);
  const std::map<std::uint32_t, Target>& targets() const { return targets_; }
  std::optional<std::uint32_t> own_mmsi() const { return own_mmsi_; }

 private:
  std::optional<std::uint32_t> own_mmsi_;
  MissingRateOfTurn missing_rot_;
  std::map<std::uint32_t, Target> targets_;
  std::map<std::uint32_t, std::pair<std::optional<std::string>, std::optional<std::string>>> names_;
};

}  // namespace shipauto::sensor_bridge
