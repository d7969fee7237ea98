#include "services/cli/recording_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>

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
  if (std::filesystem::is_directory(file, ec)) throw RecordingError(file + ": is a directory, not a recording file");
  if (!std::filesystem::is_regular_file(file, ec)) throw RecordingError(file + ": no such recording file");
  try {
    db_ = sqlite::Database(file, SQLITE_OPEN_READONLY);
    db_.busy_timeout(2000);
  } catch (const sqlite::Error& e) {
    throw RecordingError(e.what());
  }
  // Both tables must be there (a shipauto recording, not any SQLite file); SQLite reads the
  // file's header when the first statement is prepared.
  sqlite::Statement topics;
  try {
    topics = db_.prepare("SELECT id, name, type_name, keyed, qos FROM topics ORDER BY name, type_name");
    static_cast<void>(
        db_.prepare("SELECT id, topic_id, writer_guid, sequence_number, source_timestamp_ns, "
                    "reception_timestamp_ns, instance_handle, payload FROM samples LIMIT 0"));
  } catch (const sqlite::Error& e) {
    throw RecordingError(file + ": not a shipauto recording (" + e.sqlite_message() + ")");
  }
  // Not required (older files may lack it): meta() is then empty for every key.
  try {
    static_cast<void>(db_.prepare("SELECT key, value FROM meta LIMIT 0"));
    has_meta_ = true;
  } catch (const sqlite::Error&) {
    has_meta_ = false;
  }
  try {
    while (topics.step()) {
      RecordedTopic t;
      t.id = topics.column_int64(0);
      t.name = topics.column_text(1);
      t.type_name = topics.column_text(2);
      t.keyed = topics.column_int(3) != 0;
      t.qos = topics.column_text(4);
      topics_.push_back(std::move(t));
    }
  } catch (const sqlite::Error& e) {
    throw RecordingError(file + ": cannot read: " + e.what());
  }
}

std::optional<std::string> RecordingReader::meta(const std::string& key) const {
  if (!has_meta_) return std::nullopt;
  try {
    sqlite::Statement stmt = db_.prepare("SELECT value FROM meta WHERE key = ?");
    stmt.bind_text(1, key);
    std::optional<std::string> value;
    if (stmt.step() && !stmt.column_is_null(0)) value = stmt.column_text(0);
    return value;
  } catch (const sqlite::Error& e) {
    throw RecordingError(e.what());
  }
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
  try {
    sqlite::Statement stmt = db_.prepare(sql);
    StoredSample s;
    while (stmt.step()) {
      s.id = stmt.column_int64(0);
      s.topic_id = stmt.column_int64(1);
      s.writer_guid = stmt.column_text(2);
      s.sequence_number = stmt.column_int64(3);
      s.source_timestamp_ns = stmt.column_int64(4);
      s.reception_timestamp_ns = stmt.column_int64(5);
      s.instance_handle = stmt.column_blob(6);
      s.payload = stmt.column_blob(7);
      if (!on_sample(s)) break;
    }
  } catch (const sqlite::Error& e) {
    throw RecordingError(file_ + ": cannot read the samples: " + e.what());
  }
}

std::int64_t RecordingReader::count_samples(const std::vector<std::int64_t>& topic_ids) const {
  try {
    sqlite::Statement stmt = db_.prepare("SELECT COUNT(*) FROM samples" + where(topic_ids));
    return stmt.step() ? stmt.column_int64(0) : 0;
  } catch (const sqlite::Error& e) {
    throw RecordingError(file_ + ": cannot count the samples: " + e.what());
  }
}

}  // namespace shipauto::cli
