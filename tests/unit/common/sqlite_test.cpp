// sqlite::Database and sqlite::Statement: handles owned and released, every failure an
// Error that names the file, the SQL and SQLite's message.
#include "common/sqlite/sqlite.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>

namespace shipauto::sqlite {
namespace {

std::string temp_file(const std::string& name) {
  const std::string dir = std::string(SHIPAUTO_BINARY_DIR) + "/testing/sqlite-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/" + name;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file + ext);
  return file;
}

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

constexpr int kCreate = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;

TEST(Sqlite, WritesAndReadsBackRows) {
  const std::string file = temp_file("rows.db");
  Database db(file, kCreate);
  EXPECT_EQ(db.file(), file);
  db.exec("CREATE TABLE t(id INTEGER PRIMARY KEY, name TEXT, data BLOB)");
  {
    Statement insert = db.prepare("INSERT INTO t(name, data) VALUES (?, ?)");
    const std::string names[] = {"a", std::string("b\0c", 3)};
    const std::uint8_t bytes[] = {0, 1, 2};
    for (const auto& name : names) {
      insert.reset();
      insert.bind_text(1, name);
      insert.bind_blob_static(2, bytes, sizeof bytes);
      insert.run();
    }
    insert.reset();
    insert.bind_null(1);
    insert.bind_null(2);
    insert.run();
  }
  Statement select = db.prepare("SELECT id, name, data FROM t ORDER BY id");
  ASSERT_TRUE(select.step());
  EXPECT_EQ(select.column_int64(0), 1);
  EXPECT_EQ(select.column_text(1), "a");
  EXPECT_EQ(select.column_blob(2), (std::vector<std::uint8_t>{0, 1, 2}));
  ASSERT_TRUE(select.step());
  EXPECT_EQ(select.column_text(1), std::string("b\0c", 3));  // embedded NUL kept
  ASSERT_TRUE(select.step());
  EXPECT_TRUE(select.column_is_null(1));
  EXPECT_EQ(select.column_text(1), "");
  EXPECT_TRUE(select.column_blob(2).empty());
  EXPECT_FALSE(select.step());
}

TEST(Sqlite, OpenFailureNamesTheFile) {
  try {
    Database db("/proc/no/such/dir/x.db", kCreate);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "/proc/no/such/dir/x.db: cannot open: ")) << e.what();
    EXPECT_EQ(e.code() & 0xff, SQLITE_CANTOPEN);
  }
}

TEST(Sqlite, ErrorsNameTheFileAndTheSql) {
  const std::string file = temp_file("errors.db");
  Database db(file, kCreate);
  db.exec("CREATE TABLE t(id INTEGER PRIMARY KEY, v TEXT NOT NULL)");
  try {
    db.exec("INSERT INTO nowhere VALUES (1)");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), file + ": cannot execute: no such table: nowhere")) << e.what();
    EXPECT_TRUE(contains(e.what(), "(SQL: INSERT INTO nowhere VALUES (1))")) << e.what();
    EXPECT_EQ(e.sqlite_message(), "no such table: nowhere");
  }
  try {
    static_cast<void>(db.prepare("SELEKT 1"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), file + ": cannot prepare: ")) << e.what();
    EXPECT_TRUE(contains(e.what(), "(SQL: SELEKT 1)")) << e.what();
  }
  EXPECT_THROW(static_cast<void>(db.prepare("  -- nothing  ")), Error);

  Statement insert = db.prepare("INSERT INTO t(id, v) VALUES (?, ?)");
  try {
    insert.bind_int64(3, 1);  // there are two parameters
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "cannot bind parameter 3")) << e.what();
    EXPECT_EQ(e.code(), SQLITE_RANGE);
  }
  insert.bind_int64(1, 1);
  insert.bind_null(2);  // NOT NULL
  try {
    insert.run();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), file + ": cannot execute: NOT NULL constraint failed: t.v")) << e.what();
    EXPECT_TRUE(contains(e.what(), "(SQL: INSERT INTO t(id, v) VALUES (?, ?))")) << e.what();
    EXPECT_EQ(e.code() & 0xff, SQLITE_CONSTRAINT);
  }
  // Reset by the failed step: usable again at once.
  insert.reset();
  insert.bind_int64(1, 1);
  insert.bind_text(2, "ok");
  insert.run();
  Statement count = db.prepare("SELECT COUNT(*) FROM t");
  ASSERT_TRUE(count.step());
  EXPECT_EQ(count.column_int64(0), 1);
  // A statement that returns rows where none is expected.
  Statement select = db.prepare("SELECT 1");
  EXPECT_THROW(select.run(), Error);
}

TEST(Sqlite, HandlesAreMoveOnlyOwners) {
  const std::string file = temp_file("move.db");
  Database a(file, kCreate);
  Database b(std::move(a));
  EXPECT_FALSE(a);  // NOLINT(bugprone-use-after-move): moved-from is empty by contract
  ASSERT_TRUE(b);
  Statement s = b.prepare("SELECT 42");
  Statement t(std::move(s));
  EXPECT_FALSE(s);  // NOLINT(bugprone-use-after-move)
  ASSERT_TRUE(t);
  EXPECT_EQ(t.sql(), "SELECT 42");
  ASSERT_TRUE(t.step());
  EXPECT_EQ(t.column_int(0), 42);
  s = std::move(t);
  EXPECT_TRUE(s);
  EXPECT_FALSE(t);  // NOLINT(bugprone-use-after-move)
}

TEST(Sqlite, CloseSaysWhenAStatementIsStillAlive) {
  const std::string file = temp_file("close.db");
  {
    Database db(file, kCreate);
    db.close();
    EXPECT_FALSE(db);
    db.close();  // again: nothing to do
  }
  Database db(file, kCreate);
  Statement alive = db.prepare("SELECT 1");
  try {
    db.close();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), file + ": cannot close: ")) << e.what();
    EXPECT_EQ(e.code(), SQLITE_BUSY);
  }
  EXPECT_FALSE(db);  // released once `alive` is finalized (sqlite3_close_v2)
}

TEST(Sqlite, ReadOnlyRefusesWrites) {
  const std::string file = temp_file("readonly.db");
  {
    Database db(file, kCreate);
    db.exec("CREATE TABLE t(x)");
  }
  Database db(file, SQLITE_OPEN_READONLY);
  try {
    db.exec("INSERT INTO t VALUES (1)");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code() & 0xff, SQLITE_READONLY) << e.what();
    EXPECT_TRUE(contains(e.what(), file)) << e.what();
  }
}

}  // namespace
}  // namespace shipauto::sqlite
