#include "services/return_planner/validation.hpp"

namespace shipauto::return_planner {

namespace {

check::Verdict position_and_course(const char* type, double x_m, double y_m, double course_deg) {
  if (auto r = check::in_range(type, "x_m", x_m, -kMaxPlaneM, kMaxPlaneM, "m")) return r;
  if (auto r = check::in_range(type, "y_m", y_m, -kMaxPlaneM, kMaxPlaneM, "m")) return r;
  if (auto r = check::in_range(type, "course_deg", course_deg, -kMaxCourseDeg, kMaxCourseDeg, "deg")) return r;
  return std::nullopt;
}

check::Verdict motion(const char* type, double speed_mps, double rate_of_turn_dps) {
  if (auto r = check::in_range(type, "speed_mps", speed_mps, 0.0, kMaxSpeedMps, "m/s")) return r;
  if (auto r =
          check::in_range(type, "rate_of_turn_dps", rate_of_turn_dps, -kMaxRateOfTurnDps, kMaxRateOfTurnDps, "deg/s")) {
    return r;
  }
  return std::nullopt;
}

}  // namespace

check::Verdict validate(const shipauto::OwnShipState& s, StampNs now_ns) {
  constexpr const char* kType = "OwnShipState";
  if (auto r = check::id(kType, "vessel_id", s.vessel_id(), true)) return r;
  if (auto r = check::stamp(kType, "stamp_ns", s.stamp_ns(), now_ns)) return r;
  if (auto r = position_and_course(kType, s.x_m(), s.y_m(), s.course_deg())) return r;
  return motion(kType, s.speed_mps(), s.rate_of_turn_dps());
}

check::Verdict validate(const shipauto::TargetTrack& s, StampNs now_ns) {
  constexpr const char* kType = "TargetTrack";
  if (auto r = check::id(kType, "target_id", s.target_id(), true)) return r;
  if (auto r = check::stamp(kType, "stamp_ns", s.stamp_ns(), now_ns)) return r;
  if (auto r = position_and_course(kType, s.x_m(), s.y_m(), s.course_deg())) return r;
  return motion(kType, s.speed_mps(), s.rate_of_turn_dps());
}

check::Verdict validate(const shipauto::ProgrammedTrack& s, StampNs now_ns) {
  constexpr const char* kType = "ProgrammedTrack";
  if (auto r = check::id(kType, "vessel_id", s.vessel_id(), true)) return r;
  if (auto r = check::stamp(kType, "stamp_ns", s.stamp_ns(), now_ns)) return r;
  return position_and_course(kType, s.x_m(), s.y_m(), s.course_deg());
}

}  // namespace shipauto::return_planner
