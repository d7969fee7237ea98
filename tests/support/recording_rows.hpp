#pragma once
// What a second connection sees committed in a recording that a recorder is writing (the
// recorder's WAL journal lets readers look without waiting for it): tests wait on these
// counts instead of sleeping for a flush.

#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <string>

namespace shipauto::test {

// Samples committed per topic name; empty while the file or its tables do not exist yet.
inline std::map<std::string, long> committed_per_topic(const std::string& file) {
  std::map<std::string, long> out;
  if (!std::filesystem::exists(file)) return out;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* stmt = nullptr;
    const char* sql = "SELECT t.name, count(*) FROM samples s JOIN topics t ON s.topic_id = t.id GROUP BY t.name";
    if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) == SQLITE_OK) {
      while (sqlite3_step(stmt) == SQLITE_ROW) {
        const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
        out[name ? name : ""] = static_cast<long>(sqlite3_column_int64(stmt, 1));
      }
    }
    sqlite3_finalize(stmt);
  }
  sqlite3_close(db);
  return out;
}

}  // namespace shipauto::test
