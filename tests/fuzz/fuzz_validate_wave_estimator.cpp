// libFuzzer targets: the wave estimator's checks of one incoming sample
// (services/wave_estimator/validation.hpp) on arbitrary bytes deserialized as CDR, as its
// readers do (tests/fuzz/fuzz_sample.hpp). Built once per validation function:
// SHIPAUTO_FUZZ_SAMPLE 1 = WaveElevation (validate_wave_elevation), 2 = OwnShipState
// (validate_estimator_own_ship).
#include <cmath>

#include "services/wave_estimator/validation.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/WaveElevationPubSubTypes.h"
#include "tests/fuzz/fuzz_sample.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shipauto;
  using namespace shipauto::wave_estimator;
  using fuzz::kFuzzNow;
#if SHIPAUTO_FUZZ_SAMPLE == 1
  return fuzz::fuzz_sample<WaveElevationPubSubType>(
      data, size, [](const WaveElevation& s) { return validate(s, kFuzzNow); },
      [](const WaveElevation& s) {
        return !s.sensor_id().empty() && s.sensor_id().size() <= check::kMaxIdBytes && s.stamp_ns() > 0 &&
               std::abs(s.elevation_m()) <= kMaxElevationM && std::isfinite(s.sensor_x_m()) &&
               std::isfinite(s.sensor_y_m());
      });
#elif SHIPAUTO_FUZZ_SAMPLE == 2
  return fuzz::fuzz_sample<OwnShipStatePubSubType>(
      data, size, [](const OwnShipState& s) { return validate(s, kFuzzNow); },
      [](const OwnShipState& s) {
        return !s.vessel_id().empty() && s.stamp_ns() > 0 && s.speed_mps() >= 0 && s.speed_mps() <= kMaxSpeedMps;
      });
#else
#error "SHIPAUTO_FUZZ_SAMPLE must be 1 (WaveElevation) or 2 (OwnShipState)"
#endif
}
