// The recorder's storage: 16 KiB pages in a new file (4 KiB rows byte-exact), an existing
// file's page size kept when appending.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "services/recorder/storage.hpp"

namespace shipauto::recorder {
namespace {

std::string temp_file(const std::string& name) {
  const std::string dir = std::string(SHIPAUTO_BINARY_DIR) + "/testing/storage-pages-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/" + name;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file + ext);
  return file;
}

std::int64_t query_int(const std::string& file, const char* sql) {
  sqlite3* db = nullptr;
  std::int64_t v = -1;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
      v = sqlite3_column_int64(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return v;
}

RecordedSample sample(std::int64_t topic, std::int64_t seq, std::size_t size) {
  RecordedSample s;
  s.topic_id = topic;
  s.writer_guid = "01.0f.00.00.00.00.00.00.00.00.00.01|0.0.1.3";
  s.sequence_number = seq;
  s.source_timestamp_ns = seq;
  s.reception_timestamp_ns = seq;
  s.payload.assign(size, static_cast<std::uint8_t>(seq));
  s.payload[0] = 0;
  s.payload[1] = 1;
  return s;
}

StorageSettings settings(const std::string& file) {
  StorageSettings s;
  s.file = file;
  s.flush_interval_ms = 20;
  return s;
}

TEST(RecorderStoragePages, NewFileHas16KiBPagesAndKeeps4KiBRowsByteExact) {
  const std::string file = temp_file("new.db");
  {
    Storage storage(settings(file));
    const auto t = storage.add_topic("A", "x::A", false, "RELIABLE", "");
    for (int i = 1; i <= 100; ++i) ASSERT_TRUE(storage.push(sample(t, i, 4096)));
    storage.close();
    EXPECT_EQ(storage.stored(), 100u);
  }
  EXPECT_EQ(query_int(file, "PRAGMA page_size"), 16384);
  EXPECT_EQ(query_int(file, "SELECT COUNT(*) FROM samples WHERE length(payload) = 4096"), 100);
  EXPECT_EQ(query_int(file,
                      "SELECT COUNT(*) FROM samples WHERE sequence_number = 7 AND "
                      "hex(substr(payload, 1, 6)) = '000107070707' AND hex(substr(payload, 4096, 1)) = '07'"),
            1);
}

TEST(RecorderStoragePages, AppendingToAFileWithOtherPagesKeepsItsPageSize) {
  const std::string file = temp_file("old.db");
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "PRAGMA page_size=4096; CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);", nullptr,
                           nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  ASSERT_EQ(query_int(file, "PRAGMA page_size"), 4096);
  for (int run = 0; run < 2; ++run) {
    Storage storage(settings(file));
    const auto t = storage.add_topic("A", "x::A", false, "RELIABLE", "");
    for (int i = 1; i <= 50; ++i) ASSERT_TRUE(storage.push(sample(t, i, 100 + 2000 * run)));
    storage.close();
  }
  EXPECT_EQ(query_int(file, "PRAGMA page_size"), 4096);
  EXPECT_EQ(query_int(file, "SELECT COUNT(*) FROM samples"), 100);
}

}  // namespace
}  // namespace shipauto::recorder
