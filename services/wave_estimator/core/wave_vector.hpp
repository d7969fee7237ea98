#pragma once
// Wave vector from the phases of one tone at several sensors (n >= 3, not collinear).
//
// Hull frame: xi forward, eta to starboard (m). A regular wave reads at sensor i
//   zeta_i = A sin(w tau + theta_i),  theta_i = theta_0 + kx (xi_i - xi_c) + ky (eta_i - eta_c)
// (mod 2 pi), with (kx, ky) = (k cos q, k sin q) and (xi_c, eta_c) the weighted centroid.
//
// Phases are only known modulo 2 pi, so when sensors are >= lambda/2 apart along the wave
// several wave vectors fit equally well (spatial aliasing: the reciprocal lattice of the
// baselines). Instead of assuming the spacing precondition, all wave vectors with
// |k| in [k_min, k_max] are scanned (beamformer: coherence of theta_i - k.r_i), every local
// maximum is refined by weighted least squares on the unwrapped residuals, and every
// candidate that fits the phases as well as the best one (chi-square margin) is returned.
// The caller resolves a remaining alias (e.g. with the dispersion relation) and says so.

#include <cstddef>
#include <vector>

namespace shipauto::wave {

struct PhaseObservation {
  double forward_m;
  double starboard_m;
  double phase_rad;        // theta_i
  double phase_sigma_rad;  // 1-sigma, > 0
};

struct WaveVectorCandidate {
  double kx_radpm;    // k cos q (forward component)
  double ky_radpm;    // k sin q (starboard component)
  double phase0_rad;  // theta_0 at the centroid
  double chi2;        // sum of ((residual)/sigma)^2
  double coherence;   // |sum w exp(i residual)| / sum w, in [0, 1]
};

struct WaveVectorFit {
  bool ok = false;
  double centroid_forward_m = 0;
  double centroid_starboard_m = 0;
  // Candidates fitting as well as the best (chi2 <= best + margin), best chi2 first.
  std::vector<WaveVectorCandidate> candidates;
};

// True if the sensor positions span (numerically) only a line or a point: the smallest
// principal extent is below 1 % of the largest (or below 1 mm).
bool is_collinear(const std::vector<PhaseObservation>& sensors);

// Preconditions: >= 3 non-collinear sensors, 0 < k_min < k_max.
WaveVectorFit fit_wave_vector(const std::vector<PhaseObservation>& sensors, double k_min_radpm, double k_max_radpm);

}  // namespace shipauto::wave
