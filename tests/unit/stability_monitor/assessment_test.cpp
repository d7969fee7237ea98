// Tests of the stability assessment (docs/MODELS.md section 4).

#include "services/stability_monitor/core/assessment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <string>

namespace shipauto::stability {
namespace {

constexpr double kPiD = 3.14159265358979323846;

double deg(double d) { return d * kPiD / 180.0; }

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Independent physical check of the profile along the hull: the section integral of
// clip(z_w, 0, H)·y done directly, z_w = T + A sin(kx·x + Δ) + y tanθ with a signed kx
// (negative in following seas, no mirroring), integrated by composite 5-point
// Gauss–Legendre over many panels (m is C¹, so kinks cost ~panel³).
double brute_force_moment(const Hull& hull, double heel, double amp, double kx, double phase, const Water& water = {}) {
  const double t = std::tan(heel), b = hull.beam_m, h = hull.depth_m;
  const auto section = [&](double x) {
    const double w = hull.draft_m + amp * std::sin(kx * x + phase);
    const double lo = -b / 2, hi = b / 2;
    const double y0 = std::clamp(-w / t, lo, hi), yh = std::clamp((h - w) / t, lo, hi);
    const auto wet = [&](double y) { return w * y * y / 2 + t * y * y * y / 3; };
    return wet(yh) - wet(y0) + h * (hi * hi - yh * yh) / 2;
  };
  static const double xg[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  static const double wg[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
  constexpr int kPanels = 20000;
  const double dx = hull.length_m / kPanels;
  double sum = 0;
  for (int i = 0; i < kPanels; ++i) {
    const double c = (i + 0.5) * dx;
    for (int j = 0; j < 5; ++j) sum += wg[j] * section(c + 0.5 * dx * xg[j]);
  }
  return sum * 0.5 * dx * water.density_kgpm3 * water.gravity_mps2;
}

const Hull kShip{100, 13, 10, 4};

// The reason's prose names the level in lower case ("warning: at reference heel ...").
std::string prose(Level level) {
  std::string name = to_string(level);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

AssessmentSettings only_reference(double heel_rad) {
  AssessmentSettings s;
  s.reference_heels_rad = {heel_rad};
  return s;
}

TEST(Assessment, LevelNames) {
  // The one name table: what the monitor logs and watch, echo and export print.
  EXPECT_STREQ(to_string(Level::kNormal), "NORMAL");
  EXPECT_STREQ(to_string(Level::kCaution), "CAUTION");
  EXPECT_STREQ(to_string(Level::kWarning), "WARNING");
  EXPECT_STREQ(to_string(Level::kAlarm), "ALARM");
  EXPECT_STREQ(to_string(static_cast<Level>(7)), "UNKNOWN");
  ASSERT_EQ(kAllLevels.size(), 4u);
  for (std::size_t i = 0; i < kAllLevels.size(); ++i) EXPECT_EQ(static_cast<std::size_t>(kAllLevels[i]), i);
  EXPECT_LT(Level::kNormal, Level::kCaution);
  EXPECT_LT(Level::kWarning, Level::kAlarm);
}

TEST(Assessment, LevelForThresholds) {
  const AssessmentSettings s;  // 10 / 20 / 30 %, alarm at min ≤ 0
  EXPECT_EQ(level_for(5, 1e6, s), Level::kNormal);
  EXPECT_EQ(level_for(10, 1e6, s), Level::kCaution);
  EXPECT_EQ(level_for(19.9, 1e6, s), Level::kCaution);
  EXPECT_EQ(level_for(20, 1e6, s), Level::kWarning);
  EXPECT_EQ(level_for(30, 1e6, s), Level::kAlarm);
  EXPECT_EQ(level_for(-5, 1e6, s), Level::kNormal);  // the wave can also add moment
  EXPECT_EQ(level_for(5, 0.0, s), Level::kAlarm);    // no restoring at some phase
  EXPECT_EQ(level_for(NAN, 1e6, s), Level::kNormal);
  EXPECT_EQ(level_for(NAN, -1.0, s), Level::kAlarm);
}

TEST(Assessment, LevelsFromReferenceHeelThresholds) {
  const WaveState wave{4, 150, 0, 0.3, 0.5};
  const double ref = deg(20);
  const double calm = calm_water_moment(kShip, ref);
  const double min = minimum_over_phase(kShip, ref, 4, 150).moment_Nm;
  const double r = (calm - min) / calm * 100;
  ASSERT_GT(r, 5.0);  // λ = 1.5 L: the phase matters
  struct Row {
    double caution, warning, alarm;
    Level expected;
  };
  for (const Row row : {Row{r + 1, r + 2, r + 3, Level::kNormal}, Row{r - 1, r + 1, r + 2, Level::kCaution},
                        Row{r - 2, r - 1, r + 1, Level::kWarning}, Row{r - 3, r - 2, r - 1, Level::kAlarm}}) {
    AssessmentSettings s = only_reference(ref);
    s.caution_reduction_pct = row.caution;
    s.warning_reduction_pct = row.warning;
    s.alarm_reduction_pct = row.alarm;
    const Assessment a = assess(kShip, 0.0, wave, 0.0, s);
    ASSERT_TRUE(a.valid) << a.reason;
    EXPECT_EQ(a.level, row.expected) << a.reason;
    ASSERT_EQ(a.reference.size(), 1u);
    EXPECT_DOUBLE_EQ(a.reference[0].heel_rad, ref);
    EXPECT_NEAR(a.reference[0].reduction_pct, r, 1e-9);
    EXPECT_NEAR(a.reference[0].moment_calm_Nm, calm, 1e-6);
    EXPECT_NEAR(a.reference[0].moment_min_Nm, min, 1e-6);
    EXPECT_EQ(a.reference[0].level, row.expected);
    EXPECT_TRUE(contains(a.reason, prose(row.expected))) << a.reason;
    EXPECT_TRUE(contains(a.reason, "reference heel 20.0 deg")) << a.reason;
  }
}

TEST(Assessment, WorstHeelDrivesTheLevel) {
  // The default reference heels plus the current heel; the level is the worst of them and
  // the reason names that heel.
  const WaveState wave{5, 140, 0, 1.0, 0.4};
  const Assessment a = assess(kShip, deg(25), wave, 2.0, AssessmentSettings{});
  ASSERT_TRUE(a.valid);
  ASSERT_EQ(a.reference.size(), 3u);
  EXPECT_TRUE(a.current_heel_judged);
  Level worst = level_for(a.reduction_pct, a.moment_min_Nm, AssessmentSettings{});
  for (const HeelAssessment& h : a.reference) worst = std::max(worst, h.level);
  EXPECT_EQ(a.level, worst);
  EXPECT_TRUE(contains(a.reason, prose(a.level) + ": at ")) << a.reason;
  EXPECT_NEAR(a.moment_calm_Nm, calm_water_moment(kShip, deg(25)), 1e-6);
  EXPECT_NEAR(a.reduction_pct, (a.moment_calm_Nm - a.moment_min_Nm) / a.moment_calm_Nm * 100, 1e-9);
  EXPECT_LE(a.moment_min_Nm, a.moment_now_Nm + 1e-6);
}

TEST(Assessment, CurrentHeelAloneCanAlarm) {
  AssessmentSettings s;
  s.reference_heels_rad.clear();
  s.caution_reduction_pct = 0.0;
  s.warning_reduction_pct = 0.0;
  s.alarm_reduction_pct = 0.5;
  const Assessment a = assess(kShip, deg(12), {4, 150, 0, 0, 0}, 0.0, s);
  ASSERT_TRUE(a.valid);
  EXPECT_TRUE(a.reference.empty());
  EXPECT_EQ(a.level, Level::kAlarm) << a.reason;
  EXPECT_TRUE(contains(a.reason, "current heel 12.0 deg")) << a.reason;
}

TEST(Assessment, PhasePropagatesWithEncounterFrequency) {
  const WaveState wave{3, 120, 0, 1.0, 0.7};
  const double dt = 4.3;
  const Assessment a = assess(kShip, deg(15), wave, dt, AssessmentSettings{});
  const double expected_phase = std::fmod(1.0 + 0.7 * dt, 2 * kPiD);
  EXPECT_NEAR(a.phase_now_rad, expected_phase, 1e-12);
  EXPECT_NEAR(a.effective_phase_rad, expected_phase, 1e-12);  // head seas: no mirror
  EXPECT_DOUBLE_EQ(a.effective_wavelength_m, 120);
  EXPECT_NEAR(a.moment_now_Nm, restoring_moment(kShip, deg(15), {3, 120, expected_phase}), 1e-6);
  // Negative dt / frequency wrap into [0, 2π).
  const Assessment b = assess(kShip, deg(15), {3, 120, 0, 0.2, -1.0}, 1.0, AssessmentSettings{});
  EXPECT_NEAR(b.phase_now_rad, 0.2 - 1.0 + 2 * kPiD, 1e-12);
}

TEST(Assessment, FollowingSeasMirrorMatchesProfileRunningAft) {
  // q = π: profile sin(−k x + Δ) along the hull. The assessment mirrors it onto the model's
  // form; compare with a direct integration of the un-mirrored profile.
  const double heel = deg(18);
  for (const double q : {kPiD, deg(120), deg(200)}) {
    for (const double lambda : {70.0, 150.0, 260.0}) {
      const WaveState wave{4.5, lambda, q, 0.8, 0.0};
      const Assessment a = assess(kShip, heel, wave, 0.0, AssessmentSettings{});
      ASSERT_TRUE(a.valid);
      EXPECT_TRUE(a.following_seas);
      EXPECT_FALSE(a.heading_capped);
      EXPECT_NEAR(a.effective_wavelength_m, lambda / std::fabs(std::cos(q)), 1e-9);
      const double kx = 2 * kPiD / lambda * std::cos(q);  // negative
      const double direct = brute_force_moment(kShip, heel, 4.5, kx, 0.8);
      EXPECT_NEAR(a.moment_now_Nm, direct, 1e-8 * std::fabs(direct)) << "q=" << q;
      const double k_eff = 2 * kPiD / a.effective_wavelength_m;
      EXPECT_NEAR(restoring_moment(kShip, heel, {4.5, a.effective_wavelength_m, 0.8 - k_eff * 100}), a.moment_now_Nm,
                  1e-9 * std::fabs(direct));
      EXPECT_TRUE(contains(a.reason, "following seas")) << a.reason;
    }
  }
  // Head / oblique bow seas (cos q > 0) are not mirrored and match the direct profile too.
  for (const double q : {0.0, deg(50), deg(-70)}) {
    const Assessment a = assess(kShip, heel, {4.5, 150, q, 0.8, 0.0}, 0.0, AssessmentSettings{});
    EXPECT_FALSE(a.following_seas);
    const double direct = brute_force_moment(kShip, heel, 4.5, 2 * kPiD / 150 * std::cos(q), 0.8);
    EXPECT_NEAR(a.moment_now_Nm, direct, 1e-8 * std::fabs(direct)) << "q=" << q;
  }
}

TEST(Assessment, BeamSeasCapTheProjectedWavelength) {
  for (const double q : {kPiD / 2, deg(-90), deg(92), deg(270.5)}) {
    const Assessment a = assess(kShip, deg(10), {3, 80, q, 0.0, 0.6}, 0.0, AssessmentSettings{});
    ASSERT_TRUE(a.valid);
    EXPECT_TRUE(a.heading_capped) << q;
    EXPECT_NEAR(a.effective_wavelength_m, 80 / 0.1, 1e-9);
    EXPECT_TRUE(contains(a.reason, "near beam seas")) << a.reason;
    EXPECT_TRUE(contains(a.reason, "capped at 800.0 m")) << a.reason;
  }
  AssessmentSettings s;
  s.min_abs_cos_heading = 0.25;
  const Assessment a = assess(kShip, deg(10), {3, 80, deg(80), 0.0, 0.6}, 0.0, s);
  EXPECT_TRUE(a.heading_capped);
  EXPECT_NEAR(a.effective_wavelength_m, 320, 1e-9);
  // Just outside the cap the projection is used as is.
  const Assessment b = assess(kShip, deg(10), {3, 80, deg(80), 0.0, 0.6}, 0.0, AssessmentSettings{});
  EXPECT_FALSE(b.heading_capped);
  EXPECT_NEAR(b.effective_wavelength_m, 80 / std::cos(deg(80)), 1e-9);
  EXPECT_FALSE(contains(b.reason, "capped"));
}

TEST(Assessment, UprightLeavesTheDecisionToReferenceHeels) {
  const WaveState wave{4, 150, 0, 0.3, 0.5};
  AssessmentSettings s = only_reference(deg(20));
  s.caution_reduction_pct = 1;  // the reference heel is at least cautionary here
  for (const double heel : {0.0, 1e-12, deg(-0.01)}) {
    const Assessment a = assess(kShip, heel, wave, 0.0, s);
    ASSERT_TRUE(a.valid);
    EXPECT_FALSE(a.current_heel_judged);
    EXPECT_TRUE(std::isnan(a.reduction_pct));
    EXPECT_EQ(a.level, a.reference[0].level);
    EXPECT_GE(a.level, Level::kCaution);
    EXPECT_TRUE(contains(a.reason, "only the reference heels decide")) << a.reason;
    EXPECT_TRUE(contains(a.reason, "reference heel 20.0 deg")) << a.reason;
  }
  EXPECT_EQ(assess(kShip, 0.0, wave, 0.0, s).moment_now_Nm, 0.0);
  // No reference heels and upright: nothing to judge.
  AssessmentSettings none;
  none.reference_heels_rad.clear();
  const Assessment n = assess(kShip, 0.0, wave, 0.0, none);
  EXPECT_EQ(n.level, Level::kNormal);
  EXPECT_TRUE(contains(n.reason, "nothing to judge")) << n.reason;
}

TEST(Assessment, PortHeelUsesTheRestoringSense) {
  const WaveState wave{4, 130, 0, 1.1, 0.0};
  const Assessment stbd = assess(kShip, deg(14), wave, 0.0, AssessmentSettings{});
  const Assessment port = assess(kShip, deg(-14), wave, 0.0, AssessmentSettings{});
  EXPECT_GT(port.moment_now_Nm, 0.0);
  EXPECT_EQ(port.moment_now_Nm, stbd.moment_now_Nm);
  EXPECT_EQ(port.moment_min_Nm, stbd.moment_min_Nm);
  EXPECT_EQ(port.level, stbd.level);
}

TEST(Assessment, CalmSeaIsNormal) {
  const Assessment a = assess(kShip, deg(10), {0, 100, 0, 0, 0}, 0.0, AssessmentSettings{});
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.level, Level::kNormal) << a.reason;
  EXPECT_NEAR(a.reduction_pct, 0.0, 1e-9);
  for (const HeelAssessment& h : a.reference) EXPECT_NEAR(h.reduction_pct, 0.0, 1e-9);
  EXPECT_TRUE(contains(a.reason, "normal: ")) << a.reason;
}

TEST(Assessment, InvalidInputIsFlaggedNotNormal) {
  const WaveState good{3, 100, 0, 0, 0.5};
  const auto check = [](const Assessment& a, const std::string& what) {
    EXPECT_FALSE(a.valid);
    EXPECT_EQ(a.level, Level::kCaution);
    EXPECT_EQ(a.reason.rfind("invalid input: ", 0), 0u) << a.reason;
    EXPECT_TRUE(contains(a.reason, what)) << a.reason;
    EXPECT_TRUE(std::isnan(a.moment_now_Nm));
  };
  check(assess({100, 13, 10, 12}, 0.1, good, 0, AssessmentSettings{}), "draft_m");
  check(assess(kShip, 2.0, good, 0, AssessmentSettings{}), "heel_rad");
  check(assess(kShip, 0.1, {-1, 100, 0, 0, 0}, 0, AssessmentSettings{}), "amplitude_m");
  check(assess(kShip, 0.1, {1, 0, 0, 0, 0}, 0, AssessmentSettings{}), "wavelength_m");
  check(assess(kShip, 0.1, {1, 100, NAN, 0, 0}, 0, AssessmentSettings{}), "relative_heading");
  check(assess(kShip, 0.1, good, NAN, AssessmentSettings{}), "seconds_since_wave_stamp");
  AssessmentSettings s;
  s.warning_reduction_pct = 5;  // below caution
  check(assess(kShip, 0.1, good, 0, s), "warning_reduction_pct");
  s = AssessmentSettings{};
  s.reference_heels_rad = {0.2, kPiD / 2};
  check(assess(kShip, 0.1, good, 0, s), "reference_heels_rad[1]");
  s = AssessmentSettings{};
  s.min_abs_cos_heading = 0;
  check(assess(kShip, 0.1, good, 0, s), "min_abs_cos_heading");
  EXPECT_FALSE(validate(AssessmentSettings{}).has_value());
  EXPECT_FALSE(validate(good).has_value());
}

}  // namespace
TEST(EncounterFrequency, DeepWaterDispersionEquationsThreeAndFour) {
  // λ = 150 m: k = 0.041888 1/m, C = √(g/k) = 15.303 m/s.
  const double k = 2 * M_PI / 150.0, c = std::sqrt(9.81 / k);
  EXPECT_NEAR(encounter_frequency(150.0, 0.0, 0.0), k * c, 1e-12);
  EXPECT_NEAR(encounter_frequency(150.0, 7.5, 0.0), k * (c + 7.5), 1e-12);   // head seas
  EXPECT_NEAR(encounter_frequency(150.0, 7.5, M_PI / 2), k * c, 1e-12);      // beam seas
  EXPECT_NEAR(encounter_frequency(150.0, 7.5, M_PI), k * (c - 7.5), 1e-12);  // following
  EXPECT_LT(encounter_frequency(150.0, 20.0, M_PI), 0.0);                    // overtaking the waves
}

// The cache must not change a single bit of the result; it only skips a sweep whose
// arguments equal a stored one's. A sequence as the input-driven monitor sees it: the same
// fit with new phases, a heel that changes now and then, a new fit, a new draft, beam seas.
TEST(AssessmentCache, ResultsAreBitIdenticalToAssessWithoutACache) {
  const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const auto expect_identical = [&](const Assessment& a, const Assessment& b, int step) {
    SCOPED_TRACE("step " + std::to_string(step));
    EXPECT_TRUE(same_bits(a.moment_now_Nm, b.moment_now_Nm));
    EXPECT_TRUE(same_bits(a.moment_min_Nm, b.moment_min_Nm));
    EXPECT_TRUE(same_bits(a.moment_calm_Nm, b.moment_calm_Nm));
    EXPECT_TRUE(same_bits(a.reduction_pct, b.reduction_pct));
    EXPECT_TRUE(same_bits(a.phase_now_rad, b.phase_now_rad));
    EXPECT_TRUE(same_bits(a.effective_wavelength_m, b.effective_wavelength_m));
    EXPECT_TRUE(same_bits(a.effective_phase_rad, b.effective_phase_rad));
    ASSERT_EQ(a.reference.size(), b.reference.size());
    for (std::size_t i = 0; i < a.reference.size(); ++i) {
      EXPECT_TRUE(same_bits(a.reference[i].moment_min_Nm, b.reference[i].moment_min_Nm));
      EXPECT_TRUE(same_bits(a.reference[i].moment_calm_Nm, b.reference[i].moment_calm_Nm));
      EXPECT_TRUE(same_bits(a.reference[i].reduction_pct, b.reference[i].reduction_pct));
      EXPECT_EQ(a.reference[i].level, b.reference[i].level);
    }
    EXPECT_EQ(a.level, b.level);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.valid, b.valid);
  };
  const AssessmentSettings settings;  // three reference heels
  AssessmentCache cache;
  Hull hull = kShip;
  double heel = deg(12);
  WaveState wave{3.0, 150.0, deg(30), 0.0, 0.5};
  std::uint64_t expected_misses = 0;
  for (int step = 0; step < 200; ++step) {
    wave.phase_rad = 0.137 * step;  // a new phase every time: never a reason to recompute
    std::uint64_t new_sweeps = 0;
    if (step == 0) new_sweeps = 4;  // current heel + 3 reference heels
    if (step % 10 == 5) {           // only the current heel's sweep
      heel += deg(0.5);
      new_sweeps = 1;
    }
    if (step == 50) {  // a new fit
      wave.amplitude_m = 3.5;
      new_sweeps = 4;
    }
    if (step == 100) {  // a new draft
      hull.draft_m = 4.2;
      new_sweeps = 4;
    }
    if (step == 150) {  // near beam seas: a capped λ_eff
      wave.relative_heading_rad = deg(89);
      new_sweeps = 4;
    }
    const double since = 0.01 * (step % 7);
    const Assessment with = assess(hull, heel, wave, since, settings, {}, &cache);
    const Assessment without = assess(hull, heel, wave, since, settings, {});
    expect_identical(with, without, step);
    expected_misses += new_sweeps;
    EXPECT_EQ(cache.misses(), expected_misses) << "step " << step;
  }
  EXPECT_EQ(cache.hits() + cache.misses(), 200u * 4u);
  EXPECT_GT(cache.hits(), 700u);
}

// More distinct sweeps than slots: the oldest are replaced and recomputed, still exact.
TEST(AssessmentCache, MoreSweepsThanSlotsStayExact) {
  AssessmentCache cache;
  const Water water;
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 40; ++i) {
      const double heel = deg(1.0 + i);
      const double direct = minimum_over_phase(kShip, heel, 2.0, 120.0, water).moment_Nm;
      EXPECT_EQ(cache.minimum_over_phase(kShip, heel, 2.0, 120.0, water), direct);
    }
  }
  EXPECT_EQ(cache.misses(), 120u);  // 40 distinct keys cycled through 16 slots: never a hit
  EXPECT_EQ(cache.hits(), 0u);
  EXPECT_EQ(cache.minimum_over_phase(kShip, deg(40.0), 2.0, 120.0, water),
            minimum_over_phase(kShip, deg(40.0), 2.0, 120.0, water).moment_Nm);
  EXPECT_EQ(cache.hits(), 1u);  // the newest key is still there
}

}  // namespace shipauto::stability
