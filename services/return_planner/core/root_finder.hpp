#pragma once
// First crossing of zero by a function of time: a scan at a fixed step, then regula falsi
// (Illinois variant) inside the first bracket. The planner uses it on the closed-form heading
// of a rudder schedule (rudder_schedule.hpp: the moments the heading reaches K_b and K0).
//
// Header-only so that f (a lambda) is inlined at the call: the iteration does the same
// arithmetic as when it was written out at its one call.

#include <algorithm>
#include <cmath>
#include <limits>

namespace shipauto::planner::detail {

// Illinois steps at most; the bracket normally reaches the resolution of t in far fewer.
inline constexpr int kRootIterations = 60;

// First t in [t_from, t_to] with f(t) ≥ 0: f is sampled at t_from, t_from + step, ... (the
// last sample at t_to), and the first bracket with f(a) < 0 ≤ f(b) is refined until it is at
// the resolution of t. The result b always has f(b) ≥ 0, i.e. the target has been reached.
// NaN if f stays negative over the interval. Precondition: step > 0.
template <typename F>
[[nodiscard]] double first_root(const F& f, double t_from, double t_to, double step) {
  double fa = f(t_from);
  if (fa >= 0.0) return t_from;
  double lo = t_from;
  while (lo < t_to) {
    const double hi = std::min(t_to, lo + step);
    double fb = f(hi);
    if (fb >= 0.0) {
      // Invariant: f(a) < 0 ≤ f(b); b is returned, so the result has reached the target.
      double a = lo;
      double b = hi;
      int stale = 0;  // which end was kept last (−1 a, +1 b), for the Illinois halving
      for (int i = 0; i < kRootIterations; ++i) {
        if (!(b - a > 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(b)))) break;
        double m = (fb - fa) > 0.0 ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
        if (!(m > a && m < b)) m = 0.5 * (a + b);
        const double fm = f(m);
        if (fm >= 0.0) {
          b = m;
          fb = fm;
          if (stale == -1) fa *= 0.5;
          stale = -1;
        } else {
          a = m;
          fa = fm;
          if (stale == 1) fb *= 0.5;
          stale = 1;
        }
      }
      return b;
    }
    lo = hi;
    fa = fb;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace shipauto::planner::detail
