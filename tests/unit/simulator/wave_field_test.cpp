// Simulator wave field and kinematics. The expected values use the hull-frame form of the
// wave that the wave estimator assumes, so simulator and estimator agree by test.

#include "services/simulator/core/wave_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/core/angles.hpp"
#include "services/simulator/core/ship_motion.hpp"

namespace shipauto::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

TEST(WaveField, DeepWaterQuantities) {
  const RegularWave w{1.0, 100.0, 0.0, 0.0};
  EXPECT_NEAR(wave_number(w), 2 * kPi / 100, 1e-15);
  EXPECT_NEAR(angular_frequency(w), std::sqrt(9.81 * 2 * kPi / 100), 1e-14);
  EXPECT_NEAR(celerity(w), std::sqrt(9.81 * 100 / (2 * kPi)), 1e-12);
  EXPECT_TRUE(std::isnan(wave_number(RegularWave{1.0, 0.0, 0.0, 0.0})));
}

TEST(WaveField, CrestsTravelAwayFromTheFromDirection) {
  // From the north-east (45 deg): crests move towards south-west at the celerity.
  const RegularWave w{1.3, 80.0, 45 * kDeg, 0.4};
  const double c = celerity(w);
  const double t = 7.3;
  const double de = -c * t * std::sin(45 * kDeg), dn = -c * t * std::cos(45 * kDeg);
  EXPECT_NEAR(wave_elevation(w, 10 + de, -20 + dn, t), wave_elevation(w, 10, -20, 0), 1e-12);
  // Along the crest line (perpendicular to the propagation) the elevation is the same.
  EXPECT_NEAR(wave_elevation(w, 10 + 33 * std::cos(45 * kDeg), -20 - 33 * std::sin(45 * kDeg), 2.0),
              wave_elevation(w, 10, -20, 2.0), 1e-12);
  EXPECT_NEAR(wave_elevation(w, 0, 0, 0), 1.3 * std::sin(0.4), 1e-15);
}

TEST(WaveField, HullPointToEarth) {
  const Pose pose{100, 200, 90 * kDeg};  // heading east: forward = east, starboard = south
  const EarthPoint p = hull_point_to_earth(pose, {10, 3});
  EXPECT_NEAR(p.east_m, 110, 1e-12);
  EXPECT_NEAR(p.north_m, 197, 1e-12);
}

// elevation_at_hull_point of a ship sailing straight equals
//   A sin(omega_e t + k cos(q) xi + k sin(q) eta + phi),  omega_e = omega + k V cos q,
// with phi = phi0 + k (sin chi x0 + cos chi y0): the form the estimator fits.
TEST(WaveField, ElevationAtHullPointMatchesHullFrameFormula) {
  for (double q_deg : {0.0, 35.0, 90.0, 140.0, 180.0, 250.0, 300.0}) {
    for (double lambda : {40.0, 100.0, 300.0}) {
      const double psi = 200 * kDeg, v = 6.0, x0 = -55, y0 = 310;
      const RegularWave w{1.7, lambda, psi + q_deg * kDeg, 0.9};
      const double k = 2 * kPi / lambda, omega = std::sqrt(9.81 * k), q = q_deg * kDeg;
      const double chi = w.from_direction_rad;
      const double phi = w.phase_rad + k * (std::sin(chi) * x0 + std::cos(chi) * y0);
      const double omega_e = omega + k * v * std::cos(q);
      EXPECT_NEAR(encounter_frequency(w, psi, v), omega_e, 1e-12);
      ShipMotion m{x0, y0, psi, v, 0.0};
      for (double t : {0.0, 3.3, 47.0}) {
        const ShipMotion at = advance(m, t);
        for (const HullPoint hp : {HullPoint{0, 0}, HullPoint{-50, 0}, HullPoint{40, -6}, HullPoint{-12, 9}}) {
          const double expected = w.amplitude_m * std::sin(omega_e * t + k * std::cos(q) * hp.forward_m +
                                                           k * std::sin(q) * hp.starboard_m + phi);
          EXPECT_NEAR(elevation_at_hull_point(w, pose_of(at), hp, t), expected, 1e-9)
              << "q=" << q_deg << " lambda=" << lambda << " t=" << t;
        }
      }
    }
  }
}

TEST(ShipMotion, StraightLine) {
  const ShipMotion m{10, 20, 30 * kDeg, 4.0, 0.0};
  const ShipMotion n = advance(m, 25.0);
  EXPECT_NEAR(n.east_m, 10 + 100 * std::sin(30 * kDeg), 1e-12);
  EXPECT_NEAR(n.north_m, 20 + 100 * std::cos(30 * kDeg), 1e-12);
  EXPECT_NEAR(n.course_rad, 30 * kDeg, 1e-15);
  EXPECT_EQ(n.speed_mps, 4.0);
  const ShipMotion back = advance(n, -25.0);
  EXPECT_NEAR(back.east_m, 10, 1e-12);
  EXPECT_NEAR(back.north_m, 20, 1e-12);
}

TEST(ShipMotion, CircularArc) {
  // Starboard turn from north at 5 m/s, 1 deg/s: radius V/r, centre to starboard (east).
  const double r = 1 * kDeg, v = 5.0, radius = v / r;
  const ShipMotion m{0, 0, 0, v, r};
  const ShipMotion quarter = advance(m, 90.0);
  EXPECT_NEAR(quarter.east_m, radius, 1e-9);
  EXPECT_NEAR(quarter.north_m, radius, 1e-9);
  EXPECT_NEAR(quarter.course_rad, 90 * kDeg, 1e-12);
  const ShipMotion full = advance(m, 360.0);
  EXPECT_NEAR(full.east_m, 0, 1e-9);
  EXPECT_NEAR(full.north_m, 0, 1e-9);
  EXPECT_NEAR(std::remainder(full.course_rad, 2 * kPi), 0, 1e-12);
  // Every point lies on the circle about (radius, 0); steps compose exactly.
  ShipMotion s = m;
  for (int i = 0; i < 37; ++i) {
    s = advance(s, 7.0);
    EXPECT_NEAR(std::hypot(s.east_m - radius, s.north_m), radius, 1e-9);
  }
  const ShipMotion one = advance(m, 259.0);
  EXPECT_NEAR(s.east_m, one.east_m, 1e-9);
  EXPECT_NEAR(s.north_m, one.north_m, 1e-9);
  // Port turn mirrors it.
  const ShipMotion port = advance(ShipMotion{0, 0, 0, v, -r}, 90.0);
  EXPECT_NEAR(port.east_m, -radius, 1e-9);
  EXPECT_NEAR(port.course_rad, 270 * kDeg, 1e-12);
}

TEST(ShipMotion, TinyRateIsContinuousWithStraight) {
  const ShipMotion a = advance(ShipMotion{0, 0, 1.0, 7.0, 1e-12}, 10.0);
  const ShipMotion b = advance(ShipMotion{0, 0, 1.0, 7.0, 0.0}, 10.0);
  EXPECT_NEAR(a.east_m, b.east_m, 1e-9);
  EXPECT_NEAR(a.north_m, b.north_m, 1e-9);
  // Around the series switch (r dt / 2 = 1e-3) both branches match the closed form
  // V/r (cos psi0 - cos(psi0 + r dt)), V/r (sin(psi0 + r dt) - sin psi0) in long double.
  for (double r : {2e-4 * 0.999, 2e-4 * 1.001, 3e-7, 0.05}) {
    const ShipMotion c = advance(ShipMotion{0, 0, 0.3, 7.0, r}, 10.0);
    const long double lr = r, psi0 = 0.3L, tt = 10.0L, vv = 7.0L;
    const long double e = vv / lr * (std::cos(psi0) - std::cos(psi0 + lr * tt));
    const long double n = vv / lr * (std::sin(psi0 + lr * tt) - std::sin(psi0));
    EXPECT_NEAR(c.east_m, static_cast<double>(e), 1e-9) << r;
    EXPECT_NEAR(c.north_m, static_cast<double>(n), 1e-9) << r;
  }
}

TEST(ShipMotion, RollAndWrap) {
  const RollMotion roll{2 * kDeg, 5 * kDeg, 12.0};
  EXPECT_NEAR(heel_at(roll, 0), 2 * kDeg, 1e-15);
  EXPECT_NEAR(heel_at(roll, 3.0), 7 * kDeg, 1e-12);
  EXPECT_NEAR(heel_at(roll, 9.0), -3 * kDeg, 1e-12);
  EXPECT_EQ(heel_at(RollMotion{0.1, 0.2, 0.0}, 5.0), 0.1);
  EXPECT_NEAR(wrap_two_pi(-0.5), 2 * kPi - 0.5, 1e-15);
  EXPECT_NEAR(wrap_two_pi(7.0), 7.0 - 2 * kPi, 1e-15);
  EXPECT_LT(wrap_two_pi(-1e-18), 2 * kPi);
}

}  // namespace
}  // namespace shipauto::sim
