#include <CLI/CLI.hpp>

#include <unistd.h>

#include <filesystem>

#include "common/runtime/exit_codes.hpp"
#include "services/cli/launch.hpp"
#include "services/cli/record_info.hpp"
#include "services/cli/validate_config.hpp"
#include "services/cli/watch.hpp"

namespace {
// The directory of this binary: the services are looked up next to it first.
std::vector<std::string> own_dir() {
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return {exe.parent_path().string()};
}
}  // namespace

int main(int argc, char** argv) {
  using namespace shipauto;
  CLI::App app{"shipauto: launch, inspect and validate the shipauto services", "shipauto"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("shipauto ") + SHIPAUTO_VERSION);

  cli::LaunchOptions launch;
  auto* launch_cmd = app.add_subcommand("launch", "start the processes of a launch file, stop them on Ctrl-C");
  launch_cmd->add_option("file", launch.file, "launch file (YAML)")->required();
  launch_cmd->add_option("--duration", launch.duration_s, "stop everything after S seconds")
      ->check(CLI::Range(0.0, 1e9));
  launch_cmd->add_flag("--validate", launch.validate_only, "check the launch file and exit");

  std::string info_file;
  bool info_json = false;
  auto* info_cmd = app.add_subcommand("record-info", "topics, types and sample counts of a recording");
  info_cmd->add_option("file", info_file, "recording (SQLite)")->required();
  info_cmd->add_flag("--json", info_json, "print JSON");

  std::string validate_file;
  auto* validate_cmd = app.add_subcommand("validate-config", "check a service or launch file");
  validate_cmd->add_option("file", validate_file, "YAML file")->required();

  cli::WatchOptions watch;
  auto* watch_cmd = app.add_subcommand("watch", "live one-line summary of stability, wave and plan");
  watch_cmd->add_option("--domain", watch.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  watch_cmd->add_option("--period", watch.period_s, "seconds between lines")->check(CLI::Range(0.05, 3600.0));
  watch_cmd->add_option("--duration", watch.duration_s, "stop after S seconds")->check(CLI::Range(0.0, 1e9));
  watch_cmd->add_option("--summary", watch.summary_file, "write a text summary here at the end");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? runtime::kExitOk : runtime::kExitBadConfig;
  }
  launch.search_dirs = own_dir();
  if (*launch_cmd) return cli::run_launch(launch);
  if (*info_cmd) return cli::record_info_command(info_file, info_json);
  if (*validate_cmd) return cli::validate_config_command(validate_file, own_dir());
  return cli::watch_command(watch);
}
