// The estimator's phase advance (core/phase_advance.hpp), used by the service's
// input-driven mode: exact arithmetic (wrap-around, negative omega_e, negative dt), and on a
// synthetic regular wave the phase carried from one fit to a later (or earlier) instant
// agrees with a fresh fit there, within the fit's accuracy. The wave is generated here from
// the hull-frame form of wave_estimator.hpp, zeta = A sin(omega_e t + k cos q xi + k sin q eta
// + phi), with fixed-seed Gaussian noise.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "services/wave_estimator/core/phase_advance.hpp"

namespace shipauto::wave {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.81;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double angle_diff(double a, double b) { return std::remainder(a - b, kTwoPi); }

TEST(AdvancePhase, ExactArithmeticWithoutWrap) {
  EXPECT_DOUBLE_EQ(advance_phase(1.0, 2.0, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(advance_phase(1.0, 0.25, 2.0), 1.5);
  EXPECT_DOUBLE_EQ(advance_phase(3.0, 0.0, 1e6), 3.0);  // omega_e = 0: the phase stands still
  EXPECT_DOUBLE_EQ(advance_phase(2.5, 1.3, 0.0), 2.5);  // dt = 0: the fitted phase itself
}

TEST(AdvancePhase, WrapsForwardPastTwoPi) {
  // 6 + 1 = 7 rad -> 7 - 2 pi.
  EXPECT_NEAR(advance_phase(6.0, 1.0, 1.0), 7.0 - kTwoPi, 1e-15);
  // Many periods: 0.1 + 2 * 1000.25 = 2000.6 rad, 318 full turns.
  EXPECT_NEAR(advance_phase(0.1, 2.0, 1000.25), 2000.6 - 318 * kTwoPi, 1e-11);
  EXPECT_DOUBLE_EQ(advance_phase(kTwoPi, 0.0, 0.0), 0.0);  // exactly 2 pi is 0, never 2 pi
}

TEST(AdvancePhase, NegativeEncounterFrequencyRunsBackwardsAndWraps) {
  // The ship overtakes the waves: Delta decreases.
  EXPECT_DOUBLE_EQ(advance_phase(2.0, -0.5, 2.0), 1.0);
  // 0.5 - 1 = -0.5 rad -> 2 pi - 0.5.
  EXPECT_NEAR(advance_phase(0.5, -1.0, 1.0), kTwoPi - 0.5, 1e-15);
  EXPECT_NEAR(advance_phase(0.5, -0.33, 100.0), 0.5 - 33.0 + 6 * kTwoPi, 1e-12);
}

TEST(AdvancePhase, NegativeTimeCarriesBack) {
  EXPECT_DOUBLE_EQ(advance_phase(2.0, 1.0, -0.5), 1.5);
  EXPECT_NEAR(advance_phase(0.2, 1.0, -0.5), 0.2 - 0.5 + kTwoPi, 1e-15);
  // Negative omega_e and negative dt: forward again.
  EXPECT_NEAR(advance_phase(6.0, -2.0, -0.25), 6.5 - kTwoPi, 1e-15);
}

TEST(AdvancePhase, FittedPhaseOutsideTheRangeIsWrappedFirst) {
  EXPECT_NEAR(advance_phase(-1.0, 0.0, 0.0), kTwoPi - 1.0, 1e-15);
  EXPECT_NEAR(advance_phase(10.0, 1.0, 1.0), 11.0 - kTwoPi, 1e-14);
  EXPECT_NEAR(advance_phase(-20.0, -1.0, 3.0), -23.0 + 4 * kTwoPi, 1e-13);
}

TEST(AdvancePhase, AlwaysInZeroTwoPiAndEqualToTheUnwrappedFormula) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> phase(-50.0, 50.0), omega(-20.0, 20.0), dt(-3600.0, 3600.0);
  for (int i = 0; i < 10000; ++i) {
    const double p = phase(rng), w = omega(rng), t = dt(rng);
    const double r = advance_phase(p, w, t);
    ASSERT_GE(r, 0.0);
    ASSERT_LT(r, kTwoPi);
    // |p + w t| up to ~7e4 rad: the rounding of w * t is ~1e-11 rad there.
    ASSERT_NEAR(angle_diff(r, p + w * t), 0.0, 1e-9) << p << " " << w << " " << t;
  }
}

TEST(AdvancePhase, NonFiniteInputGivesNaN) {
  EXPECT_TRUE(std::isnan(advance_phase(kNaN, 1.0, 1.0)));
  EXPECT_TRUE(std::isnan(advance_phase(1.0, kNaN, 1.0)));
  EXPECT_TRUE(std::isnan(advance_phase(1.0, 1.0, kNaN)));
  EXPECT_TRUE(std::isnan(advance_phase(1.0, std::numeric_limits<double>::infinity(), 1.0)));
  EXPECT_TRUE(std::isnan(advance_phase(1.0, 0.0, -std::numeric_limits<double>::infinity())));
}

TEST(AdvanceEstimate, OnlyTheTrackingPhaseChanges) {
  Estimate fit;
  fit.status = Status::kTracking;
  fit.amplitude_m = 3;
  fit.wavelength_m = 150;
  fit.wave_period_s = 9.8;
  fit.encounter_period_s = 7.6;
  fit.encounter_frequency_radps = -0.8;
  fit.celerity_mps = 15.3;
  fit.relative_heading_rad = 0.5;
  fit.phase_rad = 0.3;
  fit.quality = 0.97;
  fit.reason = "dispersion check ok";
  fit.heading_measured = true;
  fit.sensors_used = 4;
  const auto e = advance_estimate(fit, 1.0);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->phase_rad, 0.3 - 0.8 + kTwoPi, 1e-15);
  EXPECT_EQ(e->status, Status::kTracking);
  EXPECT_EQ(e->amplitude_m, fit.amplitude_m);
  EXPECT_EQ(e->wavelength_m, fit.wavelength_m);
  EXPECT_EQ(e->wave_period_s, fit.wave_period_s);
  EXPECT_EQ(e->encounter_period_s, fit.encounter_period_s);
  EXPECT_EQ(e->encounter_frequency_radps, fit.encounter_frequency_radps);
  EXPECT_EQ(e->celerity_mps, fit.celerity_mps);
  EXPECT_EQ(e->relative_heading_rad, fit.relative_heading_rad);
  EXPECT_EQ(e->quality, fit.quality);
  EXPECT_EQ(e->reason, fit.reason);
  EXPECT_EQ(e->heading_measured, fit.heading_measured);
  EXPECT_EQ(e->sensors_used, fit.sensors_used);

  EXPECT_FALSE(advance_estimate(fit, kNaN));
  for (Status s : {Status::kInitializing, Status::kAmbiguous, Status::kLost}) {
    Estimate other = fit;
    other.status = s;
    EXPECT_FALSE(advance_estimate(other, 1.0)) << to_string(s);
  }
  Estimate no_phase = fit;
  no_phase.phase_rad = Estimate::kUnknown;
  EXPECT_FALSE(advance_estimate(no_phase, 1.0));
  Estimate no_omega = fit;
  no_omega.encounter_frequency_radps = Estimate::kUnknown;
  EXPECT_FALSE(advance_estimate(no_omega, 1.0));
}

// A regular deep-water wave in the hull frame of a ship at speed V.
struct HullWave {
  double amplitude_m = 2.0;
  double wavelength_m = 100.0;
  double relative_heading_rad = 30 * kDeg;
  double speed_mps = 5.0;
  double phi_rad = 0.9;

  double k() const { return kTwoPi / wavelength_m; }
  double omega_e() const { return std::sqrt(kG * k()) + k() * speed_mps * std::cos(relative_heading_rad); }
  double elevation(double xi, double eta, double t) const {
    return amplitude_m * std::sin(omega_e() * t + k() * std::cos(relative_heading_rad) * xi +
                                  k() * std::sin(relative_heading_rad) * eta + phi_rad);
  }
  double delta(double t, double xi_aft) const {
    return omega_e() * t + k() * std::cos(relative_heading_rad) * xi_aft + phi_rad;
  }
};

const std::vector<SensorGeometry> kArray = {
    {"bow", 40, 0}, {"forward", 30, 0}, {"aft_port", -40, -10}, {"aft_stbd", -40, 10}};

// Feeds samples with t in (from_s, to_s] at 10 Hz per sensor, 20 dB SNR.
void feed(WaveEstimator& est, const HullWave& w, double from_s, double to_s, std::mt19937& rng) {
  const double sigma = w.amplitude_m / std::sqrt(2.0 * std::pow(10.0, 20.0 / 10.0));
  std::normal_distribution<double> noise(0.0, sigma);
  for (long j = std::lround(from_s * 10) + 1; j <= std::lround(to_s * 10); ++j) {
    const double t = j * 0.1;
    for (std::size_t i = 0; i < est.sensors().size(); ++i) {
      const auto& s = est.sensors()[i];
      ASSERT_TRUE(est.add_sample(i, t, w.elevation(s.forward_m, s.starboard_m, t) + noise(rng)));
    }
  }
}

// Fits at t1 and t2 (each estimator with the samples up to its time); the phase of each fit
// carried to the other time must match that fit within the fits' phase accuracy (3 deg, the
// limit the estimator tests hold it to at 20 dB), and the truth.
void expect_advance_matches_refit(const HullWave& w, double t1, double t2, const std::string& label) {
  EstimatorSettings settings;
  settings.window_s = 60;
  settings.aft_end_forward_m = -50;
  WaveEstimator first(settings, kArray), second(settings, kArray);
  std::mt19937 rng1(11), rng2(11);  // the same noise on the common samples
  feed(first, w, 0.0, t1, rng1);
  feed(second, w, 0.0, t2, rng2);
  const Estimate e1 = first.estimate(t1, w.speed_mps);
  const Estimate e2 = second.estimate(t2, w.speed_mps);
  ASSERT_EQ(e1.status, Status::kTracking) << label << ": " << e1.reason;
  ASSERT_EQ(e2.status, Status::kTracking) << label << ": " << e2.reason;
  EXPECT_NEAR(e1.encounter_frequency_radps, w.omega_e(), 0.01 * std::abs(w.omega_e())) << label;

  const auto forward = advance_estimate(e1, t2 - t1);
  ASSERT_TRUE(forward) << label;
  EXPECT_LT(std::abs(angle_diff(forward->phase_rad, e2.phase_rad)), 3 * kDeg)
      << label << ": carried " << forward->phase_rad << " refit " << e2.phase_rad;
  EXPECT_LT(std::abs(angle_diff(forward->phase_rad, w.delta(t2, -50))), 3 * kDeg) << label;
  const auto back = advance_estimate(e2, t1 - t2);
  ASSERT_TRUE(back) << label;
  EXPECT_LT(std::abs(angle_diff(back->phase_rad, e1.phase_rad)), 3 * kDeg) << label;
  EXPECT_GE(forward->phase_rad, 0.0);
  EXPECT_LT(forward->phase_rad, kTwoPi);
}

TEST(AdvanceEstimate, MatchesARefitLaterOnARegularWave) {
  HullWave w;  // lambda 100 m from 30 deg off the bow at 5 m/s: omega_e > 0
  ASSERT_GT(w.omega_e(), 0);
  for (double dt : {0.1, 0.5, 2.0, 5.0, 10.0}) {
    expect_advance_matches_refit(w, 60.0, 60.0 + dt, "bow seas dt=" + std::to_string(dt));
  }
}

// The ship (10 m/s) overtakes following waves of lambda = 40 m (C = 7.9 m/s): omega_e < 0,
// Delta runs backwards.
TEST(AdvanceEstimate, MatchesARefitLaterWhenTheShipOvertakesTheWaves) {
  HullWave w;
  w.wavelength_m = 40;
  w.relative_heading_rad = 180 * kDeg;
  w.speed_mps = 10;
  ASSERT_LT(w.omega_e(), 0);
  for (double dt : {0.5, 5.0}) {
    expect_advance_matches_refit(w, 60.0, 60.0 + dt, "overtaking dt=" + std::to_string(dt));
  }
}

}  // namespace
}  // namespace shipauto::wave
