#pragma once

#include <cmath>

namespace shipauto {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to [0, 2π).
inline double wrap_two_pi(double rad) {
  double r = std::fmod(rad, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r >= kTwoPi ? 0.0 : r;
}

// Wraps an angle to (−π, π].
inline double wrap_pi(double rad) {
  double r = wrap_two_pi(rad);
  return r > kPi ? r - kTwoPi : r;
}

// Wraps degrees to [0, 360).
inline double wrap_360(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0.0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

}  // namespace shipauto
