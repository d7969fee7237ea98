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

// A target's static and voyage data (messages 5, 24, and the name of 19), kept by MMSI even
// before its first position. Values not sent or marked "not available" stay empty.
struct StaticInfo {
  std::optional<std::string> name, callsign, destination;
  std::optional<int> ship_type;                                        // 1..99
  std::optional<int> to_bow_m, to_stern_m, to_port_m, to_starboard_m;  // antenna position
  std::optional<double> draught_m;
  std::int64_t heard_ns = 0;  // monotonic clock of the bridge; 0: never

  // Overall length and beam: the antenna's distances summed, when both are known.
  std::optional<int> length_m() const {
    return to_bow_m && to_stern_m ? std::optional<int>(*to_bow_m + *to_stern_m) : std::nullopt;
  }
  std::optional<int> beam_m() const {
    return to_port_m && to_starboard_m ? std::optional<int>(*to_port_m + *to_starboard_m) : std::nullopt;
  }
};

// One AIS target in the local plane. Values the transponder marks "not available" stay empty.
struct Target {
  std::uint32_t mmsi = 0;
  PlanePoint position;
  GeoPoint geo;
  std::optional<double> cog_deg, sog_mps, heading_deg, rot_dps;
  StaticInfo info;
  int message_type = 0;
  int nav_status = 15;        // class A; 15: not defined
  std::int64_t heard_ns = 0;  // monotonic clock of the bridge, last position report
  std::int64_t reports = 0;
  bool track_published = false;  // the TargetTrack of the last position report went out
};

// What to do with a target whose rate of turn is not available (class B never sends one).
enum class MissingRateOfTurn { kWithhold, kStraight };

// AIS targets keyed by MMSI. Own ship (its MMSI, or every !xxVDO report) is never a target.
class TargetTable {
 public:
  // Static data kept for MMSIs not (yet) heard with a position: at most this many.
  static constexpr std::size_t kMaxStatics = 10000;

  TargetTable(std::optional<std::uint32_t> own_mmsi, MissingRateOfTurn missing_rot)
      : own_mmsi_(own_mmsi), missing_rot_(missing_rot) {}

  // A position report: a Problem (kNotAvailable without a position, kOutOfRange for an
  // impossible MMSI) or the updated target. `own` is true for !xxVDO.
  nmea::Parsed<const Target*> position(const nmea::ais::Position& p, bool own, const LocalPlane& plane,
                                       std::int64_t now_ns);
  // Static data (5, 24); the target need not have a position yet. The target, when it has one.
  const Target* static_data(const nmea::ais::StaticData& s, bool own, std::int64_t now_ns);
  // Whether the target has every TargetTrack field: position, COG, SOG, and a rate of turn
  // (or kStraight). The Problem names what is missing.
  std::optional<nmea::Problem> incomplete(const Target& t) const;
  // Records whether the TargetTrack of the target's last position report went out.
  void published(std::uint32_t mmsi, bool yes) {
    const auto t = targets_.find(mmsi);
    if (t != targets_.end()) t->second.track_published = yes;
  }
  // Removes and returns the targets not heard for longer than timeout_s (and forgets static
  // data that old of MMSIs with no position).
  std::vector<std::uint32_t> expire(std::int64_t now_ns, double timeout_s);
  const std::map<std::uint32_t, Target>& targets() const { return targets_; }
  std::optional<std::uint32_t> own_mmsi() const { return own_mmsi_; }

 private:
  std::optional<std::uint32_t> own_mmsi_;
  MissingRateOfTurn missing_rot_;
  std::map<std::uint32_t, Target> targets_;
  std::map<std::uint32_t, StaticInfo> statics_;
};

}  // namespace shipauto::sensor_bridge
