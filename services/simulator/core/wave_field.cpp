#include "services/simulator/core/wave_field.hpp"

#include <cmath>
#include <limits>

#include "common/core/angles.hpp"

namespace shipauto::sim {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double wave_number(const RegularWave& wave) {
  if (!(wave.wavelength_m > 0.0)) return kNaN;
  return kTwoPi / wave.wavelength_m;
}

double angular_frequency(const RegularWave& wave) {
  if (!(wave.gravity_mps2 > 0.0)) return kNaN;
  return std::sqrt(wave.gravity_mps2 * wave_number(wave));
}

double celerity(const RegularWave& wave) { return angular_frequency(wave) / wave_number(wave); }

double wave_elevation(const RegularWave& wave, double east_m, double north_m, double t_s) {
  const double k = wave_number(wave);
  const double omega = angular_frequency(wave);
  // Unit propagation vector: towards chi + pi.
  const double e_east = -std::sin(wave.from_direction_rad);
  const double e_north = -std::cos(wave.from_direction_rad);
  const double along = e_east * east_m + e_north * north_m;
  return wave.amplitude_m * std::sin(omega * t_s - k * along + wave.phase_rad);
}

EarthPoint hull_point_to_earth(const Pose& pose, const HullPoint& point) {
  const double s = std::sin(pose.heading_rad);
  const double c = std::cos(pose.heading_rad);
  return {pose.east_m + point.forward_m * s + point.starboard_m * c,
          pose.north_m + point.forward_m * c - point.starboard_m * s};
}

double elevation_at_hull_point(const RegularWave& wave, const Pose& pose, const HullPoint& point, double t_s) {
  const EarthPoint p = hull_point_to_earth(pose, point);
  return wave_elevation(wave, p.east_m, p.north_m, t_s);
}

double encounter_frequency(const RegularWave& wave, double heading_rad, double speed_mps) {
  const double k = wave_number(wave);
  return angular_frequency(wave) + k * speed_mps * std::cos(wave.from_direction_rad - heading_rad);
}

}  // namespace shipauto::sim
