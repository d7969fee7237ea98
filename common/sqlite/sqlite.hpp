#pragma once

// A small owner of SQLite handles: Database (sqlite3*) and Statement (sqlite3_stmt*), both
// move-only, released in their destructors. Every sqlite3_* return code is checked; a
// failure throws sqlite::Error naming the file, the SQL and SQLite's message. The calls of
// a hot insert loop (bind, step, reset) are inline and only build a message on failure.

#include <sqlite3.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace shipauto::sqlite {

// what(): "<file>: <what>: <SQLite's message> (SQL: <sql>)"; code(): SQLite's (extended)
// result code; sqlite_message(): SQLite's message alone.
class Error : public std::runtime_error {
 public:
  Error(const std::string& what, int code, std::string sqlite_message = "")
      : std::runtime_error(what), code_(code), sqlite_message_(std::move(sqlite_message)) {}
  int code() const { return code_; }
  const std::string& sqlite_message() const { return sqlite_message_; }

 private:
  int code_;
  std::string sqlite_message_;
};

class Statement {
 public:
  Statement() = default;
  ~Statement() { sqlite3_finalize(stmt_); }  // its result repeats the last step's: nothing new
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;

  explicit operator bool() const { return stmt_ != nullptr; }
  sqlite3_stmt* get() const { return stmt_; }
  const std::string& sql() const { return sql_; }

  // Parameters are numbered from 1. The _static forms keep a pointer to the caller's bytes
  // (SQLITE_STATIC): they must stay put until the next step/reset.
  void bind_null(int index) { check_bind(sqlite3_bind_null(stmt_, index), index); }
  void bind_int64(int index, std::int64_t value) { check_bind(sqlite3_bind_int64(stmt_, index, value), index); }
  void bind_text(int index, const std::string& value) {
    check_bind(sqlite3_bind_text(stmt_, index, value.data(), size_of(value), SQLITE_TRANSIENT), index);
  }
  void bind_text_static(int index, const std::string& value) {
    check_bind(sqlite3_bind_text(stmt_, index, value.data(), size_of(value), SQLITE_STATIC), index);
  }
  void bind_blob_static(int index, const void* data, std::size_t size) {
    check_bind(sqlite3_bind_blob(stmt_, index, data, static_cast<int>(size), SQLITE_STATIC), index);
  }

  // True: a row is there to read; false: done. Throws on an error (after a reset, so the
  // statement can be used again).
  [[nodiscard]] bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail_step(rc);
  }
  // Steps a statement that returns no row (INSERT, UPDATE, ...); throws when it does.
  void run() {
    if (step()) fail("returned a row where none was expected", SQLITE_MISUSE);
  }
  void reset() {
    const int rc = sqlite3_reset(stmt_);
    if (rc != SQLITE_OK) fail("cannot reset", rc);
  }

  bool column_is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }
  std::int64_t column_int64(int column) const { return sqlite3_column_int64(stmt_, column); }
  int column_int(int column) const { return sqlite3_column_int(stmt_, column); }
  // "" when NULL.
  std::string column_text(int column) const;
  // Empty when NULL or empty.
  std::vector<std::uint8_t> column_blob(int column) const;

 private:
  friend class Database;
  Statement(sqlite3* db, sqlite3_stmt* stmt, std::string file, std::string sql)
      : db_(db), stmt_(stmt), file_(std::move(file)), sql_(std::move(sql)) {}

  static int size_of(const std::string& s) { return static_cast<int>(s.size()); }
  void check_bind(int rc, int index) {
    if (rc != SQLITE_OK) fail_bind(rc, index);
  }
  [[noreturn]] void fail_bind(int rc, int index) const;
  [[noreturn]] void fail_step(int rc);
  [[noreturn]] void fail(const std::string& what, int rc) const;

  sqlite3* db_ = nullptr;  // not owned: the Database this was prepared on
  sqlite3_stmt* stmt_ = nullptr;
  std::string file_;
  std::string sql_;
};

class Database {
 public:
  Database() = default;
  // Opens `file` with sqlite3_open_v2 flags (SQLITE_OPEN_READONLY, ...). Throws Error
  // "<file>: cannot open: <message>".
  Database(const std::string& file, int flags);
  // Closes with sqlite3_close_v2: never fails; statements still alive keep it until they go.
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;

  explicit operator bool() const { return db_ != nullptr; }
  sqlite3* get() const { return db_; }
  const std::string& file() const { return file_; }

  void busy_timeout(int ms);
  // Runs one or more statements that return no rows.
  void exec(const std::string& sql);
  [[nodiscard]] Statement prepare(const std::string& sql);
  // Closes now and says so when SQLite cannot (a statement still alive: then the handle is
  // released when it goes). Empty afterwards either way.
  void close();

 private:
  sqlite3* db_ = nullptr;
  std::string file_;
};

}  // namespace shipauto::sqlite
