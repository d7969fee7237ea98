#pragma once

#include <cstddef>

#include "common/core/sample_check.hpp"
#include "common/core/time.hpp"
#include "shipauto_idl/OwnShipState.h"
#include "shipauto_idl/ProgrammedTrack.h"
#include "shipauto_idl/TargetTrack.h"

namespace shipauto::return_planner {

// The checks of one incoming sample (README "Rejected samples"): nullopt when the sample
// may be used, otherwise why not, naming the field and the value. `now_ns` is this host's
// UTC clock (stamps may be at most check::kMaxFutureNs ahead of it). Positions are in the
// local tangent plane, so ±kMaxPlaneM covers any sensible plane; courses may be given in
// [0, 360) or (−180, 180] (they are wrapped), so ±360° is accepted.

// OwnShipState as the planner uses it: vessel_id, stamp, x_m, y_m, course_deg,
// speed_mps in [0, kMaxSpeedMps], |rate_of_turn_dps| ≤ kMaxRateOfTurnDps.
check::Verdict validate(const shipauto::OwnShipState& s, StampNs now_ns);

// TargetTrack: target_id (required), stamp, x_m, y_m, course_deg, speed_mps,
// rate_of_turn_dps as for OwnShipState.
check::Verdict validate(const shipauto::TargetTrack& s, StampNs now_ns);

// ProgrammedTrack: vessel_id, stamp, x_m, y_m, course_deg.
check::Verdict validate(const shipauto::ProgrammedTrack& s, StampNs now_ns);

inline constexpr double kMaxPlaneM = 1e7;  // 10 000 km from the plane's origin
inline constexpr double kMaxCourseDeg = 360.0;
inline constexpr double kMaxSpeedMps = 50.0;
inline constexpr double kMaxRateOfTurnDps = 30.0;
// Targets tracked at once (the plan's cost grows with their number); a TargetTrack of a new
// target_id beyond this is dropped until older ones age out (planner.max_target_age_s).
inline constexpr std::size_t kMaxTargets = 256;

}  // namespace shipauto::return_planner
