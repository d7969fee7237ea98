#pragma once
// Carrying a fitted wave estimate to a later (or earlier) instant without refitting.
//
// The estimate's phase is Delta(t) = omega_e t + k cos(q) xi_aft + phi (wave_estimator.hpp),
// so between fits it advances linearly at the signed encounter frequency:
//   Delta(t) = Delta(t_fit) + omega_e (t - t_fit),  wrapped to [0, 2 pi).
// Every other quantity of the regular-wave model (amplitude, wavelength, heading, periods)
// is constant in time. Used by the service's input-driven mode (estimator.publish_on_sample):
// one WaveEstimate per accepted elevation sample at the cost of this addition, not of a fit.

#include "services/wave_estimator/core/wave_estimator.hpp"

namespace shipauto::wave {

// Delta at t = t_fit + dt_s [rad, [0, 2 pi)], from Delta at t_fit [rad, any value] and the
// signed encounter frequency [rad/s]; dt_s may be negative. NaN if any input is not finite.
double advance_phase(double phase_fit_rad, double encounter_frequency_radps, double dt_s);

// `fit` carried dt_s seconds on: a copy with phase_rad advanced by advance_phase(); nullopt
// unless `fit` is TRACKING with a finite phase and encounter frequency (only then is the
// phase known), or dt_s is not finite.
std::optional<Estimate> advance_estimate(const Estimate& fit, double dt_s);

}  // namespace shipauto::wave
