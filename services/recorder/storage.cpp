#include "services/recorder/storage.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace shipauto::recorder {

namespace {
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS topics(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  type_name TEXT NOT NULL,
  keyed INTEGER NOT NULL,
  qos TEXT NOT NULL,
  idl TEXT,
  UNIQUE(name, type_name));
CREATE TABLE IF NOT EXISTS samples(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  writer_guid TEXT NOT NULL,
  sequence_number INTEGER NOT NULL,
  source_timestamp_ns INTEGER NOT NULL,
  reception_timestamp_ns INTEGER NOT NULL,
  instance_handle BLOB,
  payload BLOB NOT NULL);
CREATE INDEX IF NOT EXISTS samples_by_topic_time ON samples(topic_id, reception_timestamp_ns);
CREATE TABLE IF NOT EXISTS writers(
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  writer_guid TEXT NOT NULL,
  vendor TEXT,
  qos TEXT,
  samples INTEGER NOT NULL,
  first_sequence INTEGER,
  last_sequence INTEGER,
  gaps INTEGER NOT NULL,
  PRIMARY KEY(topic_id, writer_guid));
)sql";
}  // namespace

std::string rotated_file_name(const std::string& file, int n) {
  if (n == 0) return file;
  const std::filesystem::path p(file);
  char suffix[16];
  std::snprintf(suffix, sizeof(suffix), "-%04d", n);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

Storage::Storage(StorageSettings settings) : settings_(std::move(settings)) {
  {
    std::lock_guard<std::mutex> lock(db_mutex_);
    open_file(settings_.file);
  }
  thread_ = std::thread([this] { run(); });
}

Storage::~Storage() {
  try {
    close();
  } catch (...) {
    // The failure was logged by whoever called close() first.
  }
}

void Storage::open_file(const std::string& file) {
  std::error_code ec;
  const auto parent = std::filesystem::path(file).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  sqlite::Database db;
  try {
    db = sqlite::Database(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  } catch (const sqlite::Error& e) {
    const std::string& reason = e.sqlite_message();
    throw sqlite::Error("cannot open recording " + file + ": " + reason, e.code(), reason);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    file_ = file;
  }
  db_ = std::move(db);
  try {
    db_.busy_timeout(2000);
    // Only takes effect on a new file (before its first table; an existing one keeps its
    // size). 16 KiB pages hold rows of a few KiB without overflow pages: fewer WAL frames,
    // write() calls and checkpoint copies per row. Measured here (README "Design and
    // schema"): a 4 KiB row ~16 us of CPU instead of ~27 us with 4 KiB pages; 100 B rows
    // about the same. 32 KiB pages (~10 us) make an empty file ~300 KiB, too coarse for
    // rotation by size, and small commits write more.
    db_.exec("PRAGMA page_size=16384");
    db_.exec("PRAGMA journal_mode=WAL");
    db_.exec("PRAGMA synchronous=NORMAL");
    db_.exec(kSchema);
    insert_ = db_.prepare(
        "INSERT INTO samples(topic_id, writer_guid, sequence_number, source_timestamp_ns, "
        "reception_timestamp_ns, instance_handle, payload) VALUES (?,?,?,?,?,?,?)");
    file_topic_ids_.clear();
    for (const auto& row : topics_) file_topic_ids_.push_back(insert_topic(row));
    for (const auto& kv : meta_) write_meta(kv.first, kv.second);
  } catch (...) {
    insert_ = sqlite::Statement();
    db_ = sqlite::Database();
    throw;
  }
  opened_at_ = now();
}

void Storage::close_file() {
  if (!db_) return;
  insert_ = sqlite::Statement();
  std::string error;
  try {
    db_.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  } catch (const sqlite::Error& e) {
    error = e.what();
  }
  db_.close();  // throws too; the connection is released either way
  if (!error.empty()) throw std::runtime_error(error);
}

StorageClock::time_point Storage::now() const { return settings_.now ? settings_.now() : StorageClock::now(); }

std::int64_t Storage::insert_topic(const TopicRow& row) {
  sqlite::Statement stmt = db_.prepare(
      "INSERT INTO topics(name, type_name, keyed, qos, idl) VALUES (?,?,?,?,?) "
      "ON CONFLICT(name, type_name) DO UPDATE SET qos=excluded.qos, keyed=excluded.keyed, "
      "idl=excluded.idl RETURNING id");
  stmt.bind_text(1, row.name);
  stmt.bind_text(2, row.type_name);
  stmt.bind_int64(3, row.keyed ? 1 : 0);
  stmt.bind_text(4, row.qos);
  if (row.idl.empty()) {
    stmt.bind_null(5);
  } else {
    stmt.bind_text(5, row.idl);
  }
  if (!stmt.step()) {
    throw std::runtime_error("recording " + file_ + ": cannot add topic " + row.name + ": no id returned");
  }
  const std::int64_t id = stmt.column_int64(0);
  stmt.run();  // to its end (SQLITE_DONE), so that nothing is left unchecked
  return id;
}

std::int64_t Storage::add_topic(const std::string& name, const std::string& type_name, bool keyed,
                                const std::string& qos, const std::string& idl) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  TopicRow row{name, type_name, qos, idl, keyed};
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name == name && topics_[i].type_name == type_name) {
      topics_[i] = row;
      if (db_) static_cast<void>(insert_topic(row));  // same row, so the same id as before
      return static_cast<std::int64_t>(i + 1);
    }
  }
  if (!db_) throw std::runtime_error("recording " + file_ + " is closed");
  file_topic_ids_.push_back(insert_topic(row));
  topics_.push_back(row);
  return static_cast<std::int64_t>(topics_.size());
}

void Storage::write_meta(const std::string& key, const std::string& value) {
  sqlite::Statement stmt = db_.prepare("INSERT OR REPLACE INTO meta(key, value) VALUES (?,?)");
  stmt.bind_text(1, key);
  stmt.bind_text(2, value);
  stmt.run();
}

void Storage::set_meta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  meta_[key] = value;
  if (db_) write_meta(key, value);
}

void Storage::set_writer_stats(const std::vector<WriterStats>& writers) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  if (!db_) return;
  sqlite::Statement stmt = db_.prepare(
      "INSERT OR REPLACE INTO writers(topic_id, writer_guid, vendor, qos, samples, first_sequence, "
      "last_sequence, gaps) VALUES (?,?,?,?,?,?,?,?)");
  for (const auto& w : writers) {
    if (w.topic_id < 1 || static_cast<std::size_t>(w.topic_id) > file_topic_ids_.size()) continue;
    stmt.reset();
    stmt.bind_int64(1, file_topic_ids_[static_cast<std::size_t>(w.topic_id - 1)]);
    stmt.bind_text(2, w.writer_guid);
    stmt.bind_text(3, w.vendor);
    stmt.bind_text(4, w.qos);
    stmt.bind_int64(5, static_cast<std::int64_t>(w.samples));
    stmt.bind_int64(6, w.first_sequence);
    stmt.bind_int64(7, w.last_sequence);
    stmt.bind_int64(8, static_cast<std::int64_t>(w.gaps));
    stmt.run();
  }
}

std::string Storage::current_file() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return file_;
}

int Storage::files() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return file_index_ + 1;
}

bool Storage::push(RecordedSample sample) {
  const std::size_t bytes = sample.payload.size() + sample.writer_guid.size() + 64;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_ || !failure_.empty() || queued_bytes_ + bytes > settings_.max_buffer_bytes) {
      ++dropped_;
      return false;
    }
    queued_bytes_ += bytes;
    queue_.push_back(std::move(sample));
    ++pushed_;
    if (queue_.size() < settings_.batch_size) return true;
  }
  cv_.notify_one();
  return true;
}

void Storage::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = pushed_;
  flush_requested_ = true;
  cv_.notify_one();
  flushed_cv_.wait(lock,
                   [&] { return committed_ >= target || !failure_.empty() || thread_.get_id() == std::thread::id(); });
}

std::size_t Storage::buffered_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queued_bytes_;
}

std::string Storage::failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failure_;
}

void Storage::commit(std::deque<RecordedSample>& batch) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  // Before the batch, so that no empty file is left behind at the end.
  maybe_rotate();
  db_.exec("BEGIN");
  try {
    for (const auto& s : batch) {
      insert_.reset();
      const auto index = static_cast<std::size_t>(s.topic_id - 1);
      insert_.bind_int64(1, index < file_topic_ids_.size() ? file_topic_ids_[index] : s.topic_id);
      insert_.bind_text_static(2, s.writer_guid);
      insert_.bind_int64(3, s.sequence_number);
      insert_.bind_int64(4, s.source_timestamp_ns);
      insert_.bind_int64(5, s.reception_timestamp_ns);
      if (s.instance_handle.empty()) {
        insert_.bind_null(6);
      } else {
        insert_.bind_blob_static(6, s.instance_handle.data(), s.instance_handle.size());
      }
      insert_.bind_blob_static(7, s.payload.data(), s.payload.size());
      insert_.run();
    }
  } catch (const sqlite::Error& e) {
    // None of the batch is kept. Some errors (disk full, I/O) make SQLite roll back by itself.
    std::string message = "recording " + std::string(e.what());
    if (sqlite3_get_autocommit(db_.get()) == 0) {
      try {
        db_.exec("ROLLBACK");
      } catch (const sqlite::Error& rollback) {
        message += "; then " + std::string(rollback.what());
      }
    }
    throw sqlite::Error(message, e.code(), e.sqlite_message());
  }
  db_.exec("COMMIT");
}

// db_mutex_ held, before a commit.
void Storage::maybe_rotate() {
  bool rotate = false;
  if (settings_.rotate_s > 0 && now() - opened_at_ >= std::chrono::duration<double>(settings_.rotate_s)) {
    rotate = true;
  }
  if (!rotate && settings_.rotate_bytes > 0) {
    // The logical size of the database, WAL content included.
    sqlite::Statement stmt = db_.prepare("SELECT page_count * page_size FROM pragma_page_count(), pragma_page_size()");
    const std::int64_t bytes = stmt.step() ? stmt.column_int64(0) : 0;
    rotate = static_cast<std::uint64_t>(bytes) >= settings_.rotate_bytes;
  }
  if (!rotate) return;
  const std::string closed = file_;
  // Never append to a file of an earlier run: take the next free name.
  int n = file_index_ + 1;
  std::error_code ec;
  while (std::filesystem::exists(rotated_file_name(settings_.file, n), ec)) ++n;
  const std::string next = rotated_file_name(settings_.file, n);
  close_file();
  open_file(next);  // throws (naming the file) when it cannot be opened
  {
    std::lock_guard<std::mutex> lock(mutex_);
    file_index_ = n;
  }
  if (settings_.on_rotate) settings_.on_rotate(closed, next);
}

void Storage::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait_for(lock, std::chrono::milliseconds(settings_.flush_interval_ms),
                 [&] { return stop_ || flush_requested_ || queue_.size() >= settings_.batch_size; });
    flush_requested_ = false;
    if (!queue_.empty() && failure_.empty()) {
      std::deque<RecordedSample> batch;
      batch.swap(queue_);
      const std::size_t n = batch.size();
      queued_bytes_ = 0;
      lock.unlock();  // push() keeps queuing while the disk works
      std::string error;
      try {
        commit(batch);
        stored_ += n;
      } catch (const std::exception& e) {
        error = e.what();
        dropped_ += n;
      }
      // Freed before the lock is taken again: thousands of payloads take a while (longer if
      // this thread is preempted), and push() on a DDS receive thread must not wait for it.
      std::deque<RecordedSample>().swap(batch);
      lock.lock();
      if (!error.empty() && failure_.empty()) failure_ = error;
      committed_ += n;
    }
    if (!failure_.empty() && !queue_.empty()) {
      // The file is unusable: what is queued is lost, and counted.
      dropped_ += queue_.size();
      committed_ += queue_.size();
      queue_.clear();
      queued_bytes_ = 0;
    }
    flushed_cv_.notify_all();
    if (stop_ && queue_.empty()) break;
  }
}

void Storage::close() {
  {
    std::lock_guard<std::mutex> lock(db_mutex_);
    if (!db_ && !thread_.joinable()) return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard<std::mutex> lock(db_mutex_);
    close_file();
  }
  const std::string failure = this->failure();
  if (!failure.empty()) throw std::runtime_error(failure);
}

}  // namespace shipauto::recorder
