// `shipauto calc wave` and its CSV reader. The CSV files are generated here from the
// hull-frame form of a regular wave (x forward, y starboard, q = direction the wave comes
// FROM relative to the bow):
//   zeta_i(t) = A sin(omega_e t + k cos(q) x_i + k sin(q) y_i + phi),
//   omega_e = sqrt(g k) + k V cos(q),
// with fixed-seed Gaussian noise, and written under a per-process temp directory.

#include "services/cli/calc_wave.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "services/cli/wave_csv.hpp"

namespace shipauto::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

struct Sensor {
  std::string id;
  double x_m, y_m;
};
// The brief's 4-sensor array: a 10 m fore-aft pair at the bow (unambiguous phases for
// lambda > 20 m) and a 12 m transverse pair at the stern, 80 m from the bow.
const std::vector<Sensor> kArray = {{"bow", 40, 0}, {"forward", 30, 0}, {"aft_port", -40, -6}, {"aft_stbd", -40, 6}};

struct Wave {
  double wavelength_m = 100, amplitude_m = 2, speed_mps = 7.5, heading_deg = 0, phase_rad = 0.4;
  double sigma_m = 0.1;  // noise standard deviation
  double duration_s = 120, rate_hz = 10;
  unsigned seed = 42;
};

// Removes the directory at the end of the test binary.
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("calc-wave-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};
const TempDir& temp_dir() {
  static const TempDir dir;
  return dir;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_dir().file(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return path;
}

std::string wave_csv_text(const Wave& w, const std::vector<Sensor>& sensors) {
  const double k = 2 * kPi / w.wavelength_m;
  const double q = w.heading_deg * kPi / 180;
  const double omega_e = std::sqrt(kG * k) + k * w.speed_mps * std::cos(q);
  std::mt19937 rng(w.seed);
  std::normal_distribution<double> noise(0.0, w.sigma_m);
  std::ostringstream out;
  out << "t_s,sensor_id,x_m,y_m,elevation_m\n";
  const int n = static_cast<int>(std::lround(w.duration_s * w.rate_hz));
  char buf[160];
  for (int j = 0; j < n; ++j) {
    const double t = j / w.rate_hz;
    for (const auto& s : sensors) {
      const double z =
          w.amplitude_m * std::sin(omega_e * t + k * std::cos(q) * s.x_m + k * std::sin(q) * s.y_m + w.phase_rad) +
          noise(rng);
      std::snprintf(buf, sizeof buf, "%.3f,%s,%.3f,%.3f,%.6f\n", t, s.id.c_str(), s.x_m, s.y_m, z);
      out << buf;
    }
  }
  return out.str();
}

struct CmdResult {
  int rc;
  std::string out, err;
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

CmdResult run(const WaveArgs& args) {
  std::ostringstream out, err;
  const int rc = calc_wave(args, out, err);
  return {rc, out.str(), err.str()};
}

CmdResult run_file(const std::string& path, double speed_mps, double heading_deg = 0, bool json = true) {
  WaveArgs a;
  a.input = path;
  a.speed_mps = speed_mps;
  a.wave_heading_deg = heading_deg;
  a.json = json;
  return run(a);
}

double heading_error_deg(double measured_deg, double true_deg) {
  return std::abs(std::remainder(measured_deg - true_deg, 360.0));
}

void expect_accurate(const Wave& w, const std::vector<Sensor>& sensors, const std::string& name) {
  const std::string path = write_file(name + ".csv", wave_csv_text(w, sensors));
  const CmdResult r = run_file(path, w.speed_mps);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = r.json();
  ASSERT_EQ(j["status"], "TRACKING") << j["reason"];
  const double lambda_err = std::abs(j["wavelength_m"].get<double>() / w.wavelength_m - 1);
  const double amp_err = std::abs(j["amplitude_m"].get<double>() / w.amplitude_m - 1);
  const double q = j["relative_heading_deg"].get<double>();
  const double q_err = heading_error_deg(q, w.heading_deg);
  std::printf("[ %-8s ] lambda %.2f m (%.3f %%), A %.3f m (%.3f %%), q %.3f deg (error %.3f deg)\n", name.c_str(),
              j["wavelength_m"].get<double>(), 100 * lambda_err, j["amplitude_m"].get<double>(), 100 * amp_err, q,
              q_err);
  EXPECT_LT(lambda_err, 0.03) << name;
  EXPECT_LT(amp_err, 0.03) << name;
  EXPECT_LT(q_err, 3.0) << name;
  EXPECT_GE(q, 0.0);
  EXPECT_LT(q, 360.0);
  EXPECT_TRUE(j["heading_measured"].get<bool>());
  const double k = 2 * kPi / w.wavelength_m;
  const double omega_e = std::sqrt(kG * k) + k * w.speed_mps * std::cos(w.heading_deg * kPi / 180);
  EXPECT_NEAR(j["encounter_period_s"].get<double>(), 2 * kPi / std::abs(omega_e), 0.01 * 2 * kPi / std::abs(omega_e));
  EXPECT_NEAR(j["wave_period_s"].get<double>(), 2 * kPi / std::sqrt(kG * k), 0.03 * 2 * kPi / std::sqrt(kG * k));
  EXPECT_GT(j["quality"].get<double>(), 0.9);
  EXPECT_EQ(j["sensors"].size(), sensors.size());
  EXPECT_EQ(j["sensors_used"].get<std::size_t>(), sensors.size());
  EXPECT_TRUE(j["candidate_wavelengths_m"].is_array());
  EXPECT_TRUE(j["phase_rad"].is_number());
  EXPECT_TRUE(j["celerity_mps"].is_number());
  EXPECT_TRUE(j["reason"].is_string());
}

// ---------------------------------------------------------------- estimates

TEST(CalcWave, HeadSeaFourSensorsWithinThreePercentAndThreeDegrees) {
  Wave w;  // lambda 100 m, A 2 m, V 7.5 m/s, sigma 0.1 m, 120 s at 10 Hz
  expect_accurate(w, kArray, "head");
}

TEST(CalcWave, BowSeasFourSensors) {
  for (double q : {30.0, 45.0, 315.0}) {
    Wave w;
    w.heading_deg = q;
    w.seed = 100 + static_cast<unsigned>(q);
    expect_accurate(w, kArray, "bow" + std::to_string(static_cast<int>(q)));
  }
}

TEST(CalcWave, FollowingSeaFourSensors) {
  Wave w;
  w.heading_deg = 180;  // T_e = 20 s: six encounter cycles in 120 s
  w.seed = 7;
  expect_accurate(w, kArray, "follow");
}

TEST(CalcWave, SingleSensorFollowingSeaIsAmbiguousWithTheCandidates) {
  Wave w;
  w.heading_deg = 180;
  w.seed = 8;
  const std::string path = write_file("single-follow.csv", wave_csv_text(w, {{"radar", 0, 0}}));
  const CmdResult r = run_file(path, w.speed_mps, 180);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["status"], "AMBIGUOUS") << j["reason"];
  EXPECT_TRUE(j["wavelength_m"].is_null());
  EXPECT_TRUE(j["wave_period_s"].is_null());
  EXPECT_TRUE(j["celerity_mps"].is_null());
  EXPECT_TRUE(j["phase_rad"].is_null());
  EXPECT_NEAR(j["relative_heading_deg"].get<double>(), 180.0, 1e-9);  // the assumed one
  EXPECT_FALSE(j["heading_measured"].get<bool>());
  EXPECT_NEAR(j["amplitude_m"].get<double>(), 2.0, 0.06);
  const auto& c = j["candidate_wavelengths_m"];
  ASSERT_GE(c.size(), 2u) << j["reason"];
  bool found = false;
  for (const auto& v : c) found |= std::abs(v.get<double>() / w.wavelength_m - 1) < 0.03;
  EXPECT_TRUE(found) << c.dump();
  EXPECT_NE(j["reason"].get<std::string>().find("following"), std::string::npos);

  // The text form lists them too.
  const CmdResult t = run_file(path, w.speed_mps, 180, false);
  ASSERT_EQ(t.rc, 0);
  EXPECT_NE(t.out.find("AMBIGUOUS"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("candidates"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("wavelength       unknown"), std::string::npos) << t.out;
}

TEST(CalcWave, SingleSensorHeadSeaUsesTheAssumedHeading) {
  Wave w;
  w.seed = 9;
  const std::string path = write_file("single-head.csv", wave_csv_text(w, {{"radar", 35, 0}}));
  const CmdResult r = run_file(path, w.speed_mps);  // --wave-heading-deg default 0
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = r.json();
  ASSERT_EQ(j["status"], "TRACKING") << j["reason"];
  EXPECT_NEAR(j["wavelength_m"].get<double>(), 100.0, 3.0);
  EXPECT_NEAR(j["relative_heading_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_FALSE(j["heading_measured"].get<bool>());
  EXPECT_NE(j["reason"].get<std::string>().find("assumed"), std::string::npos);
}

TEST(CalcWave, TextOutputIsAReadableSummary) {
  Wave w;
  const std::string path = write_file("text.csv", wave_csv_text(w, kArray));
  const CmdResult r = run_file(path, w.speed_mps, 0, false);
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* s : {"status           TRACKING", "amplitude", "wavelength", "relative heading", "encounter period",
                        "wave period", "celerity", "phase", "reason", "4800 samples from 4 sensors", "aft_stbd"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CalcWave, ShortFileIsInitializingNotAnError) {
  Wave w;
  w.duration_s = 4;  // fewer than min_cycles x min_period_s = 6 s
  const std::string path = write_file("short.csv", wave_csv_text(w, kArray));
  const CmdResult r = run_file(path, w.speed_mps);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.json()["status"], "INITIALIZING");
  EXPECT_TRUE(r.json()["wavelength_m"].is_null());
}

// ---------------------------------------------------------------- bad input

struct BadCase {
  const char* name;
  std::string text;
  std::size_t line;
  const char* says;  // part of the message
};

TEST(CalcWave, BadFilesExitTwoWithFileAndLine) {
  const std::string h = "t_s,sensor_id,x_m,y_m,elevation_m\n";
  const std::vector<BadCase> cases = {
      {"empty", "", 1, "empty file"},
      {"blank", "\n  \n", 2, "no header"},
      {"header-only", h, 1, "no samples"},
      {"wrong-header", "t,sensor_id,x_m,y_m,elevation_m\n0,a,0,0,0\n", 1, "missing column(s) t_s"},
      {"wrong-header-says-which", "t,sensor_id,x_m,y_m,elevation_m\n", 1, "unexpected column(s) 't'"},
      {"missing-column", "t_s,sensor_id,x_m,y_m\n0,a,0,0\n", 1, "missing column(s) elevation_m"},
      {"duplicate-column", "t_s,sensor_id,x_m,y_m,elevation_m,x_m\n", 1, "duplicated column(s) x_m"},
      {"data-as-header", "0,a,0,0,0\n", 1, "missing column(s) t_s, sensor_id, x_m, y_m, elevation_m"},
      {"too-few-fields", h + "0,a,0,0,0\n0.1,a,0,0\n", 3, "expected 5 fields"},
      {"too-many-fields", h + "0,a,0,0,0\n0.1,a,0,0,0,7\n", 3, "found 6"},
      {"not-a-number-x", h + "0,a,0,0,0\n0.1,a,0,0,0\n0.2,a,forty,0,0\n", 4, "column x_m: not a number 'forty'"},
      {"not-a-number-t", h + "0,a,0,0,0\n1s,a,0,0,0\n", 3, "column t_s: not a number"},
      {"trailing-junk", h + "0,a,0,0,0\n0.1,a,0,0,0.5m\n", 3, "column elevation_m: not a number"},
      {"empty-number", h + "0,a,0,,0\n", 2, "column y_m is empty"},
      {"nan", h + "0,a,0,0,0\n0.1,a,0,0,nan\n", 3, "column elevation_m: value not finite"},
      {"inf", h + "inf,a,0,0,0\n", 2, "column t_s: value not finite"},
      {"overflow", h + "0,a,1e999,0,0\n", 2, "column x_m: number out of range"},
      {"empty-id", h + "0,,0,0,0\n", 2, "column sensor_id is empty"},
      {"one-sample", h + "0,a,0,0,0\n", 2, "only one sample"},
      {"one-sample-blank-lines", "\n" + h + "\n0,a,0,0,0\n\n", 4, "only one sample"},
      {"backwards", h + "0,a,0,0,0\n0.1,a,0,0,0\n0.2,a,0,0,0\n0.3,b,1,0,0\n0.25,a,0,0,0\n", 6,
       "t_s 0.25 is earlier than t_s 0.3 on line 5"},
      {"moved", h + "0,a,0,0,0\n0,b,5,0,0\n0.1,a,0,0,0\n0.1,b,5,1,0\n", 5,
       "sensor 'b' at x_m=5, y_m=1 here but at x_m=5, y_m=0 on line 3"},
      {"unterminated-quote", h + "0,\"a,0,0,0\n", 2, "unterminated"},
      {"too-long", h + "0,a,0,0,0\n5000,a,0,0,0\n", 3, "spans 5000 s"},
      {"crlf-line-numbers", "t_s,sensor_id,x_m,y_m,elevation_m\r\n0,a,0,0,0\r\n0.1,a,0,0,x\r\n", 3,
       "column elevation_m: not a number 'x'"},
  };
  for (const auto& c : cases) {
    const std::string path = write_file(std::string("bad-") + c.name + ".csv", c.text);
    const CmdResult r = run_file(path, 5.0);
    EXPECT_EQ(r.rc, 2) << c.name;
    const std::string prefix = path + ":" + std::to_string(c.line) + ": ";
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << c.name << ": expected prefix " << prefix << ", got " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
}

TEST(CalcWave, MissingFileOrDirectoryIsLineZero) {
  const std::string missing = temp_dir().file("does-not-exist.csv");
  CmdResult r = run_file(missing, 5.0);
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err.rfind(missing + ":0: cannot open", 0), 0u) << r.err;

  const std::string dir = temp_dir().file("a-directory");
  fs::create_directories(dir);
  r = run_file(dir, 5.0);
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err.rfind(dir + ":0: cannot open: is a directory", 0), 0u) << r.err;
}

TEST(CalcWave, BadSpeedAndHeadingExitTwo) {
  const std::string path = write_file("speed.csv", wave_csv_text(Wave{}, kArray));
  for (double v : {-0.1, 50.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const CmdResult r = run_file(path, v);
    EXPECT_EQ(r.rc, 2) << v;
    EXPECT_NE(r.err.find("--speed-mps"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run_file(path, 0.0).rc, 0);
  EXPECT_EQ(run_file(path, 50.0).rc, 0);
  EXPECT_EQ(run_file(path, 5.0, std::nan("")).rc, 2);
  WaveArgs a;
  a.speed_mps = 5;
  EXPECT_EQ(run(a).rc, 2);  // no --input
}

// ---------------------------------------------------------------- CLI registration

int parse_and_run(std::vector<std::string> argv_s, Action& action) {
  CLI::App app{"test", "shipauto"};
  auto* calc = app.add_subcommand("calc");
  add_calc_wave_command(*calc, action);
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code() == 0 ? 0 : 2;
  }
  return -1;  // parsed; the action runs separately
}

TEST(CalcWave, RegistersUnderCalcAndSetsTheAction) {
  const std::string path = write_file("cli.csv", wave_csv_text(Wave{}, kArray));
  Action action;
  EXPECT_EQ(parse_and_run({"shipauto", "calc", "wave", "--input", path, "--speed-mps", "7.5", "--json",
                           "--wave-heading-deg", "10"},
                          action),
            -1);
  ASSERT_TRUE(static_cast<bool>(action));
  testing::internal::CaptureStdout();
  const int rc = action();
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(nlohmann::json::parse(out)["status"], "TRACKING");

  Action none;
  EXPECT_EQ(parse_and_run({"shipauto", "calc", "wave", "--input", path}, none), 2);     // --speed-mps required
  EXPECT_EQ(parse_and_run({"shipauto", "calc", "wave", "--speed-mps", "1"}, none), 2);  // --input required
  EXPECT_EQ(parse_and_run({"shipauto", "calc", "wave", "--input", path, "--speed-mps", "fast"}, none), 2);
  EXPECT_FALSE(static_cast<bool>(none));
}

// ---------------------------------------------------------------- the reader

TEST(WaveCsv, AcceptsBomCrlfQuotesSpacesBlankLinesAndAnyColumnOrder) {
  const WaveCsv csv = parse_wave_csv(
      "\xEF\xBB\xBF"
      " elevation_m , t_s,\"sensor_id\",y_m,x_m\r\n"
      "\r\n"
      "0.5, 0 ,\"bow, fwd \"\"A\"\"\", 1.5 ,+40\r\n"
      "-1e-1,0.1,\"bow, fwd \"\"A\"\"\",1.5,40\n"
      "2,0.1,stern,0,-40\n"
      "\n");
  ASSERT_FALSE(csv.error) << csv.error->line << ": " << csv.error->message;
  ASSERT_EQ(csv.rows.size(), 3u);
  ASSERT_EQ(csv.sensors.size(), 2u);
  EXPECT_EQ(csv.sensors[0].id, "bow, fwd \"A\"");
  EXPECT_EQ(csv.sensors[0].x_m, 40);
  EXPECT_EQ(csv.sensors[0].y_m, 1.5);
  EXPECT_EQ(csv.sensors[0].samples, 2u);
  EXPECT_EQ(csv.sensors[1].id, "stern");
  EXPECT_EQ(csv.rows[1].elevation_m, -0.1);
  EXPECT_EQ(csv.rows[1].t_s, 0.1);
  EXPECT_EQ(csv.rows[1].line, 4u);
  EXPECT_EQ(csv.rows[2].sensor, 1u);
  EXPECT_EQ(csv.header_line, 1u);
}

TEST(WaveCsv, EqualTimesAreNotBackwards) {
  const WaveCsv csv = parse_wave_csv("t_s,sensor_id,x_m,y_m,elevation_m\n1,a,0,0,0\n1,b,1,0,0\n1,a,0,0,0\n");
  EXPECT_FALSE(csv.error);
  EXPECT_EQ(csv.rows.size(), 3u);
}

TEST(WaveCsv, NeverThrowsOnArbitraryBytes) {
  // A small stand-in for the libFuzzer target: random bytes, and valid files with random
  // byte mutations, must give rows or an error with a line inside the text.
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::string valid = wave_csv_text(
      [] {
        Wave w;
        w.duration_s = 1;
        return w;
      }(),
      kArray);
  const std::string alphabet = "0123456789.,-+eE\"\r\n \tnaif";
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text;
    if (trial % 3 == 0) {
      const int n = trial % 200;
      for (int i = 0; i < n; ++i) text += static_cast<char>(byte(rng));
    } else {
      text = valid;
      for (int m = 0; m < 1 + trial % 5; ++m) {
        const std::size_t at = static_cast<std::size_t>(rng() % text.size());
        text[at] = trial % 2 ? static_cast<char>(byte(rng)) : alphabet[rng() % alphabet.size()];
      }
    }
    WaveCsv csv;
    ASSERT_NO_THROW(csv = parse_wave_csv(text)) << trial;
    if (csv.error) {
      const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
      EXPECT_GE(csv.error->line, 1u);
      EXPECT_LE(csv.error->line, lines);
      EXPECT_LT(csv.error->message.size(), 400u);
    } else {
      for (const auto& r : csv.rows) {
        EXPECT_TRUE(std::isfinite(r.t_s) && std::isfinite(r.elevation_m));
        EXPECT_LT(r.sensor, csv.sensors.size());
      }
    }
  }
}

TEST(WaveCsv, ReadsFromAStream) {
  std::istringstream in("t_s,sensor_id,x_m,y_m,elevation_m\n0,a,1,2,3\n");
  const WaveCsv csv = read_wave_csv(in);
  ASSERT_FALSE(csv.error);
  EXPECT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.rows[0].elevation_m, 3);
}

}  // namespace
}  // namespace shipauto::cli
