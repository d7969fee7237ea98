#pragma once
// Regular deep-water wave field seen from the Earth plane and from a hull.
//
// Frames (project-wide convention):
//   Earth plane: x east, y north (m); compass angles clockwise from north (rad).
//   Hull frame:  xi forward, eta to starboard (m), from the ship's reference point.
//   A hull point (xi, eta) of a ship at p_s with heading psi is at
//     p_s + (xi sin(psi) + eta cos(psi), xi cos(psi) - eta sin(psi)).
//
// Wave: coming FROM compass direction chi (propagating towards chi + pi),
//   k = 2 pi / lambda, omega = sqrt(g k) (deep water),
//   e = -(sin chi, cos chi) (unit propagation vector, east/north),
//   zeta(p, t) = A sin(omega t - k e.p + phi0).
// For a ship moving straight at speed V along psi, with q = chi - psi, this reads in
// the hull frame zeta = A sin(omega_e t + k cos(q) xi + k sin(q) eta + phi),
// omega_e = omega + k V cos(q); the wave estimator uses exactly that form.

namespace shipauto::sim {

// Precondition: wavelength_m > 0 and gravity_mps2 > 0 (otherwise results are NaN).
struct RegularWave {
  double amplitude_m;         // A, half the crest-to-trough height
  double wavelength_m;        // lambda
  double from_direction_rad;  // chi, compass direction the wave comes FROM
  double phase_rad;           // phi0, phase at the Earth origin at t = 0
  double gravity_mps2 = 9.81;
};

// k = 2 pi / lambda [rad/m]; NaN unless wavelength_m > 0.
double wave_number(const RegularWave& wave);
// Deep-water omega = sqrt(g k) [rad/s]; NaN if the wave is invalid.
double angular_frequency(const RegularWave& wave);
// Phase speed C = omega / k = sqrt(g / k) [m/s].
double celerity(const RegularWave& wave);

// Surface elevation [m, up positive] at Earth point (east_m, north_m) at time t_s.
double wave_elevation(const RegularWave& wave, double east_m, double north_m, double t_s);

struct HullPoint {
  double forward_m;    // xi
  double starboard_m;  // eta
};

struct Pose {
  double east_m;
  double north_m;
  double heading_rad;  // psi, compass, clockwise from north
};

struct EarthPoint {
  double east_m;
  double north_m;
};

// Earth position of a hull point of a ship at `pose`.
EarthPoint hull_point_to_earth(const Pose& pose, const HullPoint& point);

// Elevation at a hull point of a ship at `pose` (the pose at time t_s).
double elevation_at_hull_point(const RegularWave& wave, const Pose& pose, const HullPoint& point, double t_s);

// Encounter frequency omega_e = omega + k V cos(q) [rad/s] for a ship moving straight at
// speed_mps on heading_rad (q = chi - psi). Negative when the ship overtakes the waves.
double encounter_frequency(const RegularWave& wave, double heading_rad, double speed_mps);

}  // namespace shipauto::sim
