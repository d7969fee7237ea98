#pragma once

#include "common/core/sample_check.hpp"
#include "common/core/time.hpp"
#include "shipauto_idl/OwnShipState.h"
#include "shipauto_idl/WaveElevation.h"

namespace shipauto::wave_estimator {

// The checks of one incoming sample (README "Rejected samples"): nullopt when the sample
// may be used, otherwise why not, naming the field and the value. `now_ns` is this host's
// UTC clock (stamps may be at most check::kMaxFutureNs ahead of it). What depends on the
// configuration or on earlier samples (known sensor ids, time order per sensor) is checked
// by the node.

// WaveElevation: sensor_id (required) and vessel_id (may be empty) ids, stamp, elevation
// within ±kMaxElevationM, sensor position within ±kMaxSensorOffsetM of the reference point.
check::Verdict validate(const shipauto::WaveElevation& s, StampNs now_ns);

// OwnShipState as the estimator uses it: vessel_id, stamp, speed_mps in [0, kMaxSpeedMps].
check::Verdict validate(const shipauto::OwnShipState& s, StampNs now_ns);

inline constexpr double kMaxElevationM = 100.0;      // far above any sea state (H ≈ 30 m)
inline constexpr double kMaxSensorOffsetM = 1000.0;  // hull frame; the longest ships are < 500 m
inline constexpr double kMaxSpeedMps = 50.0;         // ~97 kn
// One sensor's samples must be at least this far apart in stamp (at most 200 samples/s):
// the estimator keeps window_s + stale_after_s of samples and its fit costs grow with
// their number, so a sensor flooding samples must not be able to stall it.
inline constexpr StampNs kMinSampleIntervalNs = 5'000'000;

}  // namespace shipauto::wave_estimator
