#include "services/cli/recording_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace shipauto::cli {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// The first number in `text` after `prefix`, or nullopt.
std::optional<double> number_after(const std::string& text, const std::string& prefix) {
  if (text.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string rest = trim(text.substr(prefix.size()));
  char* end = nullptr;
  const double v = std::strtod(rest.c_str(), &end);
  if (end == rest.c_str()) return std::nullopt;
  return v;
}

std::vector<std::uint8_t> blob(sqlite3_stmt* stmt, int column) {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, column));
  const int size = sqlite3_column_bytes(stmt, column);
  if (data == nullptr || size <= 0) return {};
  return std::vector<std::uint8_t>(data, data + size);
}

std::string text(sqlite3_stmt* stmt, int column) {
  const auto* t = sqlite3_column_text(stmt, column);
  return t ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace

RecordedQos parse_recorded_qos(const std::string& qos_text) {
  RecordedQos qos;
  std::stringstream in(qos_text);
  std::string part;
  while (std::getline(in, part, ',')) {
    const std::string p = lower(trim(part));
    if (p == "reliable") {
      qos.reliable = true;
    } else if (p == "best_effort") {
      qos.reliable = false;
    } else if (p == "volatile") {
      qos.transient_local = false;
    } else if (p == "transient_local") {
      qos.transient_local = true;
    } else if (auto d = number_after(p, "keep_last")) {
      if (*d >= 1 && *d <= 1e9) qos.depth = static_cast<int>(*d);
    } else if (auto dl = number_after(p, "deadline")) {
      if (*dl >= 0) qos.deadline_ms = *dl;
    } else if (auto l = number_after(p, "liveliness lease")) {
      if (*l >= 0) qos.liveliness_lease_ms = *l;
    }
  }
  return qos;
}

RecordingReader::RecordingReader(const std::string& file) : file_(file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw RecordingError(file + ": no such recording file");
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(file + ": cannot open: " + message);
  }
  sqlite3_busy_timeout(db_, 2000);
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT id, name, type_name, keyed, qos FROM topics ORDER BY name, type_name", -1,
                         &stmt, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(file + ": not a shipauto recording (" + message + ")");
  }
  int rc = 0;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    RecordedTopic t;
    t.id = sqlite3_column_int64(stmt, 0);
    t.name = text(stmt, 1);
    t.type_name = text(stmt, 2);
    t.keyed = sqlite3_column_int(stmt, 3) != 0;
    t.qos = text(stmt, 4);
    topics_.push_back(std::move(t));
  }
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(file + ": cannot read: " + message);
  }
  // The samples table must be there too (a shipauto recording, not any SQLite file).
  if (sqlite3_prepare_v2(db_, "SELECT id, topic_id, writer_guid, sequence_number, source_timestamp_ns, "
                              "reception_timestamp_ns, instance_handle, payload FROM samples LIMIT 0",
                         -1, &stmt, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(file + ": not a shipauto recording (" + message + ")");
  }
  sqlite3_finalize(stmt);
}

RecordingReader::~RecordingReader() {
  if (db_ != nullptr) sqlite3_close(db_);
}

std::optional<std::string> RecordingReader::meta(const std::string& key) const {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT value FROM meta WHERE key = ?", -1, &stmt, nullptr) != SQLITE_OK) {
    return std::nullopt;
  }
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  std::optional<std::string> value;
  if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_type(stmt, 0) != SQLITE_NULL) value = text(stmt, 0);
  sqlite3_finalize(stmt);
  return value;
}

std::optional<int> RecordingReader::domain_id() const {
  const auto v = meta("domain_id");
  if (!v) return std::nullopt;
  char* end = nullptr;
  const long id = std::strtol(v->c_str(), &end, 10);
  if (end == v->c_str() || *end != '\0' || id < 0 || id > 232) return std::nullopt;
  return static_cast<int>(id);
}

std::string RecordingReader::where(const std::vector<std::int64_t>& topic_ids) const {
  if (topic_ids.empty()) return "";
  std::string w = " WHERE topic_id IN (";
  for (std::size_t i = 0; i < topic_ids.size(); ++i) w += (i ? "," : "") + std::to_string(topic_ids[i]);
  return w + ")";
}

void RecordingReader::for_each_sample(const std::vector<std::int64_t>& topic_ids,
                                      const std::function<bool(const StoredSample&)>& on_sample) const {
  const std::string sql =
      "SELECT id, topic_id, writer_guid, sequence_number, source_timestamp_ns, reception_timestamp_ns, "
      "instance_handle, payload FROM samples" +
      where(topic_ids) + " ORDER BY reception_timestamp_ns, id";
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    throw RecordingError(file_ + ": cannot read the samples: " + sqlite3_errmsg(db_));
  }
  int rc = 0;
  StoredSample s;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    s.id = sqlite3_column_int64(stmt, 0);
    s.topic_id = sqlite3_column_int64(stmt, 1);
    s.writer_guid = text(stmt, 2);
    s.sequence_number = sqlite3_column_int64(stmt, 3);
    s.source_timestamp_ns = sqlite3_column_int64(stmt, 4);
    s.reception_timestamp_ns = sqlite3_column_int64(stmt, 5);
    s.instance_handle = blob(stmt, 6);
    s.payload = blob(stmt, 7);
    if (!on_sample(s)) {
      rc = SQLITE_DONE;
      break;
    }
  }
  const std::string message = rc == SQLITE_DONE ? "" : sqlite3_errmsg(db_);
  sqlite3_finalize(stmt);
  if (!message.empty()) throw RecordingError(file_ + ": cannot read the samples: " + message);
}

std::int64_t RecordingReader::count_samples(const std::vector<std::int64_t>& topic_ids) const {
  const std::string sql = "SELECT COUNT(*) FROM samples" + where(topic_ids);
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    throw RecordingError(file_ + ": cannot count the samples: " + sqlite3_errmsg(db_));
  }
  std::int64_t n = 0;
  if (sqlite3_step(stmt) == SQLITE_ROW) n = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  return n;
}

}  // namespace shipauto::cli
