// Wave estimator tests. The synthetic data are generated here with their own formula of the
// regular wave in the Earth frame and a ship moving along a straight line (independent of
// services/simulator/core), with fixed-seed Gaussian noise.

#include "services/wave_estimator/core/wave_estimator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "services/wave_estimator/core/dispersion.hpp"
#include "services/wave_estimator/core/tone_fit.hpp"

namespace shipauto::wave {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.81;

double angle_diff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

// The "truth": a regular wave from compass direction chi met by a ship sailing straight.
struct Truth {
  double amplitude_m = 2.0;
  double wavelength_m = 100.0;
  double relative_heading_rad = 0.0;  // q = chi - psi
  double phase0_rad = 0.7;            // at the Earth origin, t = 0
  double heading_rad = 30 * kDeg;     // psi
  double speed_mps = 5.0;
  double east0_m = 120.0, north0_m = -300.0;  // ship at t = 0
  double omega_factor = 1.0;                  // != 1: a wave that violates deep-water dispersion
  double offset_m = 0.0;                      // mean elevation offset seen by the sensors

  double k() const { return 2 * kPi / wavelength_m; }
  double omega() const { return omega_factor * std::sqrt(kG * k()); }
  double chi() const { return heading_rad + relative_heading_rad; }

  // Elevation at hull point (xi, eta) at time t, evaluated in the Earth frame.
  double elevation(double xi, double eta, double t) const {
    const double ps_e = east0_m + speed_mps * t * std::sin(heading_rad);
    const double ps_n = north0_m + speed_mps * t * std::cos(heading_rad);
    const double pe = ps_e + xi * std::sin(heading_rad) + eta * std::cos(heading_rad);
    const double pn = ps_n + xi * std::cos(heading_rad) - eta * std::sin(heading_rad);
    // The wave travels towards chi + pi.
    const double travel = std::sin(chi() + kPi) * pe + std::cos(chi() + kPi) * pn;
    return offset_m + amplitude_m * std::sin(omega() * t - k() * travel + phase0_rad);
  }
  double encounter_omega() const { return omega() + k() * speed_mps * std::cos(relative_heading_rad); }
  // Delta(t) at the aft end xi_aft, centreline, from the hull-frame form.
  double delta(double t, double xi_aft) const {
    const double phi = phase0_rad + k() * (std::sin(chi()) * east0_m + std::cos(chi()) * north0_m);
    return encounter_omega() * t + k() * std::cos(relative_heading_rad) * xi_aft + phi;
  }
};

struct Feed {
  double duration_s = 120, rate_hz = 10;
  double snr_db = 20;                     // eta = A^2 / (2 sigma^2)
  double drop_fraction = 0;               // random missing samples
  double jitter_fraction = 0;             // uneven sampling: +- this fraction of the interval
  double gap_from_s = -1, gap_to_s = -1;  // a hole in all sensors
  unsigned seed = 12345;
};

// Main test array: a nested layout. The 10 m fore-aft pair (bow, forward) and the 20 m
// transverse pair at the stern keep the phases unambiguous for lambda > 20 m; the 80 m
// bow-stern and the 20 m transverse baselines give the precision.
const std::vector<SensorGeometry> kArray = {
    {"bow", 40, 0}, {"forward", 30, 0}, {"aft_port", -40, -10}, {"aft_stbd", -40, 10}};
// The brief's example: long baselines only, so lambda/2 is violated for much of the range
// and the estimator must resolve or report the aliasing.
const std::vector<SensorGeometry> kAliasedArray = {{"bow", 40, 0}, {"stern", -40, 0}, {"stbd", 0, 6}, {"port", 0, -6}};

double feed(WaveEstimator& est, const Truth& w, const Feed& f) {
  std::mt19937 rng(f.seed);
  const double sigma = w.amplitude_m / std::sqrt(2.0 * std::pow(10.0, f.snr_db / 10.0));
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double dt = 1.0 / f.rate_hz;
  const int n = static_cast<int>(std::lround(f.duration_s * f.rate_hz));
  double t_last = 0;
  for (std::size_t i = 0; i < est.sensors().size(); ++i) {
    const auto& s = est.sensors()[i];
    for (int j = 0; j < n; ++j) {
      // Jitter below half an interval keeps the times increasing.
      const double t = j * dt + f.jitter_fraction * dt * (2 * uni(rng) - 1);
      const double z = w.elevation(s.forward_m, s.starboard_m, t) + noise(rng);
      if (f.drop_fraction > 0 && uni(rng) < f.drop_fraction) continue;
      if (t >= f.gap_from_s && t < f.gap_to_s) continue;
      EXPECT_TRUE(est.add_sample(i, t, z));
      t_last = std::max(t_last, t);
    }
  }
  return t_last;
}

EstimatorSettings settings_120s() {
  EstimatorSettings s;
  s.window_s = 120;
  s.aft_end_forward_m = -50;
  return s;
}

struct Errors {
  double amplitude_rel, wavelength_rel, heading_deg, encounter_period_rel, phase_deg;
};

Errors errors_of(const Estimate& e, const Truth& w, double t_now, double xi_aft) {
  Errors r;
  r.amplitude_rel = std::abs(e.amplitude_m / w.amplitude_m - 1);
  r.wavelength_rel = std::abs(e.wavelength_m / w.wavelength_m - 1);
  r.heading_deg = std::abs(angle_diff(e.relative_heading_rad, w.relative_heading_rad)) / kDeg;
  r.encounter_period_rel = std::abs(e.encounter_period_s / (2 * kPi / std::abs(w.encounter_omega())) - 1);
  r.phase_deg = std::abs(angle_diff(e.phase_rad, w.delta(t_now, xi_aft))) / kDeg;
  return r;
}

// The brief's acceptance limits at SNR >= 20 dB over 120 s at 10 Hz.
void expect_accurate(const Estimate& e, const Truth& w, double t_now, double xi_aft, const std::string& label,
                     bool heading_measured = true) {
  ASSERT_EQ(e.status, Status::kTracking) << label << ": " << e.reason;
  const Errors r = errors_of(e, w, t_now, xi_aft);
  EXPECT_LT(r.amplitude_rel, 0.03) << label;
  EXPECT_LT(r.wavelength_rel, 0.03) << label << " " << e.reason;
  EXPECT_LT(r.heading_deg, 3.0) << label;
  EXPECT_LT(r.encounter_period_rel, 0.01) << label;
  EXPECT_LT(r.phase_deg, 3.0) << label;
  EXPECT_GT(e.quality, 0.9) << label << " " << e.reason;
  EXPECT_EQ(e.heading_measured, heading_measured) << label;
  EXPECT_GE(e.relative_heading_rad, 0.0);
  EXPECT_LT(e.relative_heading_rad, 2 * kPi);
  EXPECT_GE(e.phase_rad, 0.0);
  EXPECT_LT(e.phase_rad, 2 * kPi);
  EXPECT_NEAR(e.celerity_mps, std::sqrt(kG / w.k()) * w.omega_factor, 0.03 * std::sqrt(kG / w.k())) << label;
}

TEST(WaveEstimatorTruth, DeltaMatchesEarthFrameElevationAtAftEnd) {
  Truth w;
  w.relative_heading_rad = 135 * kDeg;
  for (double t : {0.0, 13.7, 99.1}) {
    EXPECT_NEAR(w.elevation(-50, 0, t), w.amplitude_m * std::sin(w.delta(t, -50)), 1e-9);
  }
}

// Head (0), bow (30, 60, 315), beam (90, 270), quartering (135, 225) and following (180)
// seas; lambda from 0.4 L to 3 L with L = 100 m; 20 dB; 120 s at 10 Hz; V = 5 m/s.
TEST(WaveEstimator, SweepHeadingsAndWavelengthsAt20dB) {
  const double qs[] = {0, 30, 60, 90, 135, 180, 225, 270, 315};
  const double lambdas[] = {40, 60, 100, 150, 200, 300};
  Errors worst{0, 0, 0, 0, 0};
  unsigned seed = 1;
  for (double q : qs) {
    for (double lambda : lambdas) {
      Truth w;
      w.relative_heading_rad = q * kDeg;
      w.wavelength_m = lambda;
      w.phase0_rad = 0.37 * seed;
      Feed f;
      f.seed = seed++;
      WaveEstimator est(settings_120s(), kArray);
      const double t_now = feed(est, w, f);
      const Estimate e = est.estimate(t_now, w.speed_mps);
      const std::string label = "q=" + std::to_string(q) + " lambda=" + std::to_string(lambda);
      expect_accurate(e, w, t_now, -50, label);
      const Errors r = errors_of(e, w, t_now, -50);
      worst.amplitude_rel = std::max(worst.amplitude_rel, r.amplitude_rel);
      worst.wavelength_rel = std::max(worst.wavelength_rel, r.wavelength_rel);
      worst.heading_deg = std::max(worst.heading_deg, r.heading_deg);
      worst.encounter_period_rel = std::max(worst.encounter_period_rel, r.encounter_period_rel);
      worst.phase_deg = std::max(worst.phase_deg, r.phase_deg);
    }
  }
  std::printf(
      "[ worst    ] amplitude %.2f %%, wavelength %.2f %%, heading %.2f deg, "
      "encounter period %.4f %%, phase %.2f deg\n",
      100 * worst.amplitude_rel, 100 * worst.wavelength_rel, worst.heading_deg, 100 * worst.encounter_period_rel,
      worst.phase_deg);
}

// With only long baselines the wrapped phases fit several wave vectors. The estimator may
// resolve the alias with the dispersion check or say AMBIGUOUS, but never pick a wrong one.
TEST(WaveEstimator, AliasedArrayResolvesOrReportsAmbiguousNeverWrong) {
  const double qs[] = {0, 45, 90, 135, 180};
  const double lambdas[] = {40, 60, 100, 200, 300};
  int tracking = 0, ambiguous = 0;
  unsigned seed = 500;
  for (double q : qs) {
    for (double lambda : lambdas) {
      Truth w;
      w.relative_heading_rad = q * kDeg;
      w.wavelength_m = lambda;
      Feed f;
      f.seed = seed++;
      WaveEstimator est(settings_120s(), kAliasedArray);
      const double t_now = feed(est, w, f);
      const Estimate e = est.estimate(t_now, w.speed_mps);
      const std::string label = "q=" + std::to_string(q) + " lambda=" + std::to_string(lambda);
      if (e.status == Status::kAmbiguous) {
        ++ambiguous;
        EXPECT_GE(e.candidate_wavelengths_m.size(), 2u) << label;
        // 6 %: with a 12 m transverse baseline the beam-sea wavelength at 300 m is only good
        // to ~2 % (1 sigma) at 20 dB -- the Cramer-Rao limit of that geometry, not a bug.
        bool found = false;
        for (double c : e.candidate_wavelengths_m) found |= std::abs(c / lambda - 1) < 0.06;
        EXPECT_TRUE(found) << label << ": " << e.reason;
        EXPECT_TRUE(std::isnan(e.wavelength_m));
        EXPECT_NE(e.reason.find("aliasing"), std::string::npos);
      } else {
        ++tracking;
        expect_accurate(e, w, t_now, -50, label);
      }
    }
  }
  std::printf("[ aliased  ] %d tracking, %d ambiguous of 25\n", tracking, ambiguous);
  EXPECT_GT(tracking, 10);
}

TEST(WaveEstimator, MissingSamplesUnevenSamplingAndMeanOffset) {
  Truth w;
  w.relative_heading_rad = 150 * kDeg;
  w.wavelength_m = 120;
  w.offset_m = 0.7;
  Feed f;
  f.drop_fraction = 0.25;
  f.jitter_fraction = 0.45;
  f.gap_from_s = 50;
  f.gap_to_s = 62;
  f.seed = 77;
  WaveEstimator est(settings_120s(), kArray);
  const double t_now = feed(est, w, f);
  expect_accurate(est.estimate(t_now, w.speed_mps), w, t_now, -50, "gaps+jitter+offset");
}

TEST(WaveEstimator, PhaseIsReferredToTheConfiguredAftEnd) {
  Truth w;
  w.relative_heading_rad = 20 * kDeg;
  w.wavelength_m = 90;
  EstimatorSettings s = settings_120s();
  s.aft_end_forward_m = -63.5;
  WaveEstimator est(s, kArray);
  Feed f;
  f.seed = 3;
  const double t_now = feed(est, w, f);
  const Estimate e = est.estimate(t_now, w.speed_mps);
  expect_accurate(e, w, t_now, -63.5, "aft end -63.5");
  // Delta propagated with the signed encounter frequency stays right 7 s later.
  const double later = t_now + 7.0;
  EXPECT_LT(std::abs(angle_diff(e.phase_rad + e.encounter_frequency_radps * 7.0, w.delta(later, -63.5))), 3 * kDeg);
}

// The ship (10 m/s) overtakes following waves of lambda = 40 m (C = 7.9 m/s): omega_e < 0,
// the sensors see the tone "backwards". The array must still give q = 180 deg and Delta.
TEST(WaveEstimator, ShipOvertakingFollowingWaves) {
  Truth w;
  w.relative_heading_rad = 180 * kDeg;
  w.wavelength_m = 40;
  w.speed_mps = 10;
  ASSERT_LT(w.encounter_omega(), 0);
  WaveEstimator est(settings_120s(), kArray);
  Feed f;
  f.seed = 9;
  const double t_now = feed(est, w, f);
  const Estimate e = est.estimate(t_now, w.speed_mps);
  expect_accurate(e, w, t_now, -50, "overtaking");
  EXPECT_LT(e.encounter_frequency_radps, 0);
  EXPECT_NEAR(e.encounter_frequency_radps, w.encounter_omega(), 0.01 * std::abs(w.encounter_omega()));
  EXPECT_NE(e.reason.find("overtakes"), std::string::npos);
}

TEST(WaveEstimator, FailedDispersionCheckLowersQualityAndSaysWhy) {
  Truth good, bad;
  good.relative_heading_rad = bad.relative_heading_rad = 60 * kDeg;
  bad.omega_factor = 1.25;  // omega^2/(g k) = 1.56: not a deep-water wave (or a wrong speed)
  Feed f;
  f.seed = 21;
  WaveEstimator est_good(settings_120s(), kArray), est_bad(settings_120s(), kArray);
  const double t1 = feed(est_good, good, f);
  const double t2 = feed(est_bad, bad, f);
  const Estimate eg = est_good.estimate(t1, good.speed_mps);
  const Estimate eb = est_bad.estimate(t2, bad.speed_mps);
  ASSERT_EQ(eb.status, Status::kTracking) << eb.reason;
  EXPECT_NE(eb.reason.find("dispersion check failed"), std::string::npos) << eb.reason;
  EXPECT_NE(eg.reason.find("dispersion check ok"), std::string::npos) << eg.reason;
  EXPECT_LT(eb.quality, 0.6 * eg.quality);
  // The wave vector itself is still measured (no dispersion assumption).
  EXPECT_NEAR(eb.wavelength_m, bad.wavelength_m, 0.03 * bad.wavelength_m);
  EXPECT_NEAR(angle_diff(eb.relative_heading_rad, bad.relative_heading_rad), 0, 3 * kDeg);
}

TEST(WaveEstimator, SingleSensorHeadSeasUsesDispersionWithAssumedHeading) {
  Truth w;
  w.relative_heading_rad = 0;
  w.wavelength_m = 80;
  EstimatorSettings s = settings_120s();
  s.assumed_relative_heading_rad = 0;
  WaveEstimator est(s, {{"radar", 35, 0}});
  Feed f;
  f.seed = 5;
  const double t_now = feed(est, w, f);
  const Estimate e = est.estimate(t_now, w.speed_mps);
  expect_accurate(e, w, t_now, -50, "single head", false);
  EXPECT_EQ(e.sensors_used, 1u);
  EXPECT_NE(e.reason.find("assumed"), std::string::npos);
}

TEST(WaveEstimator, SingleSensorFollowingSeasWithTwoRootsIsAmbiguous) {
  Truth w;
  w.relative_heading_rad = 180 * kDeg;
  w.wavelength_m = 100;
  EstimatorSettings s = settings_120s();
  s.assumed_relative_heading_rad = kPi;
  WaveEstimator est(s, {{"radar", 0, 0}});
  Feed f;
  f.seed = 6;
  const double t_now = feed(est, w, f);
  const Estimate e = est.estimate(t_now, w.speed_mps);
  ASSERT_EQ(e.status, Status::kAmbiguous) << e.reason;
  ASSERT_EQ(e.candidate_wavelengths_m.size(), 2u) << e.reason;
  EXPECT_TRUE(std::abs(e.candidate_wavelengths_m[0] / 100 - 1) < 0.01 ||
              std::abs(e.candidate_wavelengths_m[1] / 100 - 1) < 0.01);
  EXPECT_TRUE(std::isnan(e.wavelength_m));
  EXPECT_TRUE(std::isnan(e.phase_rad));
  // What does not depend on the root is still reported.
  EXPECT_NEAR(e.encounter_period_s, 2 * kPi / w.encounter_omega(), 0.01 * e.encounter_period_s);
  EXPECT_NEAR(e.amplitude_m, w.amplitude_m, 0.03 * w.amplitude_m);
  // Both candidates really satisfy omega_e = sqrt(g k) + k V cos q.
  for (double lam : e.candidate_wavelengths_m) {
    const double k = 2 * kPi / lam;
    EXPECT_NEAR(std::sqrt(kG * k) - k * w.speed_mps, w.encounter_omega(), 0.01 * w.encounter_omega());
  }
}

TEST(WaveEstimator, CollinearArrayFallsBackToAssumedHeading) {
  Truth w;
  w.relative_heading_rad = 0;
  w.wavelength_m = 150;
  EstimatorSettings s = settings_120s();
  WaveEstimator est(s, {{"bow", 40, 0}, {"mid", 0, 0}, {"stern", -40, 0}});
  Feed f;
  f.seed = 8;
  const double t_now = feed(est, w, f);
  const Estimate e = est.estimate(t_now, w.speed_mps);
  expect_accurate(e, w, t_now, -50, "collinear", false);
  EXPECT_NE(e.reason.find("collinear"), std::string::npos);
}

TEST(WaveEstimator, InitializingUntilEnoughEncounterCycles) {
  Truth w;
  w.relative_heading_rad = 180 * kDeg;  // T_e = 13.3 s at lambda = 100 m, V = 5 m/s
  WaveEstimator est(settings_120s(), kArray);
  Feed f;
  f.duration_s = 4;  // less than min_cycles * min_period_s = 6 s
  double t_now = feed(est, w, f);
  Estimate e = est.estimate(t_now, w.speed_mps);
  EXPECT_EQ(e.status, Status::kInitializing) << e.reason;

  WaveEstimator est2(settings_120s(), kArray);
  f.duration_s = 25;  // < 2 encounter cycles
  t_now = feed(est2, w, f);
  e = est2.estimate(t_now, w.speed_mps);
  EXPECT_EQ(e.status, Status::kInitializing) << e.reason;
  EXPECT_NE(e.reason.find("encounter cycles"), std::string::npos) << e.reason;

  WaveEstimator est3(settings_120s(), kArray);
  f.duration_s = 50;  // > 3 cycles
  t_now = feed(est3, w, f);
  e = est3.estimate(t_now, w.speed_mps);
  EXPECT_EQ(e.status, Status::kTracking) << e.reason;
}

TEST(WaveEstimator, LostWithoutSamplesOrWhenStale) {
  WaveEstimator est(EstimatorSettings{}, kArray);
  Estimate e = est.estimate(10.0, 5.0);
  EXPECT_EQ(e.status, Status::kLost);
  EXPECT_EQ(e.reason, "no samples");

  Truth w;
  Feed f;
  f.duration_s = 60;
  const double t_last = feed(est, w, f);
  EXPECT_EQ(est.estimate(t_last, w.speed_mps).status, Status::kTracking);
  e = est.estimate(t_last + 10.0, w.speed_mps);
  EXPECT_EQ(e.status, Status::kLost);
  EXPECT_NE(e.reason.find("stale"), std::string::npos) << e.reason;
  EXPECT_STREQ(to_string(e.status), "LOST");
}

TEST(WaveEstimator, StaleSensorIsDroppedOthersContinue) {
  Truth w;
  w.relative_heading_rad = 45 * kDeg;
  WaveEstimator est(settings_120s(), kArray);
  Feed f;
  f.seed = 31;
  const double t_now = feed(est, w, f);
  // Two more seconds for three sensors only: at t_now + 5 s the bow sensor is stale.
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, 0.14);
  for (double t = t_now + 0.1; t < t_now + 5.0; t += 0.1)
    for (std::size_t i = 1; i < kArray.size(); ++i)
      est.add_sample(i, t, w.elevation(kArray[i].forward_m, kArray[i].starboard_m, t) + noise(rng));
  const Estimate e = est.estimate(t_now + 5.0, w.speed_mps);
  EXPECT_EQ(e.sensors_used, 3u);
  EXPECT_NE(e.reason.find("'bow' stale"), std::string::npos) << e.reason;
  expect_accurate(e, w, t_now + 5.0, -50, "three sensors");
}

TEST(WaveEstimator, AddSampleRejectsBadInput) {
  WaveEstimator est(EstimatorSettings{}, kArray);
  EXPECT_FALSE(est.add_sample(4, 0.0, 0.0));
  EXPECT_FALSE(est.add_sample(0, std::nan(""), 0.0));
  EXPECT_FALSE(est.add_sample(0, 0.0, std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(est.add_sample(0, 1.0, 0.1));
  EXPECT_TRUE(est.add_sample(0, 1.0, 0.2));  // equal time: not backwards
  EXPECT_FALSE(est.add_sample(0, 0.9, 0.1));
  EXPECT_TRUE(est.add_sample(1, 0.5, 0.1));  // per-sensor time
}

TEST(WaveEstimator, InvalidConfigurationReportsLost) {
  EstimatorSettings s;
  s.min_period_s = 10;
  s.max_period_s = 5;
  EXPECT_TRUE(check_configuration(s, kArray).has_value());
  EXPECT_TRUE(check_configuration(EstimatorSettings{}, {}).has_value());
  EXPECT_FALSE(check_configuration(EstimatorSettings{}, kArray).has_value());
  WaveEstimator est(s, kArray);
  est.add_sample(0, 0, 0);
  const Estimate e = est.estimate(0, 0);
  EXPECT_EQ(e.status, Status::kLost);
  EXPECT_NE(e.reason.find("invalid configuration"), std::string::npos);
}

TEST(WaveEstimator, PureNoiseHasLowQuality) {
  WaveEstimator est(EstimatorSettings{}, kArray);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, 0.5);
  for (int j = 0; j < 600; ++j)
    for (std::size_t i = 0; i < kArray.size(); ++i) est.add_sample(i, 0.1 * j, noise(rng));
  const Estimate e = est.estimate(59.9, 5.0);
  EXPECT_LT(e.quality, 0.1) << e.reason;
}

// Tone fit against the Cramer-Rao bound (docs/MODELS.md section 3), one sensor, 10 and 20 dB:
// var(w) >= 12 / (eta N (N^2 - 1) Ts^2), var(A) >= 2 sigma^2 / N.
TEST(ToneFit, NearCramerRaoBound) {
  constexpr int kTrials = 60, kN = 600;
  constexpr double kTs = 0.1, kA = 1.5, kW = 0.9;
  for (double snr_db : {10.0, 20.0}) {
    const double eta = std::pow(10.0, snr_db / 10);
    const double sigma = kA / std::sqrt(2 * eta);
    std::mt19937 rng(2024);
    std::normal_distribution<double> noise(0, sigma);
    std::uniform_real_distribution<double> uni(0, 2 * kPi);
    double se_w = 0, se_a = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const double ph = uni(rng);
      SensorSeries s;
      for (int j = 0; j < kN; ++j) {
        s.t_s.push_back(j * kTs);
        s.elevation_m.push_back(kA * std::sin(kW * j * kTs + ph) + noise(rng));
      }
      ToneFitSettings ts{2 * kPi / 30, 2 * kPi / 2, 0.5 * (kN - 1) * kTs};
      const ToneFit fit = fit_common_tone({s}, ts);
      ASSERT_TRUE(fit.ok);
      se_w += std::pow(fit.omega_radps - kW, 2);
      se_a += std::pow(fit.sensors[0].amplitude_m - kA, 2);
    }
    const double crb_w = 12.0 / (eta * kN * (double(kN) * kN - 1) * kTs * kTs);
    const double crb_a = 2 * sigma * sigma / kN;
    const double ratio_w = std::sqrt(se_w / kTrials / crb_w);
    const double ratio_a = std::sqrt(se_a / kTrials / crb_a);
    std::printf("[ CRB      ] %.0f dB: rmse(w)/sqrt(CRB) = %.2f, rmse(A)/sqrt(CRB) = %.2f\n", snr_db, ratio_w, ratio_a);
    EXPECT_LT(ratio_w, 1.4);  // 60 trials: the sample RMSE itself scatters by ~10 %
    EXPECT_LT(ratio_a, 1.4);
  }
}

TEST(Dispersion, RootsSatisfyTheEncounterRelation) {
  const auto check = [](double w, double v, double q) {
    const auto roots = solve_dispersion(w, v, q, kG);
    for (const auto& r : roots) {
      const double k = r.wave_number_radpm;
      EXPECT_NEAR(std::sqrt(kG * k) + k * v * std::cos(q), r.encounter_frequency_radps, 1e-9);
      EXPECT_NEAR(std::abs(r.encounter_frequency_radps), w, 1e-12);
    }
    return roots.size();
  };
  EXPECT_EQ(check(1.0, 5.0, 0.0), 1u);      // head seas: one root
  EXPECT_EQ(check(1.0, 0.0, kPi), 1u);      // no speed: one root
  EXPECT_EQ(check(0.8, 5.0, kPi / 2), 1u);  // beam seas: omega_e = omega
  EXPECT_EQ(check(0.3, 5.0, kPi), 3u);      // following: two + one overtaking
  EXPECT_EQ(check(0.6, 5.0, kPi), 1u);      // above g/(4|c|) = 0.49: overtaking only
  EXPECT_EQ(check(0.5, 1e-12, kPi), 1u);    // tiny |c| treated as zero
  EXPECT_TRUE(solve_dispersion(0.0, 5.0, 0.0, kG).empty());
  EXPECT_TRUE(solve_dispersion(-1.0, 5.0, 0.0, kG).empty());
}

}  // namespace
}  // namespace shipauto::wave
