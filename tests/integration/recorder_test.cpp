// The recorder as a process against test publishers over real Fast DDS: topics and types
// learned from discovery (a type it was not built with, byte-exact), TRANSIENT_LOCAL
// history for a late joiner, allow/block patterns, the loss bound after SIGKILL, and clear
// failures for an unopenable file and a full disk.
#include <gtest/gtest.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <sqlite3.h>
#include <sys/mount.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "common/dds/participant.hpp"
#include "services/recorder/raw_type.hpp"
#include "tests/integration/process.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

const std::string kRecorder = SHIPAUTO_BINARY_DIR "/bin/shipauto-recorder";

std::string recorder_yaml(int domain, const std::string& file, int flush_ms, const std::string& rules) {
  return "service: {name: recorder-test, log_level: info}\n"
         "dds:\n  domain_id: " + std::to_string(domain) + "\n"
         "recorder:\n  file: " + file + "\n  flush_interval_ms: " + std::to_string(flush_ms) + "\n" + rules;
}

// A raw writer in the test process, of any type name.
struct RawWriter {
  RawWriter(dds::Participant& p, const std::string& topic, const std::string& type, bool keyed, bool transient_local,
            int depth) {
    fdds::Topic* t = p.topic(topic, fdds::TypeSupport(new recorder::RawType(type, keyed)));
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = depth;
    qos.data_sharing().off();
    writer = p.publisher()->create_datawriter(t, qos);
    participant = &p;
  }
  ~RawWriter() {
    if (writer != nullptr) participant->publisher()->delete_datawriter(writer);
  }
  bool write(const std::vector<std::uint8_t>& payload) {
    recorder::RawSample s;
    s.payload = payload;
    for (int attempt = 0; attempt < 100; ++attempt) {
      if (writer->write(&s)) return true;
      std::this_thread::sleep_for(1ms);
    }
    return false;
  }
  int matched() {
    fdds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    return st.current_count;
  }
  bool wait_matched(std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      if (matched() > 0) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }
  dds::Participant* participant = nullptr;
  fdds::DataWriter* writer = nullptr;
};


config::DdsSettings dds_settings(int domain) {
  config::DdsSettings s;
  s.domain_id = domain;
  return s;
}

// Payload i: little-endian CDR header, the counter, and 7 more bytes (an odd length, to
// see what the wire pads).
std::vector<std::uint8_t> payload(std::uint32_t i) {
  std::vector<std::uint8_t> p = {0x00, 0x01, 0x00, 0x00};
  for (int b = 0; b < 4; ++b) p.push_back(static_cast<std::uint8_t>(i >> (8 * b)));
  for (int b = 0; b < 7; ++b) p.push_back(static_cast<std::uint8_t>(0xa0 + b));
  return p;
}

struct Db {
  explicit Db(const std::string& file) { ok = sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK; }
  ~Db() { sqlite3_close(db); }
  // Each row's columns as text/blob bytes.
  std::vector<std::vector<std::string>> rows(const std::string& sql) {
    std::vector<std::vector<std::string>> out;
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db);
      return out;
    }
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
        const auto* b = static_cast<const char*>(sqlite3_column_blob(stmt, c));
        row.emplace_back(b ? std::string(b, static_cast<std::size_t>(sqlite3_column_bytes(stmt, c))) : "");
      }
      out.push_back(row);
    }
    sqlite3_finalize(stmt);
    return out;
  }
  sqlite3* db = nullptr;
  bool ok = false;
};

bool wait_for_log(Process& p, const std::string& text, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (p.log().find(text) != std::string::npos) return true;
    if (!p.running()) return false;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

TEST(Recorder, LateJoinerRecordsTransientLocalHistoryOfAnUnknownTypeByteExact) {
  const int domain = 171;
  const std::string dir = make_temp_dir("recorder-late");
  const int n = 25;
  dds::Participant participant(dds_settings(domain), "test-publisher");
  RawWriter thing(participant, "Thing", "thirdparty::Thing", false, true, n);
  RawWriter debug(participant, "DebugThing", "thirdparty::Thing", false, true, n);
  RawWriter other(participant, "Other", "vendor::Other", false, true, n);
  ASSERT_NE(thing.writer, nullptr);
  for (std::uint32_t i = 1; i <= n; ++i) {
    ASSERT_TRUE(thing.write(payload(i)));
    ASSERT_TRUE(debug.write(payload(i)));
    ASSERT_TRUE(other.write(payload(i)));
  }
  // Only then the recorder: everything it gets comes from the writers' histories.
  write_file(dir + "/recorder.yaml",
             recorder_yaml(domain, "rec.db", 100,
                           "  allow: [{topic: \"*\", type: \"thirdparty::*\"}, {topic: \"Oth?r\"}]\n"
                           "  block: [{topic: \"Debug*\"}, {type: \"vendor::*\"}]\n"));
  Process rec({kRecorder, "--config", dir + "/recorder.yaml"}, dir + "/recorder.log");
  ASSERT_TRUE(thing.wait_matched(10s)) << rec.log();
  ASSERT_TRUE(wait_for_log(rec, "recording Thing", 5s)) << rec.log();
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(debug.matched(), 0);
  EXPECT_EQ(other.matched(), 0);
  const auto rc = rec.terminate(5s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << rec.log();

  Db db(dir + "/rec.db");
  ASSERT_TRUE(db.ok);
  auto topics = db.rows("SELECT name, type_name, keyed, qos, COALESCE(idl, '<null>') FROM topics ORDER BY name");
  ASSERT_EQ(topics.size(), 1u) << rec.log();
  EXPECT_EQ(topics[0][0], "Thing");
  EXPECT_EQ(topics[0][1], "thirdparty::Thing");
  EXPECT_EQ(topics[0][2], "0");
  EXPECT_EQ(topics[0][3], "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000");
  EXPECT_EQ(topics[0][4], "<null>");
  auto samples = db.rows("SELECT sequence_number, payload FROM samples ORDER BY sequence_number");
  ASSERT_EQ(samples.size(), static_cast<std::size_t>(n)) << rec.log();
  std::map<std::size_t, int> padding;  // trailing bytes beyond what was written -> count
  for (std::uint32_t i = 1; i <= n; ++i) {
    const auto& got = samples[i - 1][1];
    const auto want = payload(i);
    EXPECT_EQ(samples[i - 1][0], std::to_string(i));
    ASSERT_GE(got.size(), want.size());
    ASSERT_LE(got.size(), want.size() + 3);
    EXPECT_EQ(std::vector<std::uint8_t>(got.begin(), got.begin() + static_cast<long>(want.size())), want) << i;
    for (std::size_t k = want.size(); k < got.size(); ++k) EXPECT_EQ(got[k], 0) << i;
    ++padding[got.size() - want.size()];
  }
  for (const auto& kv : padding) std::cout << "payloads with " << kv.first << " trailing padding byte(s): " << kv.second << "\n";
  auto writers = db.rows("SELECT vendor, qos, samples, gaps FROM writers");
  ASSERT_EQ(writers.size(), 1u);
  EXPECT_EQ(writers[0][0], "eProsima");
  EXPECT_EQ(writers[0][1], "RELIABLE, TRANSIENT_LOCAL");
  EXPECT_EQ(writers[0][2], std::to_string(n));
  EXPECT_EQ(writers[0][3], "0");
  auto gaps = db.rows("SELECT value FROM meta WHERE key = 'sequence_gaps.Thing'");
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0][0], "0");
}

TEST(Recorder, AfterSigkillTheFileIsIntactAndLossIsBoundedByTheFlushInterval) {
  const int domain = 172;
  const int flush_ms = 200;
  const std::string dir = make_temp_dir("recorder-kill");
  dds::Participant participant(dds_settings(domain), "test-publisher");
  RawWriter thing(participant, "Thing", "thirdparty::Thing", false, false, 100);
  write_file(dir + "/recorder.yaml", recorder_yaml(domain, "rec.db", flush_ms, "  allow: [{topic: Thing}]\n"));
  Process rec({kRecorder, "--config", dir + "/recorder.yaml"}, dir + "/recorder.log");
  ASSERT_TRUE(thing.wait_matched(10s)) << rec.log();
  std::this_thread::sleep_for(300ms);  // the reader matched on the recorder's side too

  // 1000 samples/s for 3 s, then SIGKILL while it keeps writing.
  std::vector<Clock::time_point> written;  // written[i - 1]: when sample i was written
  const auto start = Clock::now();
  Clock::time_point killed{};
  std::uint32_t i = 0;
  while (Clock::now() - start < 3500ms) {
    const auto due = start + std::chrono::microseconds(1000) * i;
    std::this_thread::sleep_until(due);
    ++i;
    ASSERT_TRUE(thing.write(payload(i)));
    written.push_back(Clock::now());
    if (killed == Clock::time_point{} && Clock::now() - start >= 3000ms) {
      rec.kill_hard();
      killed = Clock::now();
    }
  }
  ASSERT_NE(killed, Clock::time_point{});

  Db db(dir + "/rec.db");
  ASSERT_TRUE(db.ok);
  auto check = db.rows("PRAGMA integrity_check");
  ASSERT_EQ(check.size(), 1u);
  EXPECT_EQ(check[0][0], "ok");
  std::vector<bool> have(written.size() + 1, false);
  std::size_t recorded = 0;
  for (const auto& row : db.rows("SELECT sequence_number FROM samples")) {
    const auto seq = std::stoul(row[0]);
    if (seq < have.size()) have[seq] = true;
    ++recorded;
  }
  // Every sample written before kill - (flush interval + transit) must be there: a sample
  // reaches the recorder's batch after the DDS hop and the loop's take (measured: a sample
  // 200.4 ms before the kill was missing on a loaded 2-core machine), so 100 ms are allowed
  // for that on top of the 200 ms interval.
  const int transit_ms = 100;
  const auto bound = killed - std::chrono::milliseconds(flush_ms + transit_ms);
  std::size_t due = 0, missing = 0;
  double last_missing_ms = -1;
  for (std::size_t s = 1; s <= written.size(); ++s) {
    if (written[s - 1] >= bound) continue;
    ++due;
    if (!have[s]) {
      ++missing;
      last_missing_ms = std::chrono::duration<double, std::milli>(killed - written[s - 1]).count();
    }
  }
  std::size_t before_kill = 0;
  for (const auto& t : written) before_kill += t < killed ? 1 : 0;
  std::cout << "written before kill: " << before_kill << ", recorded: " << recorded
            << ", due (written before kill - " << flush_ms + transit_ms << " ms): " << due << ", missing of those: " << missing
            << "\n";
  EXPECT_GT(due, 2000u);
  EXPECT_EQ(missing, 0u) << "latest missing sample written " << last_missing_ms << " ms before the kill";
}

TEST(Recorder, UnopenableFileIsAClearErrorNotACrash) {
  const std::string dir = make_temp_dir("recorder-unopenable");
  const std::string file = "/proc/self/no-such-dir/rec.db";
  write_file(dir + "/recorder.yaml", recorder_yaml(173, file, 200, "  allow: [{topic: \"*\"}]\n"));
  Process rec({kRecorder, "--config", dir + "/recorder.yaml"}, dir + "/recorder.log");
  const auto rc = rec.wait(20s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 1) << rec.log();
  EXPECT_NE(rec.log().find("cannot open recording " + file), std::string::npos) << rec.log();
}

TEST(Recorder, FullDiskStopsWithExitCode1NamingTheFile) {
  const int domain = 174;
  const std::string dir = make_temp_dir("recorder-full");
  const std::string mnt = dir + "/tiny";
  std::filesystem::create_directories(mnt);
  if (geteuid() != 0 || ::mount("none", mnt.c_str(), "tmpfs", 0, "size=1M") != 0) {
    GTEST_SKIP() << "cannot mount a 1 MiB tmpfs here (needs root): full-disk test skipped";
  }
  struct Unmount {
    std::string path;
    ~Unmount() { ::umount2(path.c_str(), MNT_DETACH); }
  } unmount{mnt};
  dds::Participant participant(dds_settings(domain), "test-publisher");
  RawWriter thing(participant, "Thing", "thirdparty::Thing", false, false, 100);
  write_file(dir + "/recorder.yaml", recorder_yaml(domain, "tiny/rec.db", 50, "  allow: [{topic: Thing}]\n"));
  Process rec({kRecorder, "--config", dir + "/recorder.yaml"}, dir + "/recorder.log");
  ASSERT_TRUE(thing.wait_matched(10s)) << rec.log();
  std::vector<std::uint8_t> big(2000, 0x55);
  big[0] = 0;
  big[1] = 1;
  big[2] = big[3] = 0;
  const auto end = Clock::now() + 20s;
  while (rec.running() && Clock::now() < end) {
    for (int k = 0; k < 50; ++k) thing.write(big);
    std::this_thread::sleep_for(10ms);
  }
  const auto rc = rec.wait(10s);
  ASSERT_TRUE(rc.has_value()) << "the recorder did not stop on a full disk\n" << rec.log();
  EXPECT_EQ(*rc, 1) << rec.log();
  const std::string log = rec.log();
  EXPECT_NE(log.find("recording failed"), std::string::npos) << log;
  EXPECT_NE(log.find(mnt + "/rec.db"), std::string::npos) << log;
  EXPECT_NE(log.find("full"), std::string::npos) << log;
}

}  // namespace
}  // namespace shipauto::test
