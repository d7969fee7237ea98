#include "services/cli/record_info.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/runtime/exit_codes.hpp"

namespace shipauto::cli {

double TopicInfo::rate_hz() const {
  if (count < 2 || last_ns <= first_ns) return 0.0;
  return static_cast<double>(count - 1) / (static_cast<double>(last_ns - first_ns) * 1e-9);
}

Result<RecordingInfo> read_recording_info(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return Error{file + ": is a directory, not a recording file"};
  if (!std::filesystem::is_regular_file(file, ec)) return Error{file + ": no such recording file"};
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return Error{file + ": cannot open: " + message};
  }
  sqlite3_busy_timeout(db, 2000);
  const char* sql =
      "SELECT t.name, t.type_name, COUNT(s.id), COALESCE(MIN(s.reception_timestamp_ns), 0), "
      "COALESCE(MAX(s.reception_timestamp_ns), 0), COUNT(DISTINCT s.writer_guid), "
      "(SELECT value FROM meta WHERE key = 'sequence_gaps.' || t.name) "
      "FROM topics t LEFT JOIN samples s ON s.topic_id = t.id GROUP BY t.id ORDER BY t.name";
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) != SQLITE_OK) {
    std::string message = sqlite3_errmsg(db);
    sqlite3_close(db);
    return Error{file + ": not a shipauto recording (" + message + ")"};
  }
  RecordingInfo info;
  info.file = file;
  int rc = 0;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    TopicInfo t;
    t.name = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    t.type = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1));
    t.count = sqlite3_column_int64(stmt, 2);
    t.first_ns = sqlite3_column_int64(stmt, 3);
    t.last_ns = sqlite3_column_int64(stmt, 4);
    t.writers = sqlite3_column_int64(stmt, 5);
    if (sqlite3_column_type(stmt, 6) != SQLITE_NULL) t.gaps = sqlite3_column_int64(stmt, 6);
    info.topics.push_back(t);
  }
  std::string message = rc == SQLITE_DONE ? "" : sqlite3_errmsg(db);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  if (!message.empty()) return Error{file + ": cannot read: " + message};
  return info;
}

int record_info_command(const std::string& file, bool json) {
  auto info = read_recording_info(file);
  if (!info) {
    std::cerr << "shipauto record-info: " << info.error() << std::endl;
    return runtime::kExitBadConfig;
  }
  if (json) {
    nlohmann::json out;
    out["file"] = file;
    out["topics"] = nlohmann::json::array();
    for (const auto& t : info.value().topics) {
      nlohmann::json j{{"name", t.name},         {"type", t.type},       {"count", t.count},
                       {"first_ns", t.first_ns}, {"last_ns", t.last_ns}, {"rate_hz", t.rate_hz()},
                       {"writers", t.writers}};
      j["gaps"] = t.gaps >= 0 ? nlohmann::json(t.gaps) : nlohmann::json(nullptr);
      out["topics"].push_back(j);
    }
    std::cout << out.dump(2) << std::endl;
    return runtime::kExitOk;
  }
  // Columns as wide as the longest topic and type name (at least 18 and 28 characters).
  std::size_t name_w = 18, type_w = 28;
  for (const auto& t : info.value().topics) {
    name_w = std::max(name_w, t.name.size());
    type_w = std::max(type_w, t.type.size());
  }
  std::cout << fmt::format("{}\n{:<{}} {:<{}} {:>9} {:>10} {:>9} {:>8} {:>6}\n", file, "topic", name_w, "type", type_w,
                           "samples", "duration s", "rate Hz", "writers", "gaps");
  for (const auto& t : info.value().topics) {
    std::cout << fmt::format("{:<{}} {:<{}} {:>9} {:>10.1f} {:>9.2f} {:>8} {:>6}\n", t.name, name_w, t.type, type_w,
                             t.count, (t.last_ns - t.first_ns) * 1e-9, t.rate_hz(), t.writers,
                             t.gaps >= 0 ? std::to_string(t.gaps) : "-");
  }
  return runtime::kExitOk;
}

void add_record_info_command(CLI::App& app, Action& action) {
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("record-info", "topics, types, sample counts, rates and gaps of a recording");
  cmd->add_option("file", *file, "recording (SQLite)")->required();
  cmd->add_flag("--json", *json, "print JSON");
  cmd->callback([&action, file, json] { action = [file, json] { return record_info_command(*file, *json); }; });
}

}  // namespace shipauto::cli
