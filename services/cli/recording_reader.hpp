#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/sqlite/sqlite.hpp"

namespace shipauto::cli {

// A recording that cannot be opened or read (missing, not SQLite, not a shipauto schema).
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One row of `topics`.
struct RecordedTopic {
  std::int64_t id = 0;
  std::string name;
  std::string type_name;
  bool keyed = false;
  std::string qos;  // e.g. "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000"
};

// One row of `samples`.
struct StoredSample {
  std::int64_t id = 0;
  std::int64_t topic_id = 0;
  std::string writer_guid;
  std::int64_t sequence_number = 0;
  std::int64_t source_timestamp_ns = 0;
  std::int64_t reception_timestamp_ns = 0;
  std::vector<std::uint8_t> instance_handle;  // empty when NULL
  std::vector<std::uint8_t> payload;
};

// The QoS of a topic as the recorder describes it in `topics.qos`.
struct RecordedQos {
  bool reliable = true;
  bool transient_local = false;
  int depth = 1;
  double deadline_ms = 0;          // 0: none
  double liveliness_lease_ms = 0;  // 0: none
};

// Parses "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000[, deadline N ms][, liveliness lease N ms]";
// case-insensitive, unknown parts ignored, missing parts keep the defaults (RELIABLE,
// VOLATILE, KEEP_LAST 1).
RecordedQos parse_recorded_qos(const std::string& text);

// Read-only access to a shipauto recording (the recorder's SQLite schema). Safe to use
// while the recorder still writes the file (WAL).
class RecordingReader {
 public:
  // Throws RecordingError naming the file.
  explicit RecordingReader(const std::string& file);
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  const std::string& file() const { return file_; }
  // Ordered by name, then type name.
  const std::vector<RecordedTopic>& topics() const { return topics_; }
  // Empty when the key (or the meta table) is not there; throws RecordingError on a read
  // failure.
  std::optional<std::string> meta(const std::string& key) const;
  // meta `domain_id` when it is an integer.
  std::optional<int> domain_id() const;

  // Samples of the given topic ids (all when empty) in reception order (then storage
  // order); `on_sample` returns false to stop. Throws RecordingError on a read failure.
  void for_each_sample(const std::vector<std::int64_t>& topic_ids,
                       const std::function<bool(const StoredSample&)>& on_sample) const;
  [[nodiscard]] std::int64_t count_samples(const std::vector<std::int64_t>& topic_ids) const;

 private:
  std::string where(const std::vector<std::int64_t>& topic_ids) const;

  std::string file_;
  mutable sqlite::Database db_;  // statements are prepared on it by the const readers
  bool has_meta_ = false;
  std::vector<RecordedTopic> topics_;
};

}  // namespace shipauto::cli
