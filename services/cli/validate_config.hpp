#pragma once

#include <string>
#include <vector>

namespace shipauto::cli {

// `shipauto validate-config FILE`: recognises the file's kind by its service section
// (simulation:, estimator:, monitor:, planner:, recorder: or launch:) and validates it
// with that service's own loader; a launch file is validated with every file it names.
int validate_config_command(const std::string& file, const std::vector<std::string>& search_dirs);

}  // namespace shipauto::cli
