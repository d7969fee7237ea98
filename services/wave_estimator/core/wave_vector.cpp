#include "services/wave_estimator/core/wave_vector.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>

#include "common/core/angles.hpp"

namespace shipauto::wave {
namespace {

// A candidate is kept if its chi-square is within this of the best (about 5 sigma for the
// 2-parameter difference); exact aliases have identical chi-square.
constexpr double kChi2Margin = 25.0;
// Grid cells per beamformer lobe width (2 pi / largest baseline) and the grid size cap.
constexpr double kCellsPerLobe = 8.0;
constexpr int kMaxHalfCells = 200;
constexpr std::size_t kMaxPeaks = 24;

// Wraps to (-pi, pi] exactly (std::remainder is exact; the result is a - n * kTwoPi with no
// rounding). Deliberately not shipauto::wrap_pi: that one goes through [0, 2 pi) and rounds
// small negative residuals (error up to ~4e-16; negatives above about -4e-16 become 0), which
// would perturb the least-squares residuals below; changing the common helper would in turn
// change the return planner's course differences.
double wrap_pi_exact(double a) {
  a = std::remainder(a, kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  return a;
}

struct Local {
  double x, y, w, theta;  // centred position, weight, phase
};

// Weighted LS refinement of (theta0, kx, ky) from the unwrapped residuals around a start.
WaveVectorCandidate refine(const std::vector<Local>& s, double kx, double ky) {
  WaveVectorCandidate c{kx, ky, 0.0, 0.0, 0.0};
  for (int pass = 0; pass < 4; ++pass) {
    std::complex<double> sum = 0;
    for (const auto& p : s) sum += p.w * std::polar(1.0, p.theta - c.kx_radpm * p.x - c.ky_radpm * p.y);
    const double theta0 = std::arg(sum);
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const auto& p : s) {
      const double r = wrap_pi_exact(p.theta - theta0 - c.kx_radpm * p.x - c.ky_radpm * p.y);
      const Eigen::Vector3d j(1.0, p.x, p.y);
      a.noalias() += p.w * j * j.transpose();
      b.noalias() += p.w * j * r;
    }
    const Eigen::Vector3d d = a.ldlt().solve(b);
    c.phase0_rad = theta0 + d(0);
    c.kx_radpm += d(1);
    c.ky_radpm += d(2);
    if (d.tail<2>().norm() < 1e-15) break;
  }
  std::complex<double> sum = 0;
  double wsum = 0, chi2 = 0;
  for (const auto& p : s) {
    const double r = wrap_pi_exact(p.theta - c.phase0_rad - c.kx_radpm * p.x - c.ky_radpm * p.y);
    chi2 += p.w * r * r;
    sum += p.w * std::polar(1.0, r);
    wsum += p.w;
  }
  c.phase0_rad = wrap_pi_exact(c.phase0_rad);
  c.chi2 = chi2;
  c.coherence = wsum > 0 ? std::abs(sum) / wsum : 0.0;
  return c;
}

}  // namespace

bool is_collinear(const std::vector<PhaseObservation>& sensors) {
  if (sensors.size() < 3) return true;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& s : sensors) mean += Eigen::Vector2d(s.forward_m, s.starboard_m);
  mean /= static_cast<double>(sensors.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto& s : sensors) {
    const Eigen::Vector2d d = Eigen::Vector2d(s.forward_m, s.starboard_m) - mean;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
  }
  // Eigenvalues of the symmetric 2x2 scatter matrix, closed form.
  const double half_tr = 0.5 * (sxx + syy);
  const double rad = std::hypot(0.5 * (sxx - syy), sxy);
  const double small = std::sqrt(std::max(0.0, half_tr - rad));
  const double large = std::sqrt(std::max(0.0, half_tr + rad));
  return small < 1e-3 || small < 0.01 * large;
}

WaveVectorFit fit_wave_vector(const std::vector<PhaseObservation>& sensors, double k_min_radpm, double k_max_radpm) {
  WaveVectorFit fit;
  if (sensors.size() < 3 || is_collinear(sensors) || !(k_min_radpm > 0) || !(k_max_radpm > k_min_radpm)) {
    return fit;
  }
  // Weights 1/sigma^2 and the weighted centroid (decorrelates theta0 from k).
  std::vector<Local> s;
  double wsum = 0, cx = 0, cy = 0;
  for (const auto& o : sensors) {
    const double sigma = std::max(o.phase_sigma_rad, 1e-6);
    const double w = 1.0 / (sigma * sigma);
    s.push_back({o.forward_m, o.starboard_m, w, o.phase_rad});
    wsum += w;
    cx += w * o.forward_m;
    cy += w * o.starboard_m;
  }
  cx /= wsum;
  cy /= wsum;
  double baseline = 0;
  for (auto& p : s) {
    p.x -= cx;
    p.y -= cy;
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      baseline = std::max(baseline, std::hypot(s[i].x - s[j].x, s[i].y - s[j].y));
  fit.centroid_forward_m = cx;
  fit.centroid_starboard_m = cy;

  // ---- Beamformer scan over the square |kx|, |ky| <= k_max (points outside the annulus
  // skipped). exp(-i (kx x + ky y)) = ex[m] * ey[l], so the scan is complex products only.
  const double lobe = kTwoPi / baseline;
  const int half = std::clamp(static_cast<int>(std::ceil(k_max_radpm / (lobe / kCellsPerLobe))), 4, kMaxHalfCells);
  const double h = k_max_radpm / half;
  const int side = 2 * half + 1;
  std::vector<std::complex<double>> ex(s.size() * side), ey(s.size() * side);
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int m = 0; m < side; ++m) {
      const double kv = (m - half) * h;
      ex[i * side + m] = std::polar(1.0, -kv * s[i].x);
      ey[i * side + m] = s[i].w / wsum * std::polar(1.0, s[i].theta - kv * s[i].y);
    }
  }
  constexpr double kOutside = -1.0;
  std::vector<double> coh(static_cast<std::size_t>(side) * side, kOutside);
  const double kmin2 = k_min_radpm * k_min_radpm, kmax2 = k_max_radpm * k_max_radpm;
  for (int m = 0; m < side; ++m) {
    const double kx = (m - half) * h;
    for (int l = 0; l < side; ++l) {
      const double ky = (l - half) * h;
      const double k2 = kx * kx + ky * ky;
      if (k2 < kmin2 || k2 > kmax2) continue;
      std::complex<double> sum = 0;
      for (std::size_t i = 0; i < s.size(); ++i) sum += ex[i * side + m] * ey[i * side + l];
      coh[static_cast<std::size_t>(m) * side + l] = std::abs(sum);
    }
  }
  struct Peak {
    double c;
    int m, l;
  };
  std::vector<Peak> peaks;
  for (int m = 0; m < side; ++m) {
    for (int l = 0; l < side; ++l) {
      const double c = coh[static_cast<std::size_t>(m) * side + l];
      if (c == kOutside) continue;
      bool is_max = true;
      for (int dm = -1; dm <= 1 && is_max; ++dm)
        for (int dl = -1; dl <= 1; ++dl) {
          if (dm == 0 && dl == 0) continue;
          const int mm = m + dm, ll = l + dl;
          if (mm < 0 || ll < 0 || mm >= side || ll >= side) continue;
          if (coh[static_cast<std::size_t>(mm) * side + ll] > c) {
            is_max = false;
            break;
          }
        }
      if (is_max) peaks.push_back({c, m, l});
    }
  }
  std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.c > b.c; });
  if (peaks.size() > kMaxPeaks) peaks.resize(kMaxPeaks);

  std::vector<WaveVectorCandidate> all;
  for (const auto& p : peaks) {
    WaveVectorCandidate c = refine(s, (p.m - half) * h, (p.l - half) * h);
    const double k = std::hypot(c.kx_radpm, c.ky_radpm);
    // Refinement may leave the annulus slightly (true k at its edge): allow one cell.
    if (k < k_min_radpm - h || k > k_max_radpm + h) continue;
    bool duplicate = false;
    for (const auto& o : all)
      if (std::hypot(o.kx_radpm - c.kx_radpm, o.ky_radpm - c.ky_radpm) < 0.5 * h) duplicate = true;
    if (!duplicate) all.push_back(c);
  }
  if (all.empty()) return fit;
  std::sort(all.begin(), all.end(),
            [](const WaveVectorCandidate& a, const WaveVectorCandidate& b) { return a.chi2 < b.chi2; });
  for (const auto& c : all)
    if (c.chi2 <= all.front().chi2 + kChi2Margin) fit.candidates.push_back(c);
  fit.ok = true;
  return fit;
}

}  // namespace shipauto::wave
