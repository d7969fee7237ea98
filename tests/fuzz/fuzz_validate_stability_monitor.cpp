// libFuzzer targets: the stability monitor's checks of one incoming sample
// (services/stability_monitor/validation.hpp) on arbitrary bytes deserialized as CDR, as its
// readers do (tests/fuzz/fuzz_sample.hpp). Built once per validation function:
// SHIPAUTO_FUZZ_SAMPLE 1 = WaveEstimate (validate_wave_estimate), 2 = OwnShipState
// (validate_monitor_own_ship, hull depth 10 m as config/stability_monitor.yaml).
#include <cmath>

#include "services/stability_monitor/validation.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"
#include "tests/fuzz/fuzz_sample.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shipauto;
  using namespace shipauto::stability_monitor;
  using fuzz::kFuzzNow;
#if SHIPAUTO_FUZZ_SAMPLE == 1
  return fuzz::fuzz_sample<WaveEstimatePubSubType>(
      data, size, [](const WaveEstimate& s) { return validate(s, kFuzzNow); },
      [](const WaveEstimate& s) {
        const bool finite = std::isfinite(s.amplitude_m()) && std::isfinite(s.wavelength_m()) &&
                            std::isfinite(s.phase_rad()) && std::isfinite(s.encounter_frequency_radps()) &&
                            std::isfinite(s.relative_heading_deg()) && std::isfinite(s.quality());
        const bool tracked_ok = s.status() != WAVE_TRACKING ||
                                (s.wavelength_m() > 0 && s.amplitude_m() >= 0 && s.encounter_period_s() > 0 &&
                                 std::abs(s.encounter_frequency_radps()) <= kMaxEncounterFrequencyRadps);
        return finite && tracked_ok && static_cast<std::uint32_t>(s.status()) <= 3 && s.stamp_ns() > 0 &&
               s.reason().size() <= check::kMaxTextBytes;
      });
#elif SHIPAUTO_FUZZ_SAMPLE == 2
  return fuzz::fuzz_sample<OwnShipStatePubSubType>(
      data, size, [](const OwnShipState& s) { return validate(s, kFuzzNow, 10.0); },
      [](const OwnShipState& s) {
        return std::abs(s.heel_deg()) < 90 && s.draft_m() > 0 && s.draft_m() < 10.0 && std::isfinite(s.speed_mps());
      });
#else
#error "SHIPAUTO_FUZZ_SAMPLE must be 1 (WaveEstimate) or 2 (OwnShipState)"
#endif
}
