#pragma once
// Deep-water dispersion seen from a moving ship.
//
// A wave of wave number k met at relative heading q (wave FROM, relative to the bow,
// clockwise; 0 = head seas) by a ship at speed V has the signed encounter frequency
//   omega_e = sqrt(g k) + k V cos(q).
// A sensor only sees |omega_e|. For cos(q) >= 0 there is exactly one k for a measured
// |omega_e| > 0. For cos(q) < 0 (following/quartering seas) with c = V cos(q):
//   - omega_e = +|omega_e| has two roots when |omega_e| < g / (4 |c|), one when equal,
//     none above (the wave-following maximum of sqrt(g k) - |c| k);
//   - omega_e = -|omega_e| (the ship overtakes the waves, V |cos q| > C) always has one root.
// A plain "two roots or none" reading counts only the first kind; the overtaking root is just as
// physical, so it is listed too. Callers must not pick among several roots silently.

#include <vector>

namespace shipauto::wave {

struct DispersionRoot {
  double wave_number_radpm;          // k > 0
  double encounter_frequency_radps;  // signed omega_e (negative: the ship overtakes the waves)
};

// All roots k > 0 of |sqrt(g k) + k V cos(q)| = measured_encounter_radps, ascending in k.
// Preconditions: measured_encounter_radps > 0, gravity_mps2 > 0 (otherwise empty).
std::vector<DispersionRoot> solve_dispersion(double measured_encounter_radps, double speed_mps,
                                             double relative_heading_rad, double gravity_mps2);

}  // namespace shipauto::wave
