#pragma once
// Joint least-squares fit of one real tone with a common frequency to several sensors:
//   y_i(t) = a_i sin(w tau) + b_i cos(w tau) + c_i + noise,   tau = t - t_ref,
// i.e. y_i = A_i sin(w tau + theta_i) + c_i with A_i cos(theta_i) = a_i, A_i sin(theta_i) = b_i.
// Uneven sampling, gaps and a per-sensor mean offset are allowed; each sensor has its own
// sample times. All sensors see the same (encounter) frequency w.
//
// Method: a coarse scan of the band on a grid finer than the resolution 2 pi / span (the
// generalized Lomb-Scargle periodogram with floating mean, summed over the sensors), then
// Gauss-Newton on w alone with (a_i, b_i, c_i) solved linearly at every w (variable
// projection, Kaufman's Jacobian), with step halving. At convergence this is the
// maximum-likelihood estimate for white Gaussian noise, which reaches the Cramer-Rao bound
// at moderate SNR.

#include <cstddef>
#include <string>
#include <vector>

namespace shipauto::wave {

struct SensorSeries {
  std::vector<double> t_s;          // sample times (any order, may be uneven)
  std::vector<double> elevation_m;  // same size as t_s
};

struct ToneFitSettings {
  double min_omega_radps;  // search band [min, max], 0 < min < max
  double max_omega_radps;
  double t_ref_s;           // phase reference time; the centre of the data decorrelates w and theta
  double oversampling = 6;  // coarse grid step = 2 pi / (span * oversampling)
  int max_iterations = 30;
};

struct SensorTone {
  double amplitude_m = 0;  // A_i
  double phase_rad = 0;    // theta_i at t_ref, in (-pi, pi]
  double offset_m = 0;     // c_i
  double residual_ss = 0;  // sum of squared residuals [m^2]
  double total_ss = 0;     // sum of squared deviations from the sensor's mean [m^2]
  std::size_t samples = 0;
  double phase_sigma_rad = 0;  // approximate 1-sigma of theta_i (from the residual)
};

struct ToneFit {
  bool ok = false;
  std::string reason;               // why not ok
  double omega_radps = 0;           // common frequency (always > 0)
  double omega_sigma_radps = 0;     // approximate 1-sigma
  bool at_band_edge = false;        // optimum pinned at a band limit (the tone may be outside)
  std::vector<SensorTone> sensors;  // same order as the input
};

// Precondition: every sensor has >= 4 samples spanning > 0 s; violations give ok = false.
ToneFit fit_common_tone(const std::vector<SensorSeries>& series, const ToneFitSettings& settings);

}  // namespace shipauto::wave
