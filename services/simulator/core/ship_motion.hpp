#pragma once
// Plane kinematics of the simulated own ship (no drift: course = heading) and its roll.
// Earth plane x east, y north (m); compass angles clockwise from north (rad).

#include "services/simulator/core/wave_field.hpp"

namespace shipauto::sim {

struct ShipMotion {
  double east_m;
  double north_m;
  double course_rad;          // = heading (no drift); kept in [0, 2 pi) by advance()
  double speed_mps;           // through the water = over ground (no current)
  double rate_of_turn_radps;  // d(course)/dt, positive = turning to starboard (clockwise)
};

// State after dt_s at constant speed and rate of turn: the exact circular arc
// (a straight line when the rate is 0). Precise also for tiny rates (no V/r cancellation).
// dt_s may be negative (runs the arc backwards).
ShipMotion advance(const ShipMotion& state, double dt_s);

// The pose (position + heading) of a motion state, for wave_field.hpp.
Pose pose_of(const ShipMotion& state);

// Regular roll: heel(t) = mean + amplitude sin(2 pi t / period), heel to starboard positive.
// Precondition: period_s > 0 (otherwise heel_at returns mean_rad).
struct RollMotion {
  double mean_rad;
  double amplitude_rad;
  double period_s;
};

double heel_at(const RollMotion& roll, double t_s);

}  // namespace shipauto::sim
