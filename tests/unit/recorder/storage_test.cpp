// The recorder's SQLite storage without DDS: samples stored byte-exact, batching, the
// buffer limit, and record-info reading the file back.
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>

#include "services/cli/record_info.hpp"
#include "services/recorder/storage.hpp"

namespace shipauto::recorder {
namespace {

std::string temp_file(const std::string& name) {
  const std::string dir = std::string(SHIPAUTO_BINARY_DIR) + "/testing/storage-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/" + name;
  std::filesystem::remove(file);
  return file;
}

RecordedSample sample(std::int64_t topic, std::int64_t seq, std::vector<std::uint8_t> payload) {
  RecordedSample s;
  s.topic_id = topic;
  s.writer_guid = "01.0f.00.00.00.00.00.00.00.00.00.01|0.0.1.3";
  s.sequence_number = seq;
  s.source_timestamp_ns = 1000 * seq;
  s.reception_timestamp_ns = 1000000000LL * seq;
  s.payload = std::move(payload);
  return s;
}

TEST(Storage, StoresPayloadsByteExactAndRecordInfoCountsThem) {
  const std::string file = temp_file("exact.db");
  {
    Storage storage({file, 50, 100, 1 << 20});
    const auto a = storage.add_topic("A", "shipauto::A", true, "RELIABLE", "struct A {};");
    const auto b = storage.add_topic("B", "other::B", false, "BEST_EFFORT", "");
    for (int i = 1; i <= 250; ++i) ASSERT_TRUE(storage.push(sample(a, i, {0, 1, 0, 0, static_cast<uint8_t>(i), 0})));
    ASSERT_TRUE(storage.push(sample(b, 1, {0, 1, 0, 0, 0xff})));
    storage.set_meta("sequence_gaps.A", "0");
    storage.close();
    EXPECT_EQ(storage.stored(), 251u);
    EXPECT_EQ(storage.dropped(), 0u);
  }
  auto info = cli::read_recording_info(file);
  ASSERT_TRUE(info.ok()) << info.error();
  ASSERT_EQ(info.value().topics.size(), 2u);
  EXPECT_EQ(info.value().topics[0].name, "A");
  EXPECT_EQ(info.value().topics[0].count, 250);
  EXPECT_EQ(info.value().topics[0].gaps, 0);
  EXPECT_NEAR(info.value().topics[0].rate_hz(), 1.0, 1e-9);
  EXPECT_EQ(info.value().topics[1].type, "other::B");
  EXPECT_EQ(info.value().topics[1].gaps, -1);

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, "SELECT payload FROM samples WHERE sequence_number = 7 AND topic_id = 1", -1, &stmt, nullptr);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, 0));
  const std::vector<std::uint8_t> got(bytes, bytes + sqlite3_column_bytes(stmt, 0));
  EXPECT_EQ(got, (std::vector<std::uint8_t>{0, 1, 0, 0, 7, 0}));
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

TEST(Storage, FlushMakesSamplesVisibleToReadersWhileRecording) {
  const std::string file = temp_file("flush.db");
  Storage storage({file, 60000, 1000000, 1 << 20});  // neither the interval nor the batch would flush
  const auto a = storage.add_topic("A", "shipauto::A", true, "", "");
  ASSERT_TRUE(storage.push(sample(a, 1, {0, 1, 0, 0})));
  storage.flush();
  auto info = cli::read_recording_info(file);
  ASSERT_TRUE(info.ok()) << info.error();
  EXPECT_EQ(info.value().topics.at(0).count, 1);
}

TEST(Storage, DropsAndCountsBeyondTheBufferLimit) {
  const std::string file = temp_file("limit.db");
  Storage storage({file, 60000, 1000000, 10000});
  const auto a = storage.add_topic("A", "shipauto::A", true, "", "");
  int accepted = 0;
  for (int i = 0; i < 100; ++i) accepted += storage.push(sample(a, i, std::vector<std::uint8_t>(1000, 0))) ? 1 : 0;
  EXPECT_LT(accepted, 100);
  EXPECT_EQ(storage.dropped(), static_cast<std::uint64_t>(100 - accepted));
  storage.close();
  EXPECT_EQ(storage.stored(), static_cast<std::uint64_t>(accepted));
}

TEST(Storage, UnopenableFileIsAClearError) {
  try {
    Storage storage({"/proc/no/such/dir/x.db", 200, 100, 1 << 20});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/no/such/dir/x.db"), std::string::npos) << e.what();
  }
}

TEST(RecordInfo, MissingAndForeignFilesAreReported) {
  EXPECT_FALSE(cli::read_recording_info("/nonexistent.db").ok());
  const std::string file = temp_file("foreign.txt");
  FILE* f = fopen(file.c_str(), "w");
  fputs("not a database at all, just text that is long enough to be a header..........", f);
  fclose(f);
  auto info = cli::read_recording_info(file);
  ASSERT_FALSE(info.ok());
  EXPECT_NE(info.error().find(file), std::string::npos) << info.error();
}

}  // namespace
}  // namespace shipauto::recorder
