#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

#include "services/cli/command.hpp"

namespace shipauto::cli {

// `shipauto export FILE --csv DIR`: one DIR/<topic>.csv per topic of a shipauto type
// (reception_timestamp_ns, source_timestamp_ns, writer_guid, sequence_number, then every
// field), samples in reception order; topics of other types are skipped with a line.
// Exit 0, 2 (bad recording), 1 (cannot write, or a payload that does not deserialize).
int export_csv_command(const std::string& file, const std::string& dir, std::ostream& out, std::ostream& err);
void add_export_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
