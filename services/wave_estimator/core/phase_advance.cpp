#include "services/wave_estimator/core/phase_advance.hpp"

#include <cmath>
#include <limits>

#include "common/core/angles.hpp"

namespace shipauto::wave {

double advance_phase(double phase_fit_rad, double encounter_frequency_radps, double dt_s) {
  if (!std::isfinite(phase_fit_rad) || !std::isfinite(encounter_frequency_radps) || !std::isfinite(dt_s)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  // Wrap the fitted phase first so that only the advance itself can be large; fmod is exact,
  // so the result carries no error beyond the rounding of omega_e * dt.
  return wrap_two_pi(wrap_two_pi(phase_fit_rad) + encounter_frequency_radps * dt_s);
}

std::optional<Estimate> advance_estimate(const Estimate& fit, double dt_s) {
  if (fit.status != Status::kTracking || !std::isfinite(dt_s)) return std::nullopt;
  const double phase = advance_phase(fit.phase_rad, fit.encounter_frequency_radps, dt_s);
  if (!std::isfinite(phase)) return std::nullopt;
  Estimate out = fit;
  out.phase_rad = phase;
  return out;
}

}  // namespace shipauto::wave
