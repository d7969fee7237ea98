#include "common/sqlite/sqlite.hpp"

#include <utility>

namespace shipauto::sqlite {

namespace {

std::string message_of(sqlite3* db, int rc) {
  // sqlite3_errmsg describes the connection's last error, which is rc's unless rc came from
  // somewhere else (e.g. a bind): then the generic text of rc is the better one.
  if (db != nullptr && (sqlite3_extended_errcode(db) == rc || sqlite3_errcode(db) == rc)) {
    return sqlite3_errmsg(db);
  }
  return sqlite3_errstr(rc);
}

[[noreturn]] void throw_error(const std::string& file, const std::string& what, const std::string& message,
                              const std::string& sql, int rc) {
  std::string text = file + ": " + what + ": " + message;
  if (!sql.empty()) text += " (SQL: " + sql + ")";
  throw Error(text, rc, message);
}

}  // namespace

Statement::Statement(Statement&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)),
      stmt_(std::exchange(other.stmt_, nullptr)),
      file_(std::move(other.file_)),
      sql_(std::move(other.sql_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = std::exchange(other.db_, nullptr);
    stmt_ = std::exchange(other.stmt_, nullptr);
    file_ = std::move(other.file_);
    sql_ = std::move(other.sql_);
  }
  return *this;
}

std::string Statement::column_text(int column) const {
  const auto* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) return "";
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column));
  return std::string(reinterpret_cast<const char*>(text), size);
}

std::vector<std::uint8_t> Statement::column_blob(int column) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr || size <= 0) return {};
  return std::vector<std::uint8_t>(data, data + size);
}

void Statement::fail_bind(int rc, int index) const { fail("cannot bind parameter " + std::to_string(index), rc); }

void Statement::fail_step(int rc) {
  const std::string message = message_of(db_, rc);
  // The error stays with the statement until a reset; done here so that it can be reused.
  sqlite3_reset(stmt_);
  throw_error(file_, "cannot execute", message, sql_, rc);
}

void Statement::fail(const std::string& what, int rc) const { throw_error(file_, what, message_of(db_, rc), sql_, rc); }

Database::Database(const std::string& file, int flags) : file_(file) {
  const int rc = sqlite3_open_v2(file.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    // Even a failed open usually returns a handle (with the message); it must be closed.
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw_error(file, "cannot open", message, "", rc);
  }
  // Extended result codes: SQLITE_IOERR_WRITE rather than SQLITE_IOERR in Error::code().
  sqlite3_extended_result_codes(db_, 1);
}

Database::~Database() { sqlite3_close_v2(db_); }

Database::Database(Database&& other) noexcept : db_(std::exchange(other.db_, nullptr)), file_(std::move(other.file_)) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    file_ = std::move(other.file_);
  }
  return *this;
}

void Database::busy_timeout(int ms) {
  const int rc = sqlite3_busy_timeout(db_, ms);
  if (rc != SQLITE_OK) throw_error(file_, "cannot set the busy timeout", message_of(db_, rc), "", rc);
}

void Database::exec(const std::string& sql) {
  char* error = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    const std::string message = error != nullptr ? error : message_of(db_, rc);
    sqlite3_free(error);
    throw_error(file_, "cannot execute", message, sql, rc);
  }
}

Statement Database::prepare(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(stmt);
    throw_error(file_, "cannot prepare", message_of(db_, rc), sql, rc);
  }
  // A string of only whitespace or comments prepares to nothing: not a statement to step.
  if (stmt == nullptr) throw_error(file_, "cannot prepare", "no SQL statement", sql, SQLITE_MISUSE);
  return Statement(db_, stmt, file_, sql);
}

void Database::close() {
  if (db_ == nullptr) return;
  sqlite3* db = std::exchange(db_, nullptr);
  const int rc = sqlite3_close(db);
  if (rc != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db);
    sqlite3_close_v2(db);  // released once the statements still alive are finalized
    throw_error(file_, "cannot close", message, "", rc);
  }
}

}  // namespace shipauto::sqlite
