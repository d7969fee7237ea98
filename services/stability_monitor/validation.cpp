#include "services/stability_monitor/validation.hpp"

#include <cmath>
#include <cstdint>

namespace shipauto::stability_monitor {

check::Verdict validate(const shipauto::WaveEstimate& s, StampNs now_ns) {
  constexpr const char* kType = "WaveEstimate";
  if (auto r = check::id(kType, "vessel_id", s.vessel_id(), true)) return r;
  if (auto r = check::stamp(kType, "stamp_ns", s.stamp_ns(), now_ns)) return r;
  if (auto r = check::stamp(kType, "source_stamp_ns", s.source_stamp_ns(), now_ns, true)) return r;
  if (auto r = check::enumerator(kType, "status", static_cast<std::uint32_t>(s.status()),
                                 static_cast<std::uint32_t>(shipauto::WAVE_LOST))) {
    return r;
  }
  const struct {
    const char* name;
    double value;
  } numbers[] = {{"amplitude_m", s.amplitude_m()},
                 {"wavelength_m", s.wavelength_m()},
                 {"wave_period_s", s.wave_period_s()},
                 {"encounter_period_s", s.encounter_period_s()},
                 {"encounter_frequency_radps", s.encounter_frequency_radps()},
                 {"celerity_mps", s.celerity_mps()},
                 {"relative_heading_deg", s.relative_heading_deg()},
                 {"phase_rad", s.phase_rad()},
                 {"quality", s.quality()}};
  for (const auto& n : numbers) {
    if (auto r = check::finite(kType, n.name, n.value)) return r;
  }
  if (auto r = check::in_range(kType, "quality", s.quality(), 0.0, 1.0, "")) return r;
  if (auto r = check::in_range(kType, "relative_heading_deg", s.relative_heading_deg(), -360.0, 360.0, "deg")) return r;
  if (auto r = check::text(kType, "reason", s.reason())) return r;
  if (s.status() == shipauto::WAVE_TRACKING) {
    using check::Bound;
    if (auto r = check::in_range(kType, "wavelength_m", s.wavelength_m(), 0.0, kMaxWavelengthM, "m", Bound::kOpen)) {
      return r;
    }
    if (auto r = check::in_range(kType, "amplitude_m", s.amplitude_m(), 0.0, kMaxAmplitudeM, "m")) return r;
    if (auto r =
            check::in_range(kType, "encounter_period_s", s.encounter_period_s(), 0.0, HUGE_VAL, "s", Bound::kOpen)) {
      return r;
    }
    if (auto r = check::in_range(kType, "encounter_frequency_radps", s.encounter_frequency_radps(),
                                 -kMaxEncounterFrequencyRadps, kMaxEncounterFrequencyRadps, "rad/s")) {
      return r;
    }
  }
  return std::nullopt;
}

check::Verdict validate(const shipauto::OwnShipState& s, StampNs now_ns, double hull_depth_m) {
  constexpr const char* kType = "OwnShipState";
  using check::Bound;
  if (auto r = check::id(kType, "vessel_id", s.vessel_id(), true)) return r;
  if (auto r = check::stamp(kType, "stamp_ns", s.stamp_ns(), now_ns)) return r;
  if (auto r = check::in_range(kType, "heel_deg", s.heel_deg(), -90.0, 90.0, "deg", Bound::kOpen, Bound::kOpen))
    return r;
  if (auto r = check::in_range(kType, "draft_m", s.draft_m(), 0.0, hull_depth_m, "m", Bound::kOpen, Bound::kOpen)) {
    return r;
  }
  if (auto r = check::in_range(kType, "speed_mps", s.speed_mps(), 0.0, kMaxSpeedMps, "m/s")) return r;
  return std::nullopt;
}

}  // namespace shipauto::stability_monitor
