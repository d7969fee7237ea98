#include "common/runtime/service_main.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>

#include "common/config/document.hpp"
#include "common/dds/participant.hpp"
#include "common/runtime/exit_codes.hpp"
#include "common/runtime/logging.hpp"
#include "common/runtime/run_loop.hpp"
#include "common/runtime/signal_watcher.hpp"
#include "common/runtime/systemd_notifier.hpp"

#ifndef SHIPAUTO_VERSION
#define SHIPAUTO_VERSION "0.0.0"
#endif

namespace shipauto::runtime {

int run_service(int argc, char** argv, const ServiceInfo& info, const ServiceHooks& hooks) {
  CLI::App app{info.description, info.binary};
  std::string config_path;
  bool validate_only = false;
  app.add_option("--config", config_path, "YAML configuration file")->required()->type_name("FILE");
  app.add_flag("--validate-config", validate_only, "check the configuration, print every problem, exit");
  app.set_version_flag("--version", std::string(info.binary) + " " + SHIPAUTO_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadConfig;
  }

  const config::ServiceSettings* service = nullptr;
  try {
    service = &hooks.load(config_path);
  } catch (const config::ConfigError& e) {
    std::cerr << info.binary << ": " << e.what() << std::endl;
    return kExitBadConfig;
  } catch (const std::exception& e) {
    std::cerr << info.binary << ": " << config_path << ": " << e.what() << std::endl;
    return kExitBadConfig;
  }
  if (validate_only) {
    std::cout << info.binary << ": " << config_path << ": configuration OK" << std::endl;
    return kExitOk;
  }

  setup_logging(service->name, service->log_level);
  RunLoop loop;
  SignalWatcher signals([&loop](const char* name) {
    spdlog::info("{} received, stopping", name);
    loop.request_stop(name);
  });
  SystemdNotifier notifier;
  std::unique_ptr<ServiceNode> node;
  try {
    node = hooks.make_node(loop);
  } catch (const dds::SecurityError& e) {
    spdlog::critical("cannot start: {}", e.what());
    return kExitBadConfig;
  } catch (const std::exception& e) {
    spdlog::critical("cannot start: {}", e.what());
    return kExitRuntimeFailure;
  }
  spdlog::info("{} {} running ({})", info.binary, SHIPAUTO_VERSION, config_path);
  notifier.ready(node->status());

  using Clock = std::chrono::steady_clock;
  const auto status_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(service->status_log_period_s));
  auto next_status = Clock::now() + status_period;
  RunLoop::Handlers handlers;
  handlers.on_wake = [&] { node->on_wake(); };
  handlers.on_tick = [&] {
    node->on_tick();
    if (Clock::now() >= next_status) {
      const std::string line = node->status();
      spdlog::info("status: {}", line);
      notifier.status(line);
      next_status = Clock::now() + status_period;
    }
  };
  handlers.tick_period = node->tick_period();
  loop.run(handlers, notifier);

  notifier.stopping("stopping: " + loop.stop_reason());
  try {
    node->on_stop();
    spdlog::info("final status: {}", node->status());
    node.reset();
  } catch (const std::exception& e) {
    spdlog::error("error while stopping: {}", e.what());
    return kExitRuntimeFailure;
  }
  spdlog::info("stopped ({})", loop.stop_reason());
  return loop.failed() ? kExitRuntimeFailure : kExitOk;
}

}  // namespace shipauto::runtime
