#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/config/common_sections.hpp"
#include "common/runtime/service_node.hpp"

namespace shipauto::runtime {

class RunLoop;

struct ServiceInfo {
  std::string binary;       // e.g. "shipauto-stability-monitor"
  std::string description;  // one line for --help
};

// What run_service() needs of one service, with its types erased: `load` reads and checks
// the configuration file (throws config::ConfigError naming every problem) and returns its
// service section; `make_node` creates the node (its DDS entities) from the loaded config.
struct ServiceHooks {
  std::function<const config::ServiceSettings&(const std::string& path)> load;
  std::function<std::unique_ptr<ServiceNode>(RunLoop& loop)> make_node;
};

// The whole life of a service, the same for all (docs/ARCHITECTURE.md "Runtime"):
// arguments -> config (exit 2 with every problem) -> logger -> signals -> node (DDS
// entities) -> READY=1 -> loop -> STOPPING=1 -> node deleted -> exit code.
// Compiled once (service_main.cpp): the argument parser and the loop are not built again
// in every service's main.
int run_service(int argc, char** argv, const ServiceInfo& info, const ServiceHooks& hooks);

// Config must have `.common.service` (config::ServiceSettings); Node must derive from
// ServiceNode and be constructible from (const Config&, RunLoop&).
template <typename Config, typename Node>
int service_main(int argc, char** argv, const ServiceInfo& info, Config (*load_config)(const std::string& path)) {
  Config config;
  ServiceHooks hooks;
  hooks.load = [&config, load_config](const std::string& path) -> const config::ServiceSettings& {
    config = load_config(path);
    return config.common.service;
  };
  hooks.make_node = [&config](RunLoop& loop) -> std::unique_ptr<ServiceNode> {
    return std::make_unique<Node>(config, loop);
  };
  return run_service(argc, argv, info, hooks);
}

}  // namespace shipauto::runtime
