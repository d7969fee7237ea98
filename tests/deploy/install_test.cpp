// `cmake --install` of this build tree into temporary DESTDIRs (issue 7): the layout
// (programs, /etc/shipauto, unit files, sysusers.d), unit files that name the installed
// programs and files, `systemd-analyze verify` of every unit against the installed tree,
// the system user through `systemd-sysusers --dry-run`, and every installed and example
// configuration file accepted by its service's --validate-config.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/integration/process.hpp"

namespace shipauto::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kSource = SHIPAUTO_SOURCE_DIR;
const std::string kBuild = SHIPAUTO_BINARY_DIR;

struct Service {
  const char* unit;    // shipauto-<unit>.service, program shipauto-<unit>
  const char* config;  // /etc/shipauto/<config>.yaml
};
const Service kServices[] = {
    {"simulator", "simulator"},
    {"wave-estimator", "wave_estimator"},
    {"stability-monitor", "stability_monitor"},
    {"return-planner", "return_planner"},
    {"recorder", "recorder"},
    {"web", "web"},
};
const char* const kUnits[] = {"shipauto-simulator.service",
                              "shipauto-wave-estimator.service",
                              "shipauto-stability-monitor.service",
                              "shipauto-return-planner.service",
                              "shipauto-recorder.service",
                              "shipauto-web.service",
                              "shipauto-discovery-server.service",
                              "shipauto.target"};

struct Outcome {
  std::optional<int> rc;
  std::string output;
};

Outcome run(std::vector<std::string> argv, const std::string& log, std::chrono::seconds timeout = 60s) {
  Process p(std::move(argv), log);
  Outcome r;
  r.rc = p.wait(timeout);
  r.output = p.log();
  return r;
}

bool is_executable(const fs::path& p) { return fs::is_regular_file(p) && access(p.c_str(), X_OK) == 0; }

// `DESTDIR=<dir> cmake --install <build> --prefix <prefix>`.
Outcome install(const std::string& destdir, const std::string& prefix) {
  return run({"/usr/bin/env", "DESTDIR=" + destdir, SHIPAUTO_CMAKE_COMMAND, "--install", kBuild, "--prefix", prefix},
             destdir + ".install.log", 120s);
}

// The [Section] key=value assignments of a unit file, comments and blank lines skipped.
std::multimap<std::string, std::string> unit_settings(const std::string& text) {
  std::multimap<std::string, std::string> settings;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line[0] == ';' || line[0] == '[') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    settings.emplace(line.substr(0, eq), line.substr(eq + 1));
  }
  return settings;
}

std::string value(const std::multimap<std::string, std::string>& s, const std::string& key) {
  const auto it = s.find(key);
  return it == s.end() ? std::string("<absent>") : it->second;
}

class Install : public ::testing::Test {
 protected:
  void install_to(const std::string& prefix) {
    prefix_ = prefix;
    destdir_ = make_temp_dir("install-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    const Outcome r = install(destdir_, prefix);
    ASSERT_TRUE(r.rc.has_value()) << "cmake --install did not finish";
    ASSERT_EQ(*r.rc, 0) << "cmake --install failed (are all programs built?):\n" << r.output;
  }
  fs::path root() const { return destdir_; }
  fs::path under_prefix(const std::string& rel) const { return fs::path(destdir_ + prefix_) / rel; }
  fs::path unit_dir() const { return under_prefix("lib/systemd/system"); }

  std::string prefix_;
  std::string destdir_;
};

TEST_F(Install, LaysOutProgramsConfigurationUnitsAndUser) {
  install_to("/usr");
  for (const char* program : {"shipauto", "shipauto-simulator", "shipauto-wave-estimator", "shipauto-stability-monitor",
                              "shipauto-return-planner", "shipauto-recorder", "shipauto-web"}) {
    EXPECT_TRUE(is_executable(under_prefix(std::string("bin/") + program))) << program;
  }
  for (const auto& s : kServices) {
    EXPECT_TRUE(fs::is_regular_file(root() / "etc/shipauto" / (std::string(s.config) + ".yaml"))) << s.config;
  }
  EXPECT_TRUE(fs::is_regular_file(root() / "etc/shipauto/discovery-server.env"));
  // The installed recorder writes under its state directory, not the demo's output.
  const std::string recorder = read_file((root() / "etc/shipauto/recorder.yaml").string());
  EXPECT_NE(recorder.find("file: /var/lib/shipauto/recording.db"), std::string::npos) << recorder;
  EXPECT_EQ(recorder.find("file: ../demo-output"), std::string::npos);
  for (const char* unit : kUnits) EXPECT_TRUE(fs::is_regular_file(unit_dir() / unit)) << unit;
  const std::string sysusers = read_file(under_prefix("lib/sysusers.d/shipauto.conf").string());
  EXPECT_NE(sysusers.find("\nu     shipauto "), std::string::npos) << sysusers;
}

// /etc/shipauto is where the unit files look; a second copy under <prefix>/etc would be
// a trap (the top-level CMakeLists.txt installing config/ to CMAKE_INSTALL_SYSCONFDIR).
TEST_F(Install, ConfigurationOnlyInEtcShipauto) {
  install_to("/usr");
  EXPECT_FALSE(fs::exists(under_prefix("etc/shipauto"))) << "configuration also installed under <prefix>/etc";
}

void expect_service_units(const fs::path& unit_dir, const fs::path& root, const std::string& bindir) {
  for (const auto& s : kServices) {
    SCOPED_TRACE(s.unit);
    const std::string name = std::string("shipauto-") + s.unit;
    const auto u = unit_settings(read_file((unit_dir / (name + ".service")).string()));
    const std::string program = bindir + "/" + name;
    const std::string config = std::string("/etc/shipauto/") + s.config + ".yaml";
    EXPECT_EQ(value(u, "ExecStart"), program + " --config " + config);
    EXPECT_TRUE(is_executable(root / program.substr(1))) << program;
    EXPECT_TRUE(fs::is_regular_file(root / config.substr(1))) << config;
    EXPECT_EQ(value(u, "Type"), "notify");
    EXPECT_EQ(value(u, "WatchdogSec"), "10s");
    EXPECT_EQ(value(u, "Restart"), "on-failure");
    EXPECT_EQ(value(u, "RestartPreventExitStatus"), "2");
    EXPECT_EQ(value(u, "User"), "shipauto");
    EXPECT_EQ(value(u, "RemoveIPC"), "no");
    EXPECT_EQ(value(u, "NoNewPrivileges"), "yes");
    EXPECT_EQ(value(u, "ProtectSystem"), "strict");
    EXPECT_EQ(value(u, "ProtectHome"), "yes");
    EXPECT_EQ(value(u, "PrivateTmp"), "yes");
    // no `fastdds shm clean`: it would unlink ports the others regenerated (docs/FASTDDS_NOTES.md)
    EXPECT_EQ(value(u, "ExecStartPre"), "<absent>");
    EXPECT_EQ(value(u, "TimeoutStopSec"), "10s");
    EXPECT_EQ(value(u, "After").rfind("network-online.target", 0), 0u) << value(u, "After");
    EXPECT_EQ(value(u, "Wants"), "network-online.target");
    EXPECT_EQ(value(u, "PartOf"), "shipauto.target");
    EXPECT_EQ(value(u, "WantedBy"), "shipauto.target");
    EXPECT_EQ(value(u, "StateDirectory"), std::string(s.unit) == "recorder" ? "shipauto" : "<absent>");
  }
}

TEST_F(Install, UnitFilesNameTheInstalledProgramsAndFiles) {
  install_to("/usr");
  expect_service_units(unit_dir(), root(), "/usr/bin");
}

// The prefix given at install time, not the configured one, decides ExecStart; the
// configuration stays in /etc/shipauto.
TEST_F(Install, UnitFilesFollowTheInstallPrefix) {
  install_to("/opt/shipauto");
  expect_service_units(unit_dir(), root(), "/opt/shipauto/bin");
  EXPECT_TRUE(fs::is_regular_file(root() / "etc/shipauto/recorder.yaml"));
}

TEST_F(Install, InstalledConfigurationsAreValid) {
  install_to("/usr");
  for (const auto& s : kServices) {
    const std::string program = (under_prefix("bin") / (std::string("shipauto-") + s.unit)).string();
    const std::string config = (root() / "etc/shipauto" / (std::string(s.config) + ".yaml")).string();
    const Outcome r = run({program, "--config", config, "--validate-config"}, destdir_ + "/validate.log");
    ASSERT_TRUE(r.rc.has_value());
    EXPECT_EQ(*r.rc, 0) << r.output;
  }
}

// systemd-analyze verify loads the units from --root, and with them everything they refer
// to: the targets of systemd itself (sysinit.target, network-online.target, ...) and the
// ExecStart= programs. A DESTDIR holds only ours, so the host's unit directory and
// fast-discovery-server (for the discovery server's unit) are copied next to them.
// Unknown keys or sections are only warnings (exit 0): any output fails the test.
TEST_F(Install, SystemdAnalyzeVerifiesEveryUnit) {
  const std::string analyze = "/usr/bin/systemd-analyze";
  if (access(analyze.c_str(), X_OK) != 0) GTEST_SKIP() << analyze << " is not installed";
  install_to("/usr");
  fs::path host_units = "/usr/lib/systemd/system";
  if (!fs::is_directory(host_units)) host_units = "/lib/systemd/system";
  ASSERT_TRUE(fs::is_directory(host_units));
  fs::copy(host_units, unit_dir(),
           fs::copy_options::recursive | fs::copy_options::skip_existing | fs::copy_options::copy_symlinks);
  const fs::path server = "/usr/bin/fast-discovery-server";
  if (fs::exists(server)) fs::copy_file(server, root() / "usr/bin/fast-discovery-server");
  std::vector<std::string> argv = {analyze, "verify", "--root=" + destdir_};
  for (const char* unit : kUnits) {
    if (std::string(unit) == "shipauto-discovery-server.service" && !fs::exists(server)) continue;
    argv.push_back(unit);
  }
  const Outcome r = run(argv, destdir_ + ".verify.log");
  ASSERT_TRUE(r.rc.has_value());
  EXPECT_EQ(*r.rc, 0) << r.output;
  EXPECT_EQ(r.output, "") << "systemd-analyze verify printed warnings";

  // The check has teeth: a unit whose program is missing fails.
  fs::remove(root() / "usr/bin/shipauto-recorder");
  const Outcome missing =
      run({analyze, "verify", "--root=" + destdir_, "shipauto-recorder.service"}, destdir_ + ".verify-missing.log");
  ASSERT_TRUE(missing.rc.has_value());
  EXPECT_NE(*missing.rc, 0) << missing.output;
  EXPECT_NE(missing.output.find("shipauto-recorder"), std::string::npos) << missing.output;
}

TEST_F(Install, SysusersCreatesTheSystemUser) {
  const std::string sysusers = "/usr/bin/systemd-sysusers";
  if (access(sysusers.c_str(), X_OK) != 0) GTEST_SKIP() << sysusers << " is not installed";
  install_to("/usr");
  const Outcome r = run({sysusers, "--dry-run", "--root=" + destdir_}, destdir_ + ".sysusers.log");
  ASSERT_TRUE(r.rc.has_value());
  EXPECT_EQ(*r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("Creating user 'shipauto'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Creating group 'shipauto'"), std::string::npos) << r.output;
}

// deploy/examples/<variant>/<host>/<service>.yaml: each accepted by its service.
TEST(DeployExamples, EveryConfigurationIsValid) {
  const fs::path examples = kSource + "/deploy/examples";
  ASSERT_TRUE(fs::is_directory(examples));
  const std::map<std::string, std::string> programs = {{"simulator", "shipauto-simulator"},
                                                       {"wave_estimator", "shipauto-wave-estimator"},
                                                       {"stability_monitor", "shipauto-stability-monitor"},
                                                       {"return_planner", "shipauto-return-planner"},
                                                       {"recorder", "shipauto-recorder"}};
  const std::string log = make_temp_dir("deploy-examples") + "/validate.log";
  int checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(examples)) {
    if (entry.path().extension() != ".yaml") continue;
    const auto program = programs.find(entry.path().stem().string());
    ASSERT_NE(program, programs.end()) << entry.path() << ": not named after a service";
    const Outcome r =
        run({kBuild + "/bin/" + program->second, "--config", entry.path().string(), "--validate-config"}, log);
    ASSERT_TRUE(r.rc.has_value());
    EXPECT_EQ(*r.rc, 0) << entry.path() << ":\n" << r.output;
    ++checked;
  }
  EXPECT_GE(checked, 10) << "two variants of five services";
}

}  // namespace
}  // namespace shipauto::test
