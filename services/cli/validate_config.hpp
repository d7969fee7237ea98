#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "services/cli/command.hpp"

namespace shipauto::cli {

// `shipauto validate-config FILE`: recognises the file's kind by its service section
// (simulation:, estimator:, monitor:, planner:, recorder: or launch:) and validates it
// with that service's own loader; a launch file is validated together with the service
// file of every shipauto-* process it names.
int validate_config_command(const std::string& file, const std::vector<std::string>& search_dirs);
void add_validate_config_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
