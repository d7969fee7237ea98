#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "services/cli/command.hpp"

namespace shipauto::cli {

// `shipauto nmea check FILE [--json]`: counts per sentence type, rejects by reason with the
// first problem of each kind (line number and detail). Exit 0 when the file was read (even
// with rejects: they are the answer), 2 when it cannot be read, is empty, or has no line that
// frames as a sentence.
int nmea_check_command(const std::string& file, bool json);
void add_nmea_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
