#include "services/wave_estimator/core/wave_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdarg>
#include <cstdio>
#include <limits>

#include "common/core/angles.hpp"
#include "services/wave_estimator/core/dispersion.hpp"
#include "services/wave_estimator/core/tone_fit.hpp"
#include "services/wave_estimator/core/wave_vector.hpp"

namespace shipauto::wave {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Quality factors for failed checks (a multiplicative penalty keeps the ordering of fits).
constexpr double kDispersionPenalty = 0.5;
constexpr double kBandEdgePenalty = 0.5;

std::string format(const char* fmt, ...) {
  char buf[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

void append(std::string& reason, const std::string& text) {
  if (text.empty()) return;
  if (!reason.empty()) reason += "; ";
  reason += text;
}

// Wave quantities of one interpretation: true-convention wave vector and signed omega_e.
struct Interpretation {
  double kx, ky;   // (k cos q, k sin q) of the real wave
  double omega_e;  // signed
  double omega;    // intrinsic, >= 0
  double k() const { return std::hypot(kx, ky); }
  double dispersion_ratio(double g) const { return omega * omega / (g * k()); }
};

// The observed tone has frequency |omega_e| > 0 and a wave vector (kx, ky) in the
// observed sign convention; if omega_e - V kx < 0 the ship overtakes the wave, which then
// really runs the other way with omega_e < 0 (zeta = A sin(w t + th) = A sin(-w t + pi - th)).
Interpretation interpret(double omega_m, double kx_obs, double ky_obs, double speed) {
  const double omega_int = omega_m - speed * kx_obs;
  if (omega_int >= 0) return {kx_obs, ky_obs, omega_m, omega_int};
  return {-kx_obs, -ky_obs, -omega_m, -omega_int};
}

// Phase in the true convention from the observed one (see interpret()).
double true_phase(double observed, double omega_e) { return omega_e >= 0 ? observed : kPi - observed; }

}  // namespace

const char* to_string(Status status) {
  switch (status) {
    case Status::kInitializing: return "INITIALIZING";
    case Status::kTracking: return "TRACKING";
    case Status::kAmbiguous: return "AMBIGUOUS";
    case Status::kLost: return "LOST";
  }
  return "UNKNOWN";
}

std::optional<std::string> check_configuration(const EstimatorSettings& s, const std::vector<SensorGeometry>& sensors) {
  const auto finite_pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (sensors.empty()) return std::string("no sensors configured");
  for (const auto& g : sensors)
    if (!std::isfinite(g.forward_m) || !std::isfinite(g.starboard_m))
      return "sensor '" + g.id + "' has a non-finite position";
  if (!finite_pos(s.window_s)) return std::string("window_s must be > 0");
  if (!(s.min_cycles >= 0) || !std::isfinite(s.min_cycles)) return std::string("min_cycles must be >= 0");
  if (!finite_pos(s.min_period_s) || !finite_pos(s.max_period_s) || !(s.max_period_s > s.min_period_s))
    return std::string("need 0 < min_period_s < max_period_s");
  if (!finite_pos(s.stale_after_s)) return std::string("stale_after_s must be > 0");
  if (!finite_pos(s.gravity_mps2)) return std::string("gravity_mps2 must be > 0");
  if (!std::isfinite(s.aft_end_forward_m)) return std::string("aft_end_forward_m must be finite");
  if (!std::isfinite(s.assumed_relative_heading_rad)) return std::string("assumed_relative_heading_rad must be finite");
  if (!finite_pos(s.min_wavelength_m) || !finite_pos(s.max_wavelength_m) || !(s.max_wavelength_m > s.min_wavelength_m))
    return std::string("need 0 < min_wavelength_m < max_wavelength_m");
  if (!finite_pos(s.dispersion_tolerance)) return std::string("dispersion_tolerance must be > 0");
  if (!(s.alias_dispersion_margin >= 0) || !std::isfinite(s.alias_dispersion_margin))
    return std::string("alias_dispersion_margin must be >= 0");
  if (s.min_samples_per_sensor < 4) return std::string("min_samples_per_sensor must be >= 4");
  return std::nullopt;
}

WaveEstimator::WaveEstimator(EstimatorSettings settings, std::vector<SensorGeometry> sensors)
    : settings_(settings),
      sensors_(std::move(sensors)),
      config_error_(check_configuration(settings_, sensors_)),
      samples_(sensors_.size()) {}

bool WaveEstimator::add_sample(std::size_t sensor_index, double t_s, double elevation_m) {
  if (sensor_index >= samples_.size() || !std::isfinite(t_s) || !std::isfinite(elevation_m)) return false;
  auto& buf = samples_[sensor_index];
  if (!buf.empty() && t_s < buf.back().t_s) return false;
  buf.push_back({t_s, elevation_m});
  const double keep_from = t_s - (settings_.window_s + settings_.stale_after_s);
  while (!buf.empty() && buf.front().t_s < keep_from) buf.pop_front();
  return true;
}

Estimate WaveEstimator::estimate(double t_now_s, double speed_mps) const {
  Estimate e;
  const EstimatorSettings& cfg = settings_;
  if (config_error_) {
    e.reason = "invalid configuration: " + *config_error_;
    return e;
  }
  if (!std::isfinite(t_now_s) || !std::isfinite(speed_mps)) {
    e.reason = "time or speed not finite";
    return e;
  }

  // ---- Gather the window per sensor; drop stale sensors.
  std::vector<std::size_t> used;
  std::vector<SensorSeries> series;
  std::string notes;
  bool any_sample = false;
  double newest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    SensorSeries s;
    double last = -std::numeric_limits<double>::infinity();
    for (const auto& smp : samples_[i]) {
      if (smp.t_s > t_now_s) break;  // future samples (relative to t_now) are not used
      any_sample = true;
      last = smp.t_s;
      if (smp.t_s > t_now_s - cfg.window_s) {
        s.t_s.push_back(smp.t_s);
        s.elevation_m.push_back(smp.elevation_m);
      }
    }
    newest = std::max(newest, last);
    if (s.t_s.empty() || t_now_s - last > cfg.stale_after_s) {
      if (std::isfinite(last)) append(notes, "sensor '" + sensors_[i].id + "' stale, not used");
      continue;
    }
    if (s.t_s.size() < cfg.min_samples_per_sensor) {
      append(notes, "sensor '" + sensors_[i].id + "' has too few samples, not used");
      continue;
    }
    used.push_back(i);
    series.push_back(std::move(s));
  }
  if (!any_sample) {
    e.reason = "no samples";
    return e;
  }
  if (!std::isfinite(newest) || t_now_s - newest > cfg.stale_after_s) {
    e.reason = format("stale: newest sample %.1f s old (limit %.1f s)", t_now_s - newest, cfg.stale_after_s);
    return e;
  }
  e.sensors_used = used.size();
  if (used.empty()) {
    e.status = Status::kInitializing;
    e.reason = "too few samples in the window";
    append(e.reason, notes);
    return e;
  }
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min, t_sum = 0;
  std::size_t n_total = 0;
  for (const auto& s : series) {
    t_min = std::min(t_min, s.t_s.front());
    t_max = std::max(t_max, s.t_s.back());
    for (double t : s.t_s) t_sum += t;
    n_total += s.t_s.size();
  }
  const double span = t_max - t_min;
  if (span < cfg.min_cycles * cfg.min_period_s || span <= 0) {
    e.status = Status::kInitializing;
    e.reason =
        format("window holds %.1f s of data, fewer than %.1f cycles of the shortest period", span, cfg.min_cycles);
    append(e.reason, notes);
    return e;
  }

  // ---- 1. Common tone.
  ToneFitSettings tfs;
  tfs.min_omega_radps = kTwoPi / cfg.max_period_s;
  tfs.max_omega_radps = kTwoPi / cfg.min_period_s;
  tfs.t_ref_s = t_sum / static_cast<double>(n_total);
  const ToneFit tone = fit_common_tone(series, tfs);
  if (!tone.ok) {
    e.reason = "tone fit failed: " + tone.reason;
    append(e.reason, notes);
    return e;
  }
  const double omega_m = tone.omega_radps;
  const double dt_now = t_now_s - tfs.t_ref_s;
  double rss = 0, tss = 0, amp_num = 0, amp_den = 0;
  for (const auto& st : tone.sensors) {
    rss += st.residual_ss;
    tss += st.total_ss;
    amp_num += static_cast<double>(st.samples) * st.amplitude_m;
    amp_den += static_cast<double>(st.samples);
  }
  e.amplitude_m = amp_num / amp_den;
  e.encounter_period_s = kTwoPi / omega_m;
  double quality = tss > 0 ? std::clamp(1.0 - rss / tss, 0.0, 1.0) : 0.0;
  if (tone.at_band_edge) {
    quality *= kBandEdgePenalty;
    append(notes, format("encounter period %.2f s at the edge of the band [%.1f, %.1f] s", e.encounter_period_s,
                         cfg.min_period_s, cfg.max_period_s));
  }
  const double cycles = span * omega_m / kTwoPi;
  const double g = cfg.gravity_mps2;
  const double k_min = kTwoPi / cfg.max_wavelength_m;
  const double k_max = kTwoPi / cfg.min_wavelength_m;

  // Fills the wavelength-dependent fields from one interpretation and the true-convention
  // phase at a hull point (xi, eta) at t_now.
  const auto fill = [&](const Interpretation& w, double phase_at_point, double xi, double eta) {
    const double k = w.k();
    e.wavelength_m = kTwoPi / k;
    e.encounter_frequency_radps = w.omega_e;
    e.wave_period_s = w.omega > 0 ? kTwoPi / w.omega : kNaN;
    e.celerity_mps = w.omega / k;
    e.relative_heading_rad = wrap_two_pi(std::atan2(w.ky, w.kx));
    e.phase_rad = wrap_two_pi(phase_at_point + w.kx * (cfg.aft_end_forward_m - xi) + w.ky * (0.0 - eta));
  };

  std::vector<PhaseObservation> obs;
  for (std::size_t j = 0; j < used.size(); ++j) {
    const auto& g_i = sensors_[used[j]];
    const auto& st = tone.sensors[j];
    obs.push_back({g_i.forward_m, g_i.starboard_m, st.phase_rad, st.phase_sigma_rad});
  }

  if (obs.size() >= 3 && !is_collinear(obs)) {
    // ---- 2. Wave vector from the phases.
    e.heading_measured = true;
    const WaveVectorFit wv = fit_wave_vector(obs, k_min, k_max);
    if (!wv.ok) {
      e.reason = "no wave vector in the wavelength range fits the sensor phases";
      append(e.reason, notes);
      return e;
    }
    struct Option {
      WaveVectorCandidate c;
      Interpretation w;
      double ratio;
    };
    std::vector<Option> opts;
    for (const auto& c : wv.candidates) {
      const Interpretation w = interpret(omega_m, c.kx_radpm, c.ky_radpm, speed_mps);
      opts.push_back({c, w, w.dispersion_ratio(g)});
    }
    std::sort(opts.begin(), opts.end(), [](const Option& a, const Option& b) {
      return std::abs(std::log(a.ratio)) < std::abs(std::log(b.ratio));
    });
    const auto plausible = [&](const Option& o) { return std::abs(o.ratio - 1.0) <= cfg.dispersion_tolerance; };
    std::size_t passing = 0;
    for (const auto& o : opts)
      if (plausible(o)) ++passing;
    // An alias is resolved only if the best interpretation passes the check and the next
    // one is clearly worse (by alias_dispersion_margin in |ln(omega^2/(g k))|).
    const bool resolved = opts.size() == 1 || (plausible(opts[0]) &&
                                               std::abs(std::log(opts[1].ratio)) - std::abs(std::log(opts[0].ratio)) >=
                                                   cfg.alias_dispersion_margin);
    std::string why;
    if (!resolved) {
      e.status = Status::kAmbiguous;
      for (const auto& o : opts)
        if (passing == 0 || plausible(o)) e.candidate_wavelengths_m.push_back(kTwoPi / o.w.k());
      std::sort(e.candidate_wavelengths_m.begin(), e.candidate_wavelengths_m.end());
      why = format(
          "%zu wave vectors fit the sensor phases (spatial aliasing: spacing >= lambda/2); "
          "%zu pass the dispersion check, which cannot tell them apart",
          opts.size(), passing);
    } else {
      const Option& best = opts.front();
      e.status = Status::kTracking;
      const double phase_c = true_phase(best.c.phase0_rad + omega_m * dt_now, best.w.omega_e);
      fill(best.w, phase_c, wv.centroid_forward_m, wv.centroid_starboard_m);
      quality *= best.c.coherence;
      if (opts.size() > 1)
        why = format(
            "%zu wave vectors fit the sensor phases (spatial aliasing); the dispersion check "
            "selects lambda=%.1f m",
            opts.size(), e.wavelength_m);
      else
        why = "wave vector from the sensor phases";
      if (best.w.omega_e < 0) append(why, "the ship overtakes the waves (omega_e < 0)");
      if (std::abs(best.ratio - 1.0) > cfg.dispersion_tolerance) {
        quality *= kDispersionPenalty;
        append(why, format("dispersion check failed: omega^2/(gk)=%.2f", best.ratio));
      } else {
        append(why, format("dispersion check ok: omega^2/(gk)=%.3f", best.ratio));
      }
    }
    e.reason = why;
  } else {
    // ---- 3. Dispersion relation with the assumed relative heading.
    const double q = cfg.assumed_relative_heading_rad;
    const std::vector<DispersionRoot> all = solve_dispersion(omega_m, speed_mps, q, g);
    std::vector<DispersionRoot> roots;
    for (const auto& r : all)
      if (r.wave_number_radpm >= k_min && r.wave_number_radpm <= k_max) roots.push_back(r);
    const std::string src = obs.size() == 1 ? "one sensor" : "collinear sensors";
    if (roots.size() == 1) {
      e.status = Status::kTracking;
      const DispersionRoot& r = roots.front();
      const double k = r.wave_number_radpm;
      const Interpretation w{k * std::cos(q), k * std::sin(q), r.encounter_frequency_radps, std::sqrt(g * k)};
      // Delta from every sensor, combined by a weighted circular mean; its coherence tells
      // whether the sensors agree with the assumed heading.
      std::complex<double> sum = 0;
      double wsum = 0;
      for (const auto& o : obs) {
        const double ph = true_phase(o.phase_rad + omega_m * dt_now, w.omega_e);
        const double delta = ph + w.kx * (cfg.aft_end_forward_m - o.forward_m) - w.ky * o.starboard_m;
        const double wt = 1.0 / std::max(1e-12, o.phase_sigma_rad * o.phase_sigma_rad);
        sum += wt * std::polar(1.0, delta);
        wsum += wt;
      }
      fill(w, std::arg(sum), cfg.aft_end_forward_m, 0.0);
      if (obs.size() > 1) quality *= std::abs(sum) / wsum;
      e.reason = format(
          "%s: wavelength from the dispersion relation with the assumed relative "
          "heading %.1f deg",
          src.c_str(), rad_to_deg(wrap_two_pi(q)));
      if (w.omega_e < 0) append(e.reason, "the ship overtakes the waves (omega_e < 0)");
    } else {
      e.status = Status::kAmbiguous;
      e.relative_heading_rad = wrap_two_pi(q);
      for (const auto& r : roots) e.candidate_wavelengths_m.push_back(kTwoPi / r.wave_number_radpm);
      std::sort(e.candidate_wavelengths_m.begin(), e.candidate_wavelengths_m.end());
      e.reason = roots.empty()
                     ? format(
                           "%s: no wavelength in [%.0f, %.0f] m satisfies the dispersion relation "
                           "at the assumed relative heading %.1f deg",
                           src.c_str(), cfg.min_wavelength_m, cfg.max_wavelength_m, rad_to_deg(wrap_two_pi(q)))
                     : format(
                           "%s: %zu wavelengths satisfy the dispersion relation at the assumed "
                           "relative heading %.1f deg (following seas)",
                           src.c_str(), roots.size(), rad_to_deg(wrap_two_pi(q)));
    }
  }
  if (cycles < cfg.min_cycles) {
    e.status = Status::kInitializing;
    e.reason = format("window holds %.1f encounter cycles (need %.1f); ", cycles, cfg.min_cycles) + e.reason;
  }
  e.quality = std::clamp(quality, 0.0, 1.0);
  append(e.reason, format("explained variance %.0f %%", tss > 0 ? 100.0 * (1.0 - rss / tss) : 0.0));
  append(e.reason, notes);
  return e;
}

}  // namespace shipauto::wave
