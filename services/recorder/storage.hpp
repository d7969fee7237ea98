#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/sqlite/sqlite.hpp"

namespace shipauto::recorder {

// One received sample, exactly as it came off the wire (CDR with its encapsulation header).
struct RecordedSample {
  std::int64_t topic_id = 0;
  std::string writer_guid;  // "01.0f.xx....|0.0.1.3"
  std::int64_t sequence_number = 0;
  std::int64_t source_timestamp_ns = 0;
  std::int64_t reception_timestamp_ns = 0;
  std::vector<std::uint8_t> instance_handle;  // 16 bytes, empty when unknown
  std::vector<std::uint8_t> payload;
};

using StorageClock = std::chrono::steady_clock;

struct StorageSettings {
  std::string file;
  int flush_interval_ms = 200;
  std::size_t batch_size = 5000;
  std::size_t max_buffer_bytes = 64u << 20;
  // Rotation: after a commit that makes the file (database + WAL) at least this big, or
  // once it has been open this long, the next samples go to a new file next to it
  // (recording.db, recording-0001.db, recording-0002.db, ...), each a complete recording
  // with its own meta and topics tables. 0 turns a criterion off.
  std::uint64_t rotate_bytes = 0;
  double rotate_s = 0;
  // Told the name of each new file (from the writer thread), e.g. to log it.
  std::function<void(const std::string& closed, const std::string& opened)> on_rotate{};
  // The clock of rotate_s (read by the writer thread before each commit); empty:
  // StorageClock::now. A test sets its own to advance time without waiting.
  std::function<StorageClock::time_point()> now{};
};

// Per writer of a topic, what the recorder saw (stored at stop in `writers`).
struct WriterStats {
  std::int64_t topic_id = 0;
  std::string writer_guid;
  std::string vendor;
  std::string qos;  // what the writer offered, e.g. "RELIABLE, TRANSIENT_LOCAL"
  std::uint64_t samples = 0;
  std::int64_t first_sequence = 0;
  std::int64_t last_sequence = 0;
  std::uint64_t gaps = 0;
};

// The name of the n-th file of a rotated recording: n = 0 is `file` itself, then
// `<stem>-0001<ext>` in the same directory.
std::string rotated_file_name(const std::string& file, int n);

// The SQLite recording (WAL, synchronous=NORMAL) with a writer thread: push() only queues,
// so a slow disk never blocks DDS; the thread commits a transaction every flush interval
// or batch. Beyond max_buffer_bytes queued, samples are dropped and counted.
// Schema (documented in the recorder's README):
//   meta(key TEXT PRIMARY KEY, value TEXT)
//   topics(id INTEGER PRIMARY KEY, name, type_name, keyed, qos, idl)
//   samples(id INTEGER PRIMARY KEY, topic_id, writer_guid, sequence_number,
//           source_timestamp_ns, reception_timestamp_ns, instance_handle BLOB, payload BLOB)
//   writers(topic_id, writer_guid, vendor, qos, samples, first_sequence, last_sequence, gaps)
// Topic ids returned by add_topic are the recording's own (1, 2, ... in call order); each
// file maps them to its own rows, so rotation and appending to an old file work alike.
class Storage {
 public:
  // Throws std::runtime_error (sqlite::Error) naming the file and SQLite's message.
  explicit Storage(StorageSettings settings);
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;

  // Throws (sqlite::Error) when the topic cannot be stored.
  std::int64_t add_topic(const std::string& name, const std::string& type_name, bool keyed, const std::string& qos,
                         const std::string& idl);
  // Stored in the current file and repeated in every later one. Throws (sqlite::Error).
  void set_meta(const std::string& key, const std::string& value);
  // Replaces the current file's `writers` rows (at stop). Throws (sqlite::Error).
  void set_writer_stats(const std::vector<WriterStats>& writers);

  // Thread-safe; false (and counted in dropped()) when the buffer limit is reached or the
  // storage has failed. Not [[nodiscard]]: the loss is counted here, most callers go on.
  bool push(RecordedSample sample);
  // Blocks until everything queued so far is committed.
  void flush();
  // Stops the thread after committing the queue; rethrows a storage failure as runtime_error.
  void close();

  std::uint64_t stored() const { return stored_; }
  std::uint64_t dropped() const { return dropped_; }
  std::size_t buffered_bytes() const;
  // Empty while healthy; the first error of the writer thread (disk full, I/O error).
  [[nodiscard]] std::string failure() const;
  // The file samples go to now, and how many files this recording has used.
  std::string current_file() const;
  int files() const;

 private:
  struct TopicRow {
    std::string name, type_name, qos, idl;
    bool keyed = false;
  };
  void run();
  void commit(std::deque<RecordedSample>& batch);
  // Opens `file` (schema, pragmas, statement) and writes every known topic and meta value
  // into it; db_mutex_ held. Throws runtime_error naming the file.
  void open_file(const std::string& file);
  // Checkpoints the WAL into the file and closes it; db_mutex_ held. Throws when SQLite
  // cannot (the connection is released all the same).
  void close_file();
  StorageClock::time_point now() const;
  std::int64_t insert_topic(const TopicRow& row);
  void write_meta(const std::string& key, const std::string& value);
  void maybe_rotate();

  StorageSettings settings_;
  sqlite::Database db_;       // db_mutex_
  sqlite::Statement insert_;  // db_mutex_: the INSERT of a sample
  mutable std::mutex mutex_;  // queue, counters, failure
  std::mutex db_mutex_;       // the SQLite connection (writer thread, add_topic, set_meta)
  std::condition_variable cv_;
  std::condition_variable flushed_cv_;
  std::deque<RecordedSample> queue_;
  std::size_t queued_bytes_ = 0;
  std::uint64_t pushed_ = 0;
  std::uint64_t committed_ = 0;
  bool stop_ = false;
  bool flush_requested_ = false;
  std::string failure_;
  std::atomic<std::uint64_t> stored_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::vector<TopicRow> topics_;              // db_mutex_
  std::vector<std::int64_t> file_topic_ids_;  // db_mutex_: recording id - 1 -> this file's id
  std::map<std::string, std::string> meta_;   // db_mutex_
  std::string file_;                          // db_mutex_ (written), mutex_ for readers
  int file_index_ = 0;
  StorageClock::time_point opened_at_;
  std::thread thread_;
};

}  // namespace shipauto::recorder
