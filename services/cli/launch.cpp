#include "services/cli/launch.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include "common/config/document.hpp"
#include "common/runtime/exit_codes.hpp"
#include "services/cli/finite.hpp"
#include "services/cli/supervisor.hpp"

namespace shipauto::cli {

namespace fs = std::filesystem;

int run_launch(const LaunchOptions& options) {
  if (!std::isfinite(options.duration_s) || options.duration_s < 0) {
    std::cerr << "shipauto launch: the duration must be >= 0 s (0: until SIGINT/SIGTERM), got " << options.duration_s
              << std::endl;
    return runtime::kExitBadConfig;
  }
  LaunchFile launch;
  try {
    launch = load_launch_file(options.file, options.search_dirs);
  } catch (const config::ConfigError& e) {
    std::cerr << "shipauto launch: " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  } catch (const std::exception& e) {
    std::cerr << "shipauto launch: " << options.file << ": " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  }
  if (options.validate_only) {
    std::string names;
    for (const auto& p : launch.processes) names += (names.empty() ? "" : ", ") + p.name;
    std::cout << "shipauto launch: " << options.file << ": launch file OK (" << launch.processes.size()
              << " process(es): " << names << ")" << std::endl;
    return runtime::kExitOk;
  }
  if (!launch.output_dir.empty()) {
    std::error_code ec;
    fs::create_directories(launch.output_dir, ec);
    if (ec || !fs::is_directory(launch.output_dir, ec)) {
      spdlog::error("launch: cannot create output_dir {}: {}", launch.output_dir,
                    ec ? ec.message() : std::string("exists and is not a directory"));
      return runtime::kExitRuntimeFailure;
    }
  }
  try {
    return supervise(launch, options.duration_s);
  } catch (const std::exception& e) {
    spdlog::critical("launch: {}", e.what());
    return runtime::kExitRuntimeFailure;
  }
}

void add_launch_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<LaunchOptions>();
  auto* cmd = app.add_subcommand("launch", "start the processes of a launch file; stop them on Ctrl-C/SIGTERM");
  cmd->add_option("file", o->file, "launch file (YAML)")->required();
  cmd->add_option("--duration", o->duration_s, "stop everything after S seconds (0: on SIGINT/SIGTERM)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_flag("--validate", o->validate_only, "check the launch file and every file it names, then exit");
  cmd->callback([&action, o] { action = [o] { return run_launch(*o); }; });
}

}  // namespace shipauto::cli
