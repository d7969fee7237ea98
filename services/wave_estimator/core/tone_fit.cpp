#include "services/wave_estimator/core/tone_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "common/core/angles.hpp"

namespace shipauto::wave {
namespace {

// Centred copy of one sensor's data (tau = t - t_ref, y minus its mean) for conditioning.
struct Prepared {
  std::vector<double> tau;
  std::vector<double> y;
  double mean = 0;
  double total_ss = 0;
};

// Linear part at a fixed w for one sensor: coefficients, residual sum of squares and, if
// asked, the pieces of the Gauss-Newton step.
struct LinearSolution {
  bool ok = false;
  Eigen::Vector3d coef = Eigen::Vector3d::Zero();  // (a, b, c) with c relative to the mean
  double rss = 0;
  double d_dot_r = 0;       // d^T r, d = dPhi/dw * coef
  double d_perp_norm2 = 0;  // d^T P_perp d
};

LinearSolution solve_linear(const Prepared& p, double omega, bool with_step) {
  LinearSolution out;
  const std::size_t n = p.tau.size();
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  std::vector<double> s(n), c(n);
  for (std::size_t j = 0; j < n; ++j) {
    s[j] = std::sin(omega * p.tau[j]);
    c[j] = std::cos(omega * p.tau[j]);
    const Eigen::Vector3d phi(s[j], c[j], 1.0);
    g.noalias() += phi * phi.transpose();
    rhs.noalias() += phi * p.y[j];
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(g);
  if (ldlt.info() != Eigen::Success || !(std::abs(ldlt.vectorD().minCoeff()) > 1e-9 * n)) {
    return out;
  }
  out.coef = ldlt.solve(rhs);
  const double a = out.coef(0), b = out.coef(1), cc = out.coef(2);
  Eigen::Vector3d phi_d = Eigen::Vector3d::Zero();
  double dd = 0, dr = 0, rss = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double r = p.y[j] - (a * s[j] + b * c[j] + cc);
    rss += r * r;
    if (with_step) {
      const double d = p.tau[j] * (a * c[j] - b * s[j]);
      dd += d * d;
      dr += d * r;
      phi_d += Eigen::Vector3d(s[j], c[j], 1.0) * d;
    }
  }
  out.rss = rss;
  if (with_step) {
    out.d_dot_r = dr;
    out.d_perp_norm2 = std::max(0.0, dd - phi_d.dot(ldlt.solve(phi_d)));
  }
  out.ok = true;
  return out;
}

// Sum over the sensors of the residual sum of squares at w (infinity if singular).
double total_rss(const std::vector<Prepared>& data, double omega) {
  double sum = 0;
  for (const auto& p : data) {
    const LinearSolution sol = solve_linear(p, omega, false);
    if (!sol.ok) return std::numeric_limits<double>::infinity();
    sum += sol.rss;
  }
  return sum;
}

}  // namespace

ToneFit fit_common_tone(const std::vector<SensorSeries>& series, const ToneFitSettings& settings) {
  ToneFit fit;
  if (series.empty()) {
    fit.reason = "no sensors";
    return fit;
  }
  if (!(settings.min_omega_radps > 0) || !(settings.max_omega_radps > settings.min_omega_radps)) {
    fit.reason = "invalid frequency band";
    return fit;
  }
  std::vector<Prepared> data(series.size());
  double t_min = std::numeric_limits<double>::infinity();
  double t_max = -t_min;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto& s = series[i];
    if (s.t_s.size() != s.elevation_m.size() || s.t_s.size() < 4) {
      fit.reason = "sensor " + std::to_string(i) + " has fewer than 4 samples";
      return fit;
    }
    Prepared& p = data[i];
    const std::size_t n = s.t_s.size();
    p.tau.resize(n);
    p.y.resize(n);
    double mean = 0;
    for (double v : s.elevation_m) mean += v;
    mean /= static_cast<double>(n);
    p.mean = mean;
    for (std::size_t j = 0; j < n; ++j) {
      p.tau[j] = s.t_s[j] - settings.t_ref_s;
      p.y[j] = s.elevation_m[j] - mean;
      p.total_ss += p.y[j] * p.y[j];
      t_min = std::min(t_min, s.t_s[j]);
      t_max = std::max(t_max, s.t_s[j]);
    }
  }
  const double span = t_max - t_min;
  if (!(span > 0)) {
    fit.reason = "samples span no time";
    return fit;
  }

  // ---- Coarse scan: explained energy sum_i (coef^T Phi^T y - 0) on a uniform w grid.
  // exp(i w tau) is advanced by a fixed rotation per grid step (recurrence, no sincos per
  // point); the accumulated rounding over a few hundred steps is ~1e-13.
  const double w_lo = settings.min_omega_radps;
  const double w_hi = settings.max_omega_radps;
  const double step = kTwoPi / (span * std::max(2.0, settings.oversampling));
  const int grid_n = std::max(3, static_cast<int>(std::ceil((w_hi - w_lo) / step)) + 1);
  const double dw = (w_hi - w_lo) / (grid_n - 1);
  std::vector<double> power(grid_n, 0.0);
  for (const auto& p : data) {
    const std::size_t n = p.tau.size();
    std::vector<std::complex<double>> z(n), rot(n);
    for (std::size_t j = 0; j < n; ++j) {
      z[j] = std::polar(1.0, w_lo * p.tau[j]);
      rot[j] = std::polar(1.0, dw * p.tau[j]);
    }
    for (int m = 0; m < grid_n; ++m) {
      double ss = 0, cc = 0, sc = 0, s1 = 0, c1 = 0, ys = 0, yc = 0;
      for (std::size_t j = 0; j < n; ++j) {
        const double c = z[j].real(), s = z[j].imag(), y = p.y[j];
        ss += s * s;
        cc += c * c;
        sc += s * c;
        s1 += s;
        c1 += c;
        ys += y * s;
        yc += y * c;
        z[j] *= rot[j];
      }
      Eigen::Matrix3d g;
      g << ss, sc, s1, sc, cc, c1, s1, c1, static_cast<double>(n);
      const Eigen::Vector3d rhs(ys, yc, 0.0);  // sum y = 0 (centred)
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(g);
      if (ldlt.info() != Eigen::Success) continue;
      power[m] += rhs.dot(ldlt.solve(rhs));
    }
  }
  const int best = static_cast<int>(std::max_element(power.begin(), power.end()) - power.begin());
  double omega = w_lo + best * dw;
  if (best > 0 && best < grid_n - 1) {  // parabolic interpolation of the peak
    const double pm = power[best - 1], p0 = power[best], pp = power[best + 1];
    const double den = pm - 2 * p0 + pp;
    if (den < 0) omega += 0.5 * dw * (pm - pp) / den;
  }

  // ---- Variable-projection Gauss-Newton on w.
  std::size_t n_all = 0;
  for (const auto& p : data) n_all += p.tau.size();
  const double dof = std::max<double>(1.0, static_cast<double>(n_all) - 3.0 * data.size() - 1.0);
  double cost = total_rss(data, omega);
  double curvature = 0;
  for (int it = 0; it < settings.max_iterations; ++it) {
    double num = 0, den = 0;
    bool ok = true;
    for (const auto& p : data) {
      const LinearSolution sol = solve_linear(p, omega, true);
      if (!sol.ok) {
        ok = false;
        break;
      }
      num += sol.d_dot_r;
      den += sol.d_perp_norm2;
    }
    if (!ok || !(den > 0)) break;
    curvature = den;
    // Never jump further than one coarse cell: the coarse scan already chose the lobe.
    double delta = std::clamp(num / den, -dw, dw);
    // Converged once the step is statistically irrelevant (1e-4 of the 1-sigma error).
    const double sigma = std::sqrt(cost / dof / den);
    if (std::abs(delta) < 1e-4 * sigma || std::abs(delta) < 1e-14 * omega) break;
    bool improved = false;
    for (int h = 0; h < 8; ++h) {
      const double trial = std::clamp(omega + delta, w_lo, w_hi);
      const double trial_cost = total_rss(data, trial);
      if (trial_cost <= cost) {
        omega = trial;
        cost = trial_cost;
        improved = true;
        break;
      }
      delta *= 0.5;
    }
    if (!improved) break;
  }

  fit.omega_radps = omega;
  fit.at_band_edge = (omega - w_lo) < 0.5 * dw || (w_hi - omega) < 0.5 * dw;
  fit.sensors.resize(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Prepared& p = data[i];
    const LinearSolution sol = solve_linear(p, omega, false);
    if (!sol.ok) {
      fit.reason = "singular fit for sensor " + std::to_string(i);
      return fit;
    }
    SensorTone& st = fit.sensors[i];
    const double a = sol.coef(0), b = sol.coef(1);
    st.amplitude_m = std::hypot(a, b);
    st.phase_rad = std::atan2(b, a);
    st.offset_m = p.mean + sol.coef(2);
    st.residual_ss = sol.rss;
    st.total_ss = p.total_ss;
    st.samples = p.tau.size();
    // var(theta) ~ 2 sigma^2 / (A^2 N) for a tone referred to the centre of its data.
    const double sigma2 = sol.rss / std::max<double>(1.0, static_cast<double>(st.samples) - 3.0);
    st.phase_sigma_rad =
        st.amplitude_m > 0 ? std::sqrt(2.0 * sigma2 / static_cast<double>(st.samples)) / st.amplitude_m : kTwoPi;
  }
  fit.omega_sigma_radps = curvature > 0 ? std::sqrt(cost / dof / curvature) : 0.0;
  fit.ok = true;
  return fit;
}

}  // namespace shipauto::wave
