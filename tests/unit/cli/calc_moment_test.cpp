// `shipauto calc moment` (services/cli/calc_moment.hpp): the reference table through the
// command's JSON, the paper's Table 1 ship, bad arguments, the section cases; and
// stability::restoring_moment_segment, which `shipauto figures` uses for Fig. 5.

#include "services/cli/calc_moment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "common/runtime/exit_codes.hpp"
#include "services/stability_monitor/core/restoring_moment.hpp"
#include "tests/support/csv_table.hpp"
#include "tests/support/moment_oracle.hpp"

#ifndef SHIPAUTO_TEST_DATA_DIR
#error "SHIPAUTO_TEST_DATA_DIR must be defined (path to tests/data)"
#endif

namespace shipauto::cli {
namespace {

constexpr double kPiD = 3.14159265358979323846;
double deg(double d) { return d * kPiD / 180.0; }

double tolerance(double expected) { return std::max(1e-9 * std::fabs(expected), 1e-3); }

MomentArgs table1(double heel_deg) {
  MomentArgs a;
  a.length_m = 100;
  a.beam_m = 13;
  a.depth_m = 10;
  a.draft_m = 4;
  a.heel_deg = heel_deg;
  a.amplitude_m = 4;
  a.wavelength_m = 100;
  a.phase_deg = 0;
  return a;
}

struct Outcome {
  int code;
  std::string out, err;
};

Outcome run(const MomentArgs& a, bool json) {
  std::ostringstream out, err;
  const int code = calc_moment(a, json, out, err);
  return {code, out.str(), err.str()};
}

nlohmann::json run_json(const MomentArgs& a) {
  const Outcome r = run(a, true);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  return nlohmann::json::parse(r.out);
}

// Parses argv through the registered subcommand the way main does; returns the exit code.
Outcome run_cli(std::vector<std::string> args) {
  CLI::App app{"test", "shipauto"};
  auto* calc = app.add_subcommand("calc");
  Action action;
  add_calc_moment_command(*calc, action);
  args.insert(args.begin(), {"shipauto", "calc", "moment"});
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return {runtime::kExitBadConfig, "", e.what()};
  }
  if (!action) return {-1, "", "no action set"};
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code = action();
  const std::string out = testing::internal::GetCapturedStdout();
  return {code, out, testing::internal::GetCapturedStderr()};
}

std::vector<std::string> table1_argv(double heel_deg) {
  return {"--length",     "100",
          "--beam",       "13",
          "--depth",      "10",
          "--draft",      "4",
          "--heel-deg",   std::to_string(heel_deg),
          "--amplitude",  "4",
          "--wavelength", "100",
          "--phase-deg",  "0"};
}

TEST(CalcMoment, TableOneShipAtThirtyDegrees) {
  const nlohmann::json j = run_json(table1(30));
  const double m = j.at("restoring_moment_Nm").get<double>();
  EXPECT_NEAR(m, 90053062.9, 1e-9 * 90053062.9);  // tests/data/reference/restoring_moment.csv
  EXPECT_NEAR(j.at("restoring_moment_cos_heel_Nm").get<double>(), m * std::cos(deg(30)), 1e-15 * m);
  EXPECT_EQ(j.at("inputs").at("draft_m").get<double>(), 4.0);
  EXPECT_EQ(j.at("inputs").at("density_kgpm3").get<double>(), 1025.0);
  EXPECT_EQ(j.at("inputs").at("gravity_mps2").get<double>(), 9.81);
  // Full precision: the JSON number is the model's double, bit for bit.
  EXPECT_EQ(m, stability::restoring_moment({100, 13, 10, 4}, deg(30), {4, 100, 0}));
}

TEST(CalcMoment, PaperQuotedTotalsAreTheCosHeelReading) {
  const std::array<double, 3> heel{10, 30, 60}, mx{3.020e7, 9.005e7, 1.834e8}, paper{3.0e7, 7.8e7, 9.2e7};
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json j = run_json(table1(heel[i]));
    EXPECT_NEAR(j.at("restoring_moment_Nm").get<double>(), mx[i], 5e-4 * mx[i]);
    EXPECT_NEAR(j.at("restoring_moment_cos_heel_Nm").get<double>(), paper[i], 1e-2 * paper[i]);
  }
}

TEST(CalcMoment, ReferenceTableThroughJson) {
  const auto table = test::read_csv(std::string(SHIPAUTO_TEST_DATA_DIR) + "/reference/restoring_moment.csv");
  int rows = 0;
  for (const auto& row : table) {
    // L,B,H,T,theta_deg,A,lambda,Delta_deg,rho,g,Mx_Nm
    std::array<double, 11> v{};
    std::size_t i = 0;
    for (const char* column : {"L", "B", "H", "T", "theta_deg", "A", "lambda", "Delta_deg", "rho", "g", "Mx_Nm"}) {
      ASSERT_EQ(row.count(column), 1u) << column;
      v[i++] = test::num(row.at(column));
    }
    const std::string line = row.at("L") + "," + row.at("theta_deg") + "," + row.at("A") + "," + row.at("lambda") +
                             "," + row.at("Delta_deg");
    MomentArgs a;
    a.length_m = v[0];
    a.beam_m = v[1];
    a.depth_m = v[2];
    a.draft_m = v[3];
    a.heel_deg = v[4];
    a.amplitude_m = v[5];
    a.wavelength_m = v[6];
    a.phase_deg = v[7];
    a.density_kgpm3 = v[8];
    a.gravity_mps2 = v[9];
    const nlohmann::json j = run_json(a);
    EXPECT_NEAR(j.at("restoring_moment_Nm").get<double>(), v[10], tolerance(v[10])) << line;
    ++rows;
  }
  EXPECT_GE(rows, 100);
}

TEST(CalcMoment, TextOutput) {
  const Outcome r = run(table1(30), false);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("M_x = 9.005306e+07 N·m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("heel = 30 deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lambda = 100 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("M_x·cos(heel) = 7.798824e+07 N·m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("paper"), std::string::npos) << r.out;
}

TEST(CalcMoment, BadValuesNameTheArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::string, MomentArgs>> cases = [&] {
    std::vector<std::pair<std::string, MomentArgs>> c;
    const auto with = [&](const char* option, auto change) {
      MomentArgs a = table1(30);
      change(a);
      c.emplace_back(option, a);
    };
    with("--length", [&](MomentArgs& a) { a.length_m = 0; });
    with("--length", [&](MomentArgs& a) { a.length_m = -5; });
    with("--length", [&](MomentArgs& a) { a.length_m = nan; });
    with("--beam", [&](MomentArgs& a) { a.beam_m = 0; });
    with("--beam", [&](MomentArgs& a) { a.beam_m = inf; });
    with("--depth", [&](MomentArgs& a) { a.depth_m = -1; });
    with("--draft", [&](MomentArgs& a) { a.draft_m = 0; });
    with("--draft", [&](MomentArgs& a) { a.draft_m = 10; });
    with("--draft", [&](MomentArgs& a) { a.draft_m = 12; });
    with("--heel-deg", [&](MomentArgs& a) { a.heel_deg = 90; });
    with("--heel-deg", [&](MomentArgs& a) { a.heel_deg = -90; });
    with("--heel-deg", [&](MomentArgs& a) { a.heel_deg = nan; });
    with("--amplitude", [&](MomentArgs& a) { a.amplitude_m = -0.1; });
    with("--amplitude", [&](MomentArgs& a) { a.amplitude_m = inf; });
    with("--wavelength", [&](MomentArgs& a) { a.wavelength_m = 0; });
    with("--wavelength", [&](MomentArgs& a) { a.wavelength_m = -100; });
    with("--phase-deg", [&](MomentArgs& a) { a.phase_deg = inf; });
    with("--density", [&](MomentArgs& a) { a.density_kgpm3 = 0; });
    with("--gravity", [&](MomentArgs& a) { a.gravity_mps2 = -9.81; });
    with("--gravity", [&](MomentArgs& a) { a.gravity_mps2 = nan; });
    return c;
  }();
  for (const auto& [option, args] : cases) {
    const Outcome r = run(args, true);
    EXPECT_EQ(r.code, runtime::kExitBadConfig) << option;
    EXPECT_TRUE(r.out.empty()) << option << ": " << r.out;
    EXPECT_NE(r.err.find(option + ":"), std::string::npos) << option << ": " << r.err;
  }
  MomentArgs a = table1(30);
  a.draft_m = 12;
  EXPECT_EQ(validate(a).value_or(""), "--draft: must be less than --depth (10), got 12");
  // Edges that are allowed.
  a = table1(-89.9);
  a.amplitude_m = 0;
  a.phase_deg = -1e6;
  EXPECT_FALSE(validate(a).has_value());
}

TEST(CalcMoment, CommandLineParsing) {
  Outcome r = run_cli([] {
    auto v = table1_argv(30);
    v.push_back("--json");
    return v;
  }());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out).at("restoring_moment_Nm").get<double>(), 90053062.9, 1e-9 * 90053062.9);
  // A negative heel is a value, not an option; the moment is antisymmetric.
  r = run_cli([] {
    auto v = table1_argv(0);
    v[9] = "-30";
    v.push_back("--json");
    v.push_back("--density");
    v.push_back("1000");
    return v;
  }());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("inputs").at("density_kgpm3").get<double>(), 1000.0);
  EXPECT_NEAR(j.at("restoring_moment_Nm").get<double>(), -90053062.9 * 1000 / 1025, 1e-9 * 90053062.9);
  // Missing and unparsable options: CLI11's ParseError names the option (main: exit 2).
  r = run_cli({"--length", "100", "--beam", "13", "--depth", "10", "--draft", "4", "--heel-deg", "30", "--amplitude",
               "4", "--phase-deg", "0"});
  EXPECT_EQ(r.code, runtime::kExitBadConfig);
  EXPECT_NE(r.err.find("--wavelength"), std::string::npos) << r.err;
  r = run_cli([] {
    auto v = table1_argv(30);
    v[1] = "abc";
    return v;
  }());
  EXPECT_EQ(r.code, runtime::kExitBadConfig);
  EXPECT_NE(r.err.find("--length"), std::string::npos) << r.err;
  // Value checks happen in the action.
  r = run_cli([] {
    auto v = table1_argv(30);
    v[7] = "12";
    return v;
  }());
  EXPECT_EQ(r.code, runtime::kExitBadConfig);
  EXPECT_NE(r.err.find("--draft: must be less than --depth (10), got 12"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(CalcMoment, SectionCasesOfThePaperExperiment) {
  // Seed 000's description of Fig. 5: at 10° the waterline always crosses the starboard
  // side and sometimes the bottom; at 30° deck or side and bottom or side; at 60° always
  // deck and bottom.
  using V = std::vector<std::string>;
  EXPECT_EQ(section_cases(table1(10)), (V{"both_sides_wet", "side_bottom"}));
  EXPECT_EQ(section_cases(table1(30)), (V{"both_sides_wet", "side_deck", "side_bottom"}));
  EXPECT_EQ(section_cases(table1(60)), (V{"deck_bottom"}));
  MomentArgs calm = table1(30);
  calm.amplitude_m = 0;
  EXPECT_EQ(section_cases(calm), (V{"both_sides_wet"}));
  MomentArgs big = table1(10);
  big.amplitude_m = 12;
  EXPECT_EQ(section_cases(big), (V{"both_sides_wet", "side_deck", "side_bottom", "dry", "submerged"}));
  const nlohmann::json j = run_json(table1(60));
  EXPECT_EQ(j.at("section_cases"), nlohmann::json(V{"deck_bottom"}));
}

TEST(CalcMoment, SectionCasesContainWhatTheOracleSees) {
  std::mt19937_64 gen(7);
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  const std::array<const char*, test::kNumCases> names{"dry",       "submerged",   "both_sides_wet",
                                                       "side_deck", "side_bottom", "deck_bottom"};
  int equal = 0;
  constexpr int kCases = 200;
  for (int i = 0; i < kCases; ++i) {
    MomentArgs a;
    a.length_m = u(20, 200);
    a.beam_m = u(4, 40);
    a.depth_m = u(3, 20);
    a.draft_m = a.depth_m * u(0.1, 0.9);
    a.heel_deg = u(1, 85);
    a.amplitude_m = u(0, 1.2) * a.depth_m;
    a.wavelength_m = a.length_m * std::pow(10.0, u(-1, 1));
    a.phase_deg = u(-360, 360);
    const std::vector<std::string> cases = section_cases(a);
    const test::OracleResult o = test::oracle({a.length_m, a.beam_m, a.depth_m, a.draft_m}, deg(a.heel_deg),
                                              a.amplitude_m, 2 * kPiD / a.wavelength_m, deg(a.phase_deg));
    std::vector<std::string> seen;
    for (int c = 0; c < test::kNumCases; ++c) {
      if (!o.seen[c]) continue;
      seen.emplace_back(names[c]);
      EXPECT_NE(std::find(cases.begin(), cases.end(), names[c]), cases.end())
          << "case " << i << ": oracle sees " << names[c];
    }
    equal += seen.size() == cases.size() ? 1 : 0;
  }
  // The oracle samples, so it may miss a sliver; almost always the sets agree.
  EXPECT_GE(equal, kCases * 95 / 100);
}

// ---- stability::restoring_moment_segment (used by `shipauto figures`, Fig. 5) --------

TEST(RestoringMomentSegment, WholeHullIsRestoringMoment) {
  std::mt19937_64 gen(11);
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  for (int i = 0; i < 300; ++i) {
    const double depth = u(3, 20);
    const stability::Hull hull{u(20, 250), u(4, 40), depth, depth * u(0.1, 0.9)};
    const double heel = deg(u(-85, 85));
    const stability::WaveProfile wave{i % 10 == 0 ? 0.0 : u(-1, 1.2) * depth,
                                      hull.length_m * std::pow(10.0, u(-1.3, 1)), u(-7, 7)};
    EXPECT_EQ(stability::restoring_moment_segment(hull, heel, wave, 0.0, hull.length_m),
              stability::restoring_moment(hull, heel, wave))
        << "case " << i;
  }
}

TEST(RestoringMomentSegment, MatchesOracleOnTheSegmentAndAdds) {
  std::mt19937_64 gen(13);
  const auto u = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  for (int i = 0; i < 150; ++i) {
    const double depth = u(3, 20);
    const stability::Hull hull{u(20, 250), u(4, 40), depth, depth * u(0.1, 0.9)};
    const double heel = deg(u(1, 85));
    const stability::WaveProfile wave{u(0, 1.2) * depth, hull.length_m * std::pow(10.0, u(-1.3, 1)), u(-7, 7)};
    double x0 = u(0, hull.length_m), x1 = u(0, hull.length_m);
    if (x0 > x1) std::swap(x0, x1);
    const double seg = stability::restoring_moment_segment(hull, heel, wave, x0, x1);
    // The segment [x0, x1] is a hull of length x1 − x0 whose aft end meets phase Δ + k x0.
    const double k = 2 * kPiD / wave.wavelength_m;
    const stability::Hull part{x1 - x0, hull.beam_m, hull.depth_m, hull.draft_m};
    const double expected =
        static_cast<double>(test::oracle(part, heel, wave.amplitude_m, k, wave.phase_rad + k * x0).moment);
    EXPECT_NEAR(seg, expected, tolerance(expected)) << "case " << i;
    // Additive: [0, x0] + [x0, x1] + [x1, L] = M_x.
    const double total = stability::restoring_moment(hull, heel, wave);
    const double sum = stability::restoring_moment_segment(hull, heel, wave, 0, x0) + seg +
                       stability::restoring_moment_segment(hull, heel, wave, x1, hull.length_m);
    EXPECT_NEAR(sum, total, 1e-11 * std::fabs(total) + 1e-6) << "case " << i;
  }
}

TEST(RestoringMomentSegment, EdgesAndInvalid) {
  const stability::Hull hull{100, 13, 10, 4};
  const stability::WaveProfile wave{4, 100, 0};
  EXPECT_EQ(stability::restoring_moment_segment(hull, deg(30), wave, 40, 40), 0.0);
  EXPECT_EQ(stability::restoring_moment_segment(hull, 0.0, wave, 0, 50), 0.0);
  // Calm water: proportional to the segment length.
  const double calm = stability::calm_water_moment(hull, deg(20));
  EXPECT_NEAR(stability::restoring_moment_segment(hull, deg(20), {0, 100, 0}, 10, 35), calm * 0.25, 1e-14 * calm);
  EXPECT_TRUE(std::isnan(stability::restoring_moment_segment(hull, deg(30), wave, 60, 40)));
  EXPECT_TRUE(std::isnan(stability::restoring_moment_segment(hull, deg(30), wave, -1, 40)));
  EXPECT_TRUE(std::isnan(stability::restoring_moment_segment(hull, deg(30), wave, 0, 100.5)));
  EXPECT_TRUE(std::isnan(stability::restoring_moment_segment(hull, deg(30), wave, 0, NAN)));
  EXPECT_TRUE(std::isnan(stability::restoring_moment_segment(hull, deg(95), wave, 0, 50)));
}

}  // namespace
}  // namespace shipauto::cli
