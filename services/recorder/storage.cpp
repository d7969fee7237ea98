#include "services/recorder/storage.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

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
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open recording " + file + ": " + message);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    file_ = file;
  }
  db_ = db;
  try {
    sqlite3_busy_timeout(db_, 2000);
    // Only takes effect on a new file (before its first table; an existing one keeps its
    // size). 16 KiB pages hold rows of a few KiB without overflow pages: fewer WAL frames,
    // write() calls and checkpoint copies per row. Measured here (README "Design and
    // schema"): a 4 KiB row ~16 us of CPU instead of ~27 us with 4 KiB pages; 100 B rows
    // about the same. 32 KiB pages (~10 us) make an empty file ~300 KiB, too coarse for
    // rotation by size, and small commits write more.
    exec("PRAGMA page_size=16384");
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec(kSchema);
    if (sqlite3_prepare_v2(db_,
                           "INSERT INTO samples(topic_id, writer_guid, sequence_number, source_timestamp_ns, "
                           "reception_timestamp_ns, instance_handle, payload) VALUES (?,?,?,?,?,?,?)",
                           -1, &insert_, nullptr) != SQLITE_OK) {
      throw std::runtime_error("cannot prepare the recording " + file + ": " + sqlite3_errmsg(db_));
    }
    file_topic_ids_.clear();
    for (const auto& row : topics_) file_topic_ids_.push_back(insert_topic(row));
    for (const auto& kv : meta_) write_meta(kv.first, kv.second);
  } catch (...) {
    sqlite3_finalize(insert_);
    insert_ = nullptr;
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
  opened_at_ = std::chrono::steady_clock::now();
}

void Storage::close_file() {
  if (db_ == nullptr) return;
  sqlite3_finalize(insert_);
  insert_ = nullptr;
  sqlite3_exec(db_, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
  db_ = nullptr;
}

void Storage::exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw std::runtime_error("recording " + file_ + ": " + message);
  }
}

std::int64_t Storage::insert_topic(const TopicRow& row) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_,
                     "INSERT INTO topics(name, type_name, keyed, qos, idl) VALUES (?,?,?,?,?) "
                     "ON CONFLICT(name, type_name) DO UPDATE SET qos=excluded.qos, keyed=excluded.keyed, "
                     "idl=excluded.idl RETURNING id",
                     -1, &stmt, nullptr);
  if (stmt == nullptr) throw std::runtime_error("recording " + file_ + ": " + sqlite3_errmsg(db_));
  sqlite3_bind_text(stmt, 1, row.name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, row.type_name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(stmt, 3, row.keyed ? 1 : 0);
  sqlite3_bind_text(stmt, 4, row.qos.c_str(), -1, SQLITE_TRANSIENT);
  if (row.idl.empty()) {
    sqlite3_bind_null(stmt, 5);
  } else {
    sqlite3_bind_text(stmt, 5, row.idl.c_str(), -1, SQLITE_TRANSIENT);
  }
  std::int64_t id = -1;
  if (sqlite3_step(stmt) == SQLITE_ROW) id = sqlite3_column_int64(stmt, 0);
  const std::string message = sqlite3_errmsg(db_);
  sqlite3_finalize(stmt);
  if (id < 0) throw std::runtime_error("recording " + file_ + ": cannot add topic " + row.name + ": " + message);
  return id;
}

std::int64_t Storage::add_topic(const std::string& name, const std::string& type_name, bool keyed,
                                const std::string& qos, const std::string& idl) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  TopicRow row{name, type_name, qos, idl, keyed};
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name == name && topics_[i].type_name == type_name) {
      topics_[i] = row;
      if (db_ != nullptr) insert_topic(row);
      return static_cast<std::int64_t>(i + 1);
    }
  }
  if (db_ == nullptr) throw std::runtime_error("recording " + file_ + " is closed");
  file_topic_ids_.push_back(insert_topic(row));
  topics_.push_back(row);
  return static_cast<std::int64_t>(topics_.size());
}

void Storage::write_meta(const std::string& key, const std::string& value) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?,?)", -1, &stmt, nullptr);
  if (stmt == nullptr) return;
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_step(stmt);
  sqlite3_finalize(stmt);
}

void Storage::set_meta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  meta_[key] = value;
  if (db_ != nullptr) write_meta(key, value);
}

void Storage::set_writer_stats(const std::vector<WriterStats>& writers) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  if (db_ == nullptr) return;
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_,
                     "INSERT OR REPLACE INTO writers(topic_id, writer_guid, vendor, qos, samples, first_sequence, "
                     "last_sequence, gaps) VALUES (?,?,?,?,?,?,?,?)",
                     -1, &stmt, nullptr);
  if (stmt == nullptr) return;
  for (const auto& w : writers) {
    if (w.topic_id < 1 || static_cast<std::size_t>(w.topic_id) > file_topic_ids_.size()) continue;
    sqlite3_reset(stmt);
    sqlite3_bind_int64(stmt, 1, file_topic_ids_[static_cast<std::size_t>(w.topic_id - 1)]);
    sqlite3_bind_text(stmt, 2, w.writer_guid.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(stmt, 3, w.vendor.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(stmt, 4, w.qos.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(stmt, 5, static_cast<std::int64_t>(w.samples));
    sqlite3_bind_int64(stmt, 6, w.first_sequence);
    sqlite3_bind_int64(stmt, 7, w.last_sequence);
    sqlite3_bind_int64(stmt, 8, static_cast<std::int64_t>(w.gaps));
    sqlite3_step(stmt);
  }
  sqlite3_finalize(stmt);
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
  flushed_cv_.wait(lock, [&] { return committed_ >= target || !failure_.empty() || thread_.get_id() == std::thread::id(); });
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
  exec("BEGIN");
  for (const auto& s : batch) {
    sqlite3_reset(insert_);
    const auto index = static_cast<std::size_t>(s.topic_id - 1);
    sqlite3_bind_int64(insert_, 1, index < file_topic_ids_.size() ? file_topic_ids_[index] : s.topic_id);
    sqlite3_bind_text(insert_, 2, s.writer_guid.c_str(), -1, SQLITE_STATIC);
    sqlite3_bind_int64(insert_, 3, s.sequence_number);
    sqlite3_bind_int64(insert_, 4, s.source_timestamp_ns);
    sqlite3_bind_int64(insert_, 5, s.reception_timestamp_ns);
    if (s.instance_handle.empty()) {
      sqlite3_bind_null(insert_, 6);
    } else {
      sqlite3_bind_blob(insert_, 6, s.instance_handle.data(), static_cast<int>(s.instance_handle.size()), SQLITE_STATIC);
    }
    sqlite3_bind_blob(insert_, 7, s.payload.data(), static_cast<int>(s.payload.size()), SQLITE_STATIC);
    if (sqlite3_step(insert_) != SQLITE_DONE) {
      const std::string message = sqlite3_errmsg(db_);
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      throw std::runtime_error("recording " + file_ + ": cannot store a sample: " + message);
    }
  }
  exec("COMMIT");
}

// db_mutex_ held, before a commit.
void Storage::maybe_rotate() {
  bool rotate = false;
  if (settings_.rotate_s > 0 &&
      std::chrono::steady_clock::now() - opened_at_ >= std::chrono::duration<double>(settings_.rotate_s)) {
    rotate = true;
  }
  if (!rotate && settings_.rotate_bytes > 0) {
    // The logical size of the database, WAL content included.
    sqlite3_stmt* stmt = nullptr;
    std::int64_t bytes = 0;
    if (sqlite3_prepare_v2(db_, "SELECT page_count * page_size FROM pragma_page_count(), pragma_page_size()", -1,
                           &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW) {
      bytes = sqlite3_column_int64(stmt, 0);
    }
    sqlite3_finalize(stmt);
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
    if (db_ == nullptr && !thread_.joinable()) return;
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
