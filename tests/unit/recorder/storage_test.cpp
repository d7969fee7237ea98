// The recorder's SQLite storage without DDS: samples stored byte-exact, batching, the
// buffer limit, and record-info reading the file back.
#include "services/recorder/storage.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "services/cli/record_info.hpp"

namespace shipauto::recorder {
namespace {

std::string temp_file(const std::string& name) {
  const std::string dir = std::string(SHIPAUTO_BINARY_DIR) + "/testing/storage-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/" + name;
  std::filesystem::remove(file);
  return file;
}

StorageSettings settings(const std::string& file, int interval_ms, std::size_t batch, std::size_t bytes) {
  StorageSettings s;
  s.file = file;
  s.flush_interval_ms = interval_ms;
  s.batch_size = batch;
  s.max_buffer_bytes = bytes;
  return s;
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
    Storage storage(settings(file, 50, 100, 1 << 20));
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
  Storage storage(settings(file, 60000, 1000000, 1 << 20));  // neither the interval nor the batch would flush
  const auto a = storage.add_topic("A", "shipauto::A", true, "", "");
  ASSERT_TRUE(storage.push(sample(a, 1, {0, 1, 0, 0})));
  storage.flush();
  auto info = cli::read_recording_info(file);
  ASSERT_TRUE(info.ok()) << info.error();
  EXPECT_EQ(info.value().topics.at(0).count, 1);
}

TEST(Storage, DropsAndCountsBeyondTheBufferLimit) {
  const std::string file = temp_file("limit.db");
  Storage storage(settings(file, 60000, 1000000, 10000));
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
    Storage storage(settings("/proc/no/such/dir/x.db", 200, 100, 1 << 20));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/no/such/dir/x.db"), std::string::npos) << e.what();
  }
}

std::int64_t count(const std::string& file, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) return -1;
  sqlite3_stmt* stmt = nullptr;
  std::int64_t n = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK && sqlite3_step(stmt) == SQLITE_ROW) {
    n = sqlite3_column_int64(stmt, 0);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return n;
}

TEST(Storage, RotatedFileNamesSitNextToTheConfiguredOne) {
  EXPECT_EQ(rotated_file_name("/a/b/recording.db", 0), "/a/b/recording.db");
  EXPECT_EQ(rotated_file_name("/a/b/recording.db", 1), "/a/b/recording-0001.db");
  EXPECT_EQ(rotated_file_name("rec", 12), "rec-0012");
}

TEST(Storage, RotatesBySizeAndEachFileIsACompleteRecording) {
  const std::string file = temp_file("rotate.db");
  for (int n = 1; n < 50; ++n) std::filesystem::remove(rotated_file_name(file, n));
  auto st = settings(file, 10, 100, 64 << 20);
  st.rotate_bytes = 200 * 1024;
  std::vector<std::string> rotations;
  st.on_rotate = [&](const std::string& closed, const std::string& opened) {
    rotations.push_back(closed + ">" + opened);
  };
  const int total = 3000;
  {
    Storage storage(st);
    storage.set_meta("recorder", "test");
    const auto a = storage.add_topic("A", "shipauto::A", true, "RELIABLE", "struct A {};");
    const auto b = storage.add_topic("B", "other::B", false, "BEST_EFFORT", "");
    for (int i = 1; i <= total; ++i) {
      ASSERT_TRUE(storage.push(sample(i % 2 ? a : b, i, std::vector<std::uint8_t>(300, static_cast<std::uint8_t>(i)))));
      if (i % 100 == 0) storage.flush();
    }
    storage.close();
    EXPECT_EQ(storage.stored(), static_cast<std::uint64_t>(total));
    EXPECT_GE(storage.files(), 3);
    EXPECT_EQ(static_cast<std::size_t>(storage.files()), rotations.size() + 1);
  }
  ASSERT_GE(rotations.size(), 2u);
  EXPECT_EQ(rotations[0], file + ">" + rotated_file_name(file, 1));
  std::int64_t sum = 0;
  for (std::size_t n = 0; n <= rotations.size(); ++n) {
    const std::string f = rotated_file_name(file, static_cast<int>(n));
    EXPECT_EQ(count(f, "SELECT COUNT(*) FROM topics"), 2) << f;
    EXPECT_EQ(count(f, "SELECT COUNT(*) FROM meta WHERE key = 'recorder'"), 1) << f;
    EXPECT_EQ(count(f, "SELECT COUNT(*) FROM samples s LEFT JOIN topics t ON t.id = s.topic_id WHERE t.id IS NULL"), 0);
    const auto n_samples = count(f, "SELECT COUNT(*) FROM samples");
    EXPECT_GT(n_samples, 0) << f;
    if (n < rotations.size()) {
      EXPECT_LE(count(f, "SELECT page_count * page_size FROM pragma_page_count(), pragma_page_size()"),
                200 * 1024 + 2 * 100 * 400)
          << f;  // at most one batch beyond the limit
    }
    sum += n_samples;
    auto info = cli::read_recording_info(f);
    EXPECT_TRUE(info.ok()) << info.error();
  }
  EXPECT_EQ(sum, total);
}

TEST(Storage, RotatesByDuration) {
  const std::string file = temp_file("rotate_s.db");
  for (int n = 1; n < 50; ++n) std::filesystem::remove(rotated_file_name(file, n));
  auto st = settings(file, 10, 100, 64 << 20);
  st.rotate_s = 0.2;
  // The storage's own clock, advanced by the test: 60 ms between commits.
  std::atomic<std::int64_t> now_ms{0};
  const auto t0 = StorageClock::now();
  st.now = [&] { return t0 + std::chrono::milliseconds(now_ms.load()); };
  std::vector<std::string> rotations;
  st.on_rotate = [&](const std::string&, const std::string& opened) { rotations.push_back(opened); };
  Storage storage(st);
  const auto a = storage.add_topic("A", "shipauto::A", true, "", "");
  for (int i = 1; i <= 10; ++i) {
    ASSERT_TRUE(storage.push(sample(a, i, {0, 1, 0, 0})));
    storage.flush();  // committed at now_ms, before the clock moves on
    now_ms += 60;
  }
  storage.close();
  // Commits at 0, 60, ..., 540 ms: the one at 240 ms (>= 200 ms after the open at 0) opens a
  // new file, the one at 480 ms (>= 200 ms after 240 ms) the next.
  EXPECT_EQ(storage.files(), 3);
  EXPECT_EQ(rotations, (std::vector<std::string>{rotated_file_name(file, 1), rotated_file_name(file, 2)}));
  EXPECT_EQ(count(file, "SELECT COUNT(*) FROM samples"), 4);
  EXPECT_EQ(count(rotated_file_name(file, 1), "SELECT COUNT(*) FROM samples"), 4);
  EXPECT_EQ(count(rotated_file_name(file, 2), "SELECT COUNT(*) FROM samples"), 2);
}

TEST(Storage, WriterStatsAreStored) {
  const std::string file = temp_file("writers.db");
  {
    Storage storage(settings(file, 50, 100, 1 << 20));
    const auto a = storage.add_topic("A", "shipauto::A", true, "", "");
    WriterStats w;
    w.topic_id = a;
    w.writer_guid = "g1";
    w.vendor = "eProsima";
    w.qos = "RELIABLE, VOLATILE";
    w.samples = 10;
    w.first_sequence = 1;
    w.last_sequence = 12;
    w.gaps = 2;
    storage.set_writer_stats({w});
    storage.close();
  }
  EXPECT_EQ(count(file, "SELECT gaps FROM writers WHERE writer_guid = 'g1' AND vendor = 'eProsima'"), 2);
}

TEST(Storage, AppendingToAnOldFileMapsTopicIds) {
  const std::string file = temp_file("append.db");
  {
    Storage storage(settings(file, 50, 100, 1 << 20));
    storage.add_topic("X", "x::X", false, "", "");
    storage.close();
  }
  {
    Storage storage(settings(file, 50, 100, 1 << 20));
    const auto a = storage.add_topic("A", "shipauto::A", true, "", "");
    EXPECT_EQ(a, 1);
    ASSERT_TRUE(storage.push(sample(a, 1, {0, 1, 0, 0})));
    storage.close();
  }
  EXPECT_EQ(count(file, "SELECT COUNT(*) FROM samples s JOIN topics t ON t.id = s.topic_id WHERE t.name = 'A'"), 1);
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
