#include "services/cli/validate_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <iostream>
#include <map>

#include "common/config/document.hpp"
#include "common/runtime/exit_codes.hpp"
#include "services/alerts/config.hpp"
#include "services/cli/launch.hpp"
#include "services/recorder/config.hpp"
#include "services/return_planner/config.hpp"
#include "services/sensor_bridge/config.hpp"
#include "services/simulator/config.hpp"
#include "services/stability_monitor/config.hpp"
#include "services/wave_estimator/config.hpp"
#include "services/web/config.hpp"

namespace shipauto::cli {

namespace {

using Loader = void (*)(const std::string&);

struct Kind {
  const char* section;
  const char* service;
  Loader load;
};

const Kind kKinds[] = {
    {"simulation", "shipauto-simulator", [](const std::string& f) { simulator::load_simulator_config(f); }},
    {"estimator", "shipauto-wave-estimator",
     [](const std::string& f) { wave_estimator::load_wave_estimator_config(f); }},
    {"monitor", "shipauto-stability-monitor",
     [](const std::string& f) { stability_monitor::load_stability_monitor_config(f); }},
    {"planner", "shipauto-return-planner", [](const std::string& f) { return_planner::load_return_planner_config(f); }},
    {"recorder", "shipauto-recorder", [](const std::string& f) { recorder::load_recorder_config(f); }},
    {"alerts", "shipauto-alerts", [](const std::string& f) { alerts::load_alerts_config(f); }},
    {"web", "shipauto-web", [](const std::string& f) { web::load_web_config(f); }},
    {"gpsd", "shipauto-sensor-bridge", [](const std::string& f) { sensor_bridge::load_sensor_bridge_config(f); }},
    {"nmea_udp", "shipauto-sensor-bridge", [](const std::string& f) { sensor_bridge::load_sensor_bridge_config(f); }},
};

}  // namespace

int validate_config_command(const std::string& file, const std::vector<std::string>& search_dirs) {
  // A file that cannot be read or parsed is reported as such, with its position. Only then
  // yaml-cpp's LoadFile: it leaks its 2 KiB read buffer when the first read throws (a
  // directory, /proc/self/mem), which a sanitizer build turns into exit code 1.
  {
    auto doc = config::Document::load(file);
    if (!doc.issues().empty()) {
      std::cerr << "shipauto validate-config: " << config::ConfigError(doc.issues()).what() << std::endl;
      return runtime::kExitBadConfig;
    }
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const std::exception&) {
    root = YAML::Node();  // read once already: cannot happen but for a file changing under us
  }
  if (root.IsMap() && root["launch"]) {
    LaunchOptions options;
    options.file = file;
    options.validate_only = true;
    options.search_dirs = search_dirs;
    const int rc = run_launch(options);
    if (rc != runtime::kExitOk) return rc;
    // Every shipauto service file the launch names, with that service's own loader.
    int worst = runtime::kExitOk;
    for (const auto& process : load_launch_file(file, search_dirs).processes) {
      const auto slash = process.executable.rfind('/');
      const std::string program = process.executable.substr(slash == std::string::npos ? 0 : slash + 1);
      if (process.config.empty() || program.rfind("shipauto-", 0) != 0) continue;
      worst = std::max(worst, validate_config_command(process.config, search_dirs));
    }
    return worst;
  }
  std::vector<const Kind*> matches;
  if (root.IsMap()) {
    for (const auto& kind : kKinds) {
      const bool same_service = !matches.empty() && std::string(matches.back()->service) == kind.service;
      if (root[kind.section] && !same_service) matches.push_back(&kind);
    }
  }
  if (matches.size() != 1) {
    // Not Document::finish(): it would call every key of a file nobody read "unknown" and
    // hide the real problem (which service?).
    std::cerr << "shipauto validate-config: " << file
              << (matches.empty()
                      ? ": cannot tell which service this file configures: expected one of the sections "
                        "simulation, estimator, monitor, planner, recorder, gpsd or nmea_udp (sensor bridge), alerts, "
                        "web, launch"
                      : ": more than one service section in one file")
              << std::endl;
    return runtime::kExitBadConfig;
  }
  try {
    matches.front()->load(file);
  } catch (const config::ConfigError& e) {
    std::cerr << "shipauto validate-config: " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  }
  std::cout << file << ": configuration OK (" << matches.front()->service << ")" << std::endl;
  return runtime::kExitOk;
}

void add_validate_config_command(CLI::App& app, Action& action) {
  auto file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("validate-config", "check a service or launch file, print every problem");
  cmd->add_option("file", *file, "YAML file")->required();
  cmd->callback([&action, file] { action = [file] { return validate_config_command(*file, {}); }; });
}

}  // namespace shipauto::cli
