#pragma once

#include <sqlite3.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace shipauto::recorder {

// One received sample, exactly as it came off the wire (CDR with its encapsulation header).
struct RecordedSample {
  std::int64_t topic_id = 0;
  std::string writer_guid;          // "01.0f.xx....|0.0.1.3"
  std::int64_t sequence_number = 0;
  std::int64_t source_timestamp_ns = 0;
  std::int64_t reception_timestamp_ns = 0;
  std::vector<std::uint8_t> instance_handle;  // 16 bytes, empty when unknown
  std::vector<std::uint8_t> payload;
};

struct StorageSettings {
  std::string file;
  int flush_interval_ms = 200;
  std::size_t batch_size = 5000;
  std::size_t max_buffer_bytes = 64u << 20;
};

// The SQLite recording (WAL, synchronous=NORMAL) with a writer thread: push() only queues,
// so a slow disk never blocks DDS; the thread commits a transaction every flush interval
// or batch. Beyond max_buffer_bytes queued, samples are dropped and counted.
// Schema (documented in the recorder's README):
//   meta(key TEXT PRIMARY KEY, value TEXT)
//   topics(id INTEGER PRIMARY KEY, name, type_name, keyed, qos, idl)
//   samples(id INTEGER PRIMARY KEY, topic_id, writer_guid, sequence_number,
//           source_timestamp_ns, reception_timestamp_ns, instance_handle BLOB, payload BLOB)
class Storage {
 public:
  // Throws std::runtime_error naming the file and SQLite's message.
  explicit Storage(StorageSettings settings);
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;

  std::int64_t add_topic(const std::string& name, const std::string& type_name, bool keyed, const std::string& qos,
                         const std::string& idl);
  void set_meta(const std::string& key, const std::string& value);

  // Thread-safe; false (and counted) when the buffer limit is reached.
  bool push(RecordedSample sample);
  // Blocks until everything queued so far is committed.
  void flush();
  // Stops the thread after committing the queue; rethrows a storage failure as runtime_error.
  void close();

  std::uint64_t stored() const { return stored_; }
  std::uint64_t dropped() const { return dropped_; }
  std::size_t buffered_bytes() const;
  // Empty while healthy; the first error of the writer thread (disk full, I/O error).
  std::string failure() const;

 private:
  void run();
  void exec(const std::string& sql);
  void commit(std::deque<RecordedSample>& batch);

  StorageSettings settings_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  mutable std::mutex mutex_;     // queue, counters, failure
  std::mutex db_mutex_;          // the SQLite connection (writer thread, add_topic, set_meta)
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
  std::thread thread_;
};

}  // namespace shipauto::recorder
