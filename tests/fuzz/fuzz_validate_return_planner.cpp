// libFuzzer targets: the return planner's checks of one incoming sample
// (services/return_planner/validation.hpp) on arbitrary bytes deserialized as CDR, as its
// readers do (tests/fuzz/fuzz_sample.hpp). Built once per validation function:
// SHIPAUTO_FUZZ_SAMPLE 1 = OwnShipState (validate_planner_own_ship), 2 = TargetTrack
// (validate_target_track), 3 = ProgrammedTrack (validate_programmed_track).
#include <cmath>

#include "services/return_planner/validation.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/ProgrammedTrackPubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "tests/fuzz/fuzz_sample.hpp"

namespace {
bool plane_ok(double x, double y, double course) {
  using namespace shipauto::return_planner;
  return std::abs(x) <= kMaxPlaneM && std::abs(y) <= kMaxPlaneM && std::abs(course) <= kMaxCourseDeg;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shipauto;
  using namespace shipauto::return_planner;
  using fuzz::kFuzzNow;
#if SHIPAUTO_FUZZ_SAMPLE == 1
  return fuzz::fuzz_sample<OwnShipStatePubSubType>(
      data, size, [](const OwnShipState& s) { return validate(s, kFuzzNow); },
      [](const OwnShipState& s) {
        return plane_ok(s.x_m(), s.y_m(), s.course_deg()) && s.speed_mps() >= 0 && s.speed_mps() <= kMaxSpeedMps &&
               std::abs(s.rate_of_turn_dps()) <= kMaxRateOfTurnDps;
      });
#elif SHIPAUTO_FUZZ_SAMPLE == 2
  return fuzz::fuzz_sample<TargetTrackPubSubType>(
      data, size, [](const TargetTrack& s) { return validate(s, kFuzzNow); },
      [](const TargetTrack& s) {
        return !s.target_id().empty() && plane_ok(s.x_m(), s.y_m(), s.course_deg()) && s.speed_mps() >= 0 &&
               s.speed_mps() <= kMaxSpeedMps && std::abs(s.rate_of_turn_dps()) <= kMaxRateOfTurnDps;
      });
#elif SHIPAUTO_FUZZ_SAMPLE == 3
  return fuzz::fuzz_sample<ProgrammedTrackPubSubType>(
      data, size, [](const ProgrammedTrack& s) { return validate(s, kFuzzNow); },
      [](const ProgrammedTrack& s) { return plane_ok(s.x_m(), s.y_m(), s.course_deg()) && s.stamp_ns() > 0; });
#else
#error "SHIPAUTO_FUZZ_SAMPLE must be 1 (OwnShipState), 2 (TargetTrack) or 3 (ProgrammedTrack)"
#endif
}
