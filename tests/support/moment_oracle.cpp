#include "tests/support/moment_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace shipauto::test {

using stability::Hull;
using stability::Water;
using stability::WaveProfile;

namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

struct GaussLegendre {
  static constexpr int kN = 20;
  std::array<long double, kN> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < kN; ++i) {
      long double z = std::cos(kPiL * (i + 0.75L) / (kN + 0.5L));
      long double dp = 0;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= kN; ++k) {
          const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kN * (z * p1 - p0) / (z * z - 1);
        const long double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-19L) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
  template <class F>
  long double operator()(const F& f, long double a, long double b) const {
    const long double c = (a + b) / 2, r = (b - a) / 2;
    long double s = 0;
    for (int i = 0; i < kN; ++i) s += w[i] * f(c + r * x[i]);
    return s * r;
  }
};

const GaussLegendre& gauss() {
  static const GaussLegendre g;
  return g;
}

// Adaptive bisection with a fixed (not halved) tolerance per interval and a depth cap, so
// the cost stays bounded even where rounding keeps the estimate from settling.
template <class F>
long double adaptive(const F& f, long double a, long double b, long double whole, long double tol, int depth) {
  const long double m = (a + b) / 2;
  const long double l = gauss()(f, a, m), r = gauss()(f, m, b);
  if (std::fabs(l + r - whole) <= tol || depth >= 12) return l + r;
  return adaptive(f, a, m, l, tol, depth + 1) + adaptive(f, m, b, r, tol, depth + 1);
}

}  // namespace

long double oracle_section(long double w, long double t, long double b, long double h) {
  const long double lo = -b / 2, hi = b / 2;
  const long double y0 = std::clamp(-w / t, lo, hi);       // z = 0
  const long double yh = std::clamp((h - w) / t, lo, hi);  // z = H
  const auto wet = [&](long double y) { return w * y * y / 2 + t * y * y * y / 3; };
  return (wet(yh) - wet(y0)) + h * (hi * hi - yh * yh) / 2;  // [lo, y0] is dry
}

SectionCase classify(long double w, long double t, long double b, long double h) {
  const long double y1 = (h - w) / t, y2 = -w / t;
  if (y2 >= b / 2) return kDry;
  if (y1 <= -b / 2) return kSubmerged;
  const bool deck = y1<b / 2, bottom = y2> - b / 2;
  if (deck && bottom) return kDeckBottom;
  if (deck) return kSideDeck;
  if (bottom) return kSideBottom;
  return kBothWet;
}

OracleResult oracle(const Hull& hull, double heel, double amp, double kx, double phase, const Water& water,
                    long double rel_tol) {
  const long double t = std::tan(static_cast<long double>(heel));
  const long double b = hull.beam_m, h = hull.depth_m, d = hull.draft_m, len = hull.length_m;
  const long double a = amp, k = kx, ph = phase;
  const auto w_at = [&](long double x) { return d + a * std::sin(k * x + ph); };
  const auto m = [&](long double x) { return oracle_section(w_at(x), t, b, h); };
  // Section-case boundaries: w = ±tB/2, H ± tB/2.
  const std::array<long double, 4> wc{-t * b / 2, t * b / 2, h - t * b / 2, h + t * b / 2};
  const long double periods = std::fabs(k) * len / (2 * kPiL);
  const int n = std::max(256, static_cast<int>(std::ceil(128 * periods)));
  std::vector<long double> cuts{0, len};
  OracleResult res;
  long double x_prev = 0, w_prev = w_at(0);
  res.seen[classify(w_prev, t, b, h)] = true;
  for (int i = 1; i <= n; ++i) {
    const long double x = len * i / n, w = w_at(x);
    res.seen[classify(w, t, b, h)] = true;
    for (const long double c : wc) {
      if ((w_prev - c) * (w - c) < 0) {
        long double lo = x_prev, hi = x;
        for (int it = 0; it < 80; ++it) {
          const long double mid = (lo + hi) / 2;
          ((w_at(lo) - c) * (w_at(mid) - c) <= 0 ? hi : lo) = mid;
        }
        cuts.push_back((lo + hi) / 2);
      }
    }
    x_prev = x;
    w_prev = w;
  }
  std::sort(cuts.begin(), cuts.end());
  const long double scale = t * b * b * b / 12 * len + 1e-30L;
  // Between cuts m(x) is analytic; chunks of at most 0.25 rad of phase make Gauss–Legendre
  // converge at once, the adaptive step covers near-tangent crossings the sampling missed.
  const long double max_chunk = 0.25L / std::max(std::fabs(k), 1e-30L);
  long double sum = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const long double x0 = cuts[i], x1 = cuts[i + 1];
    if (x1 <= x0) continue;
    const int chunks = static_cast<int>(std::min(1e6L, std::ceil((x1 - x0) / max_chunk)));
    for (int j = 0; j < chunks; ++j) {
      const long double a0 = x0 + (x1 - x0) * j / chunks;
      const long double a1 = j + 1 == chunks ? x1 : x0 + (x1 - x0) * (j + 1) / chunks;
      // rel_tol relative, with a floor at the rounding noise of oracle_section in transition
      // sections (terms of size (H + A) B² cancel down to ~tB³ there).
      const long double tol = (rel_tol * scale / len + 1e-17L * (h + a) * b * b) * (a1 - a0);
      sum += adaptive(m, a0, a1, gauss()(m, a0, a1), tol, 0);
    }
  }
  res.moment = sum * water.density_kgpm3 * water.gravity_mps2;
  return res;
}

double oracle_moment(const Hull& hull, double heel, const WaveProfile& wave, const Water& water, long double rel_tol) {
  return static_cast<double>(
      oracle(hull, heel, wave.amplitude_m, 2 * kPiD / wave.wavelength_m, wave.phase_rad, water, rel_tol).moment);
}

}  // namespace shipauto::test
