#include "services/wave_estimator/core/dispersion.hpp"

#include <algorithm>
#include <cmath>

namespace shipauto::wave {

std::vector<DispersionRoot> solve_dispersion(double measured_encounter_radps, double speed_mps,
                                             double relative_heading_rad, double gravity_mps2) {
  std::vector<DispersionRoot> roots;
  const double w = measured_encounter_radps;
  const double g = gravity_mps2;
  if (!(w > 0) || !(g > 0) || !std::isfinite(speed_mps) || !std::isfinite(relative_heading_rad)) {
    return roots;
  }
  const double c = speed_mps * std::cos(relative_heading_rad);
  const double sg = std::sqrt(g);
  // With s = sqrt(k):  c s^2 + sqrt(g) s - omega_e = 0.
  // |c| below this is treated as zero: then c k is < 1e-12 of sqrt(g k) for any k in range.
  if (std::abs(c) < 1e-9) {
    const double s = w / sg;
    roots.push_back({s * s, w});
    return roots;
  }
  const auto add = [&roots](double s, double omega_e) {
    if (s > 0 && std::isfinite(s)) roots.push_back({s * s, omega_e});
  };
  if (c > 0) {
    // One positive root; the form 2w/(sqrt(g)+sqrt(g+4cw)) avoids cancellation at small c.
    add(2.0 * w / (sg + std::sqrt(g + 4.0 * c * w)), w);
  } else {
    const double a = -c;  // > 0:  sqrt(g) s - a s^2 = +w  and  = -w (overtaking)
    const double disc = g - 4.0 * a * w;
    if (disc >= 0) {
      const double r = std::sqrt(disc);
      add(2.0 * w / (sg + r), w);  // = (sqrt(g) - r) / (2a), the long wave
      if (r > 0) add((sg + r) / (2.0 * a), w);
    }
    add((sg + std::sqrt(g + 4.0 * a * w)) / (2.0 * a), -w);
  }
  std::sort(roots.begin(), roots.end(),
            [](const DispersionRoot& x, const DispersionRoot& y) { return x.wave_number_radpm < y.wave_number_radpm; });
  return roots;
}

}  // namespace shipauto::wave
