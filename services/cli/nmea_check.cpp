#include "services/cli/nmea_check.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/nmea/check.hpp"
#include "common/runtime/exit_codes.hpp"
#include "services/cli/nmea_send.hpp"

namespace shipauto::cli {

int nmea_check_command(const std::string& file, bool json) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    std::cerr << "shipauto nmea check: " << file << ": is a directory, not an NMEA log" << std::endl;
    return runtime::kExitBadConfig;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::cerr << "shipauto nmea check: " << file << ": cannot open (no such file or no permission)" << std::endl;
    return runtime::kExitBadConfig;
  }
  const nmea::CheckReport r = nmea::check_stream(in);
  if (in.bad()) {
    std::cerr << "shipauto nmea check: " << file << ": read error" << std::endl;
    return runtime::kExitBadConfig;
  }
  // A file with no sentence at all is not an NMEA log (a binary file, the wrong file).
  const bool no_sentence = r.by_type.empty();
  const int rc = no_sentence ? runtime::kExitBadConfig : runtime::kExitOk;
  if (no_sentence) {
    std::cerr << "shipauto nmea check: " << file << ": "
              << (r.lines == 0 ? "empty: no line" : "not an NMEA log: no line frames as a sentence") << std::endl;
  }
  if (json) {
    nlohmann::json out;
    out["file"] = file;
    out["lines"] = r.lines;
    out["decoded"] = r.decoded;
    out["rejected"] = r.rejects.total();
    out["sentences"] = nlohmann::json::object();
    for (const auto& [type, n] : r.by_type) out["sentences"][type] = n;
    out["ais_messages"] = nlohmann::json::object();
    for (const auto& [type, n] : r.ais_by_message) out["ais_messages"][std::to_string(type)] = n;
    out["rejects"] = nlohmann::json::object();
    for (int i = 0; i < nmea::kReasonCount; ++i) {
      const auto reason = static_cast<nmea::Reason>(i);
      if (r.rejects[reason] == 0) continue;
      const auto& first = r.first.at(reason);
      out["rejects"][nmea::reason_name(reason)] = {
          {"count", r.rejects[reason]}, {"first_line", first.line}, {"first_problem", first.detail}};
    }
    std::cout << out.dump(2) << std::endl;
    return rc;
  }
  std::cout << fmt::format("{}: {} lines, {} decoded, {} rejected\n", file, r.lines, r.decoded, r.rejects.total());
  std::cout << "sentences per type (framed, checksum good):\n";
  for (const auto& [type, n] : r.by_type) std::cout << fmt::format("  {:<8} {:>9}\n", type, n);
  if (!r.ais_by_message.empty()) {
    std::cout << "AIS messages decoded per message type:\n";
    for (const auto& [type, n] : r.ais_by_message) std::cout << fmt::format("  {:<8} {:>9}\n", type, n);
  }
  std::cout << fmt::format("checksum failures: {}\n", r.rejects[nmea::Reason::kBadChecksum]);
  if (r.rejects.total() > 0) {
    std::cout << "rejects by reason (first of each kind):\n";
    for (int i = 0; i < nmea::kReasonCount; ++i) {
      const auto reason = static_cast<nmea::Reason>(i);
      if (r.rejects[reason] == 0) continue;
      const auto& first = r.first.at(reason);
      std::cout << fmt::format("  {:<14} {:>9}  line {}: {}\n", nmea::reason_name(reason), r.rejects[reason],
                               first.line, first.detail);
    }
  }
  return rc;
}

void add_nmea_command(CLI::App& app, Action& action) {
  auto* nmea = app.add_subcommand("nmea", "NMEA 0183 / IEC 61162-1 logs: check, send");
  nmea->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* check =
      nmea->add_subcommand("check", "counts per sentence type, checksum failures, first problem of each kind");
  check->add_option("file", *file, "NMEA log, one sentence a line (CR LF or LF)")->required();
  check->add_flag("--json", *json, "print JSON");
  check->callback([&action, file, json] { action = [file, json] { return nmea_check_command(*file, *json); }; });
  add_nmea_send_command(*nmea, action);
}

}  // namespace shipauto::cli
