#include "services/recorder/storage.hpp"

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
)sql";
}  // namespace

Storage::Storage(StorageSettings settings) : settings_(std::move(settings)) {
  std::error_code ec;
  const auto parent = std::filesystem::path(settings_.file).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (sqlite3_open_v2(settings_.file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open recording " + settings_.file + ": " + message);
  }
  try {
    sqlite3_busy_timeout(db_, 2000);
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec(kSchema);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
  if (sqlite3_prepare_v2(db_,
                         "INSERT INTO samples(topic_id, writer_guid, sequence_number, source_timestamp_ns, "
                         "reception_timestamp_ns, instance_handle, payload) VALUES (?,?,?,?,?,?,?)",
                         -1, &insert_, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot prepare the recording " + settings_.file + ": " + message);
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

void Storage::exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw std::runtime_error("recording " + settings_.file + ": " + message);
  }
}

std::int64_t Storage::add_topic(const std::string& name, const std::string& type_name, bool keyed,
                                const std::string& qos, const std::string& idl) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_,
                     "INSERT INTO topics(name, type_name, keyed, qos, idl) VALUES (?,?,?,?,?) "
                     "ON CONFLICT(name, type_name) DO UPDATE SET qos=excluded.qos RETURNING id",
                     -1, &stmt, nullptr);
  if (stmt == nullptr) throw std::runtime_error("recording " + settings_.file + ": " + sqlite3_errmsg(db_));
  sqlite3_bind_text(stmt, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, type_name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(stmt, 3, keyed ? 1 : 0);
  sqlite3_bind_text(stmt, 4, qos.c_str(), -1, SQLITE_TRANSIENT);
  if (idl.empty()) {
    sqlite3_bind_null(stmt, 5);
  } else {
    sqlite3_bind_text(stmt, 5, idl.c_str(), -1, SQLITE_TRANSIENT);
  }
  std::int64_t id = -1;
  if (sqlite3_step(stmt) == SQLITE_ROW) id = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  if (id < 0) throw std::runtime_error("recording " + settings_.file + ": cannot add topic " + name);
  return id;
}

void Storage::set_meta(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lock(db_mutex_);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?,?)", -1, &stmt, nullptr);
  if (stmt == nullptr) return;
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_step(stmt);
  sqlite3_finalize(stmt);
}

bool Storage::push(RecordedSample sample) {
  const std::size_t bytes = sample.payload.size() + sample.writer_guid.size() + 64;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_ || queued_bytes_ + bytes > settings_.max_buffer_bytes) {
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
  exec("BEGIN");
  for (const auto& s : batch) {
    sqlite3_reset(insert_);
    sqlite3_bind_int64(insert_, 1, s.topic_id);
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
      throw std::runtime_error("recording " + settings_.file + ": cannot store a sample: " + message);
    }
  }
  exec("COMMIT");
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
      lock.lock();
      if (!error.empty() && failure_.empty()) failure_ = error;
      committed_ += n;
    }
    flushed_cv_.notify_all();
    if (stop_ && queue_.empty()) break;
  }
}

void Storage::close() {
  if (db_ == nullptr) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
  sqlite3_finalize(insert_);
  insert_ = nullptr;
  sqlite3_exec(db_, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
  db_ = nullptr;
  const std::string failure = failure_;
  if (!failure.empty()) throw std::runtime_error(failure);
}

}  // namespace shipauto::recorder
