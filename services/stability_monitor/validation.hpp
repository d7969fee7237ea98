#pragma once

#include "common/core/sample_check.hpp"
#include "common/core/time.hpp"
#include "shipauto_idl/OwnShipState.h"
#include "shipauto_idl/WaveEstimate.h"

namespace shipauto::stability_monitor {

// The checks of one incoming sample (README "Rejected samples"): nullopt when the sample
// may be used, otherwise why not, naming the field and the value. `now_ns` is this host's
// UTC clock (stamps may be at most check::kMaxFutureNs ahead of it).

// WaveEstimate: vessel_id, stamp_ns, source_stamp_ns (0: none), status one of the four
// declared values, every number finite, quality in [0, 1], relative heading within ±360°,
// reason at most check::kMaxTextBytes; when WAVE_TRACKING (the only status whose numbers
// are used) also wavelength in (0, kMaxWavelengthM], amplitude in [0, kMaxAmplitudeM],
// encounter period > 0 and |encounter frequency| ≤ kMaxEncounterFrequencyRadps.
check::Verdict validate(const shipauto::WaveEstimate& s, StampNs now_ns);

// OwnShipState as the monitor uses it: vessel_id, stamp, |heel| < 90°, draft in
// (0, hull_depth_m), speed in [0, kMaxSpeedMps].
check::Verdict validate(const shipauto::OwnShipState& s, StampNs now_ns, double hull_depth_m);

inline constexpr double kMaxAmplitudeM = 50.0;
inline constexpr double kMaxWavelengthM = 10000.0;  // ocean swell is < 1 km long
// The phase is propagated as Δ + ω_e·(t − t0): a bound keeps it finite (|ω_e| = 20 rad/s
// is an encounter period of 0.31 s, far below the estimator's band).
inline constexpr double kMaxEncounterFrequencyRadps = 20.0;
inline constexpr double kMaxSpeedMps = 50.0;

}  // namespace shipauto::stability_monitor
