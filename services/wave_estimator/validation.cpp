#include "services/wave_estimator/validation.hpp"

namespace shipauto::wave_estimator {

check::Verdict validate(const shipauto::WaveElevation& s, StampNs now_ns) {
  constexpr const char* kType = "WaveElevation";
  if (auto r = check::id(kType, "sensor_id", s.sensor_id(), true)) return r;
  if (auto r = check::id(kType, "vessel_id", s.vessel_id(), false)) return r;
  if (auto r = check::stamp(kType, "stamp_ns", s.stamp_ns(), now_ns)) return r;
  if (auto r = check::in_range(kType, "elevation_m", s.elevation_m(), -kMaxElevationM, kMaxElevationM, "m")) return r;
  if (auto r = check::in_range(kType, "sensor_x_m", s.sensor_x_m(), -kMaxSensorOffsetM, kMaxSensorOffsetM, "m")) {
    return r;
  }
  if (auto r = check::in_range(kType, "sensor_y_m", s.sensor_y_m(), -kMaxSensorOffsetM, kMaxSensorOffsetM, "m")) {
    return r;
  }
  return std::nullopt;
}

check::Verdict validate(const shipauto::OwnShipState& s, StampNs now_ns) {
  constexpr const char* kType = "OwnShipState";
  if (auto r = check::id(kType, "vessel_id", s.vessel_id(), true)) return r;
  if (auto r = check::stamp(kType, "stamp_ns", s.stamp_ns(), now_ns)) return r;
  if (auto r = check::in_range(kType, "speed_mps", s.speed_mps(), 0.0, kMaxSpeedMps, "m/s")) return r;
  return std::nullopt;
}

}  // namespace shipauto::wave_estimator
