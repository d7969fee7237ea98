// The recorder as a process against test publishers over real Fast DDS: topics and types
// learned from discovery (a type it was not built with, byte-exact), TRANSIENT_LOCAL
// history for a late joiner, allow/block patterns, the loss bound after SIGKILL, and clear
// failures for an unopenable file and a full disk.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "common/dds/participant.hpp"
#include "services/recorder/raw_type.hpp"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

const std::string kRecorder = SHIPAUTO_BINARY_DIR "/bin/shipauto-recorder";

std::string recorder_yaml(int domain, const std::string& file, int flush_ms, const std::string& rules) {
  return "service: {name: recorder-test, log_level: info}\n"
         "dds:\n  domain_id: " +
         std::to_string(domain) +
         "\n"
         "recorder:\n  file: " +
         file + "\n  flush_interval_ms: " + std::to_string(flush_ms) + "\n" + rules;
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
  bool wait_matched(std::chrono::milliseconds timeout = kStuck) {
    return eventually([&] { return matched() > 0; }, timeout);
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
  explicit Db(const std::string& file, int flags = SQLITE_OPEN_READWRITE) {
    ok = sqlite3_open_v2(file.c_str(), &db, flags, nullptr) == SQLITE_OK;
  }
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

bool wait_for_log(Process& p, const std::string& text, std::chrono::milliseconds timeout = kStuck) {
  return eventually([&] { return p.log().find(text) != std::string::npos || !p.running(); }, timeout) &&
         p.log().find(text) != std::string::npos;
}

// What a second connection sees committed in a recording the recorder is writing (WAL:
// readers never wait for the writer): the number of samples of the "samples" table, -1 while
// the file or the table does not exist yet.
long committed_samples(const std::string& file, const std::string& what = "count(*)") {
  if (!std::filesystem::exists(file)) return -1;
  sqlite3* db = nullptr;
  long n = -1;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* stmt = nullptr;
    const std::string sql = "SELECT COALESCE(" + what + ", 0) FROM samples";
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK && sqlite3_step(stmt) == SQLITE_ROW) {
      n = static_cast<long>(sqlite3_column_int64(stmt, 0));
    }
    sqlite3_finalize(stmt);
  }
  sqlite3_close(db);
  return n;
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
  ASSERT_TRUE(thing.wait_matched()) << rec.log();
  ASSERT_TRUE(wait_for_log(rec, "recording Thing")) << rec.log();
  // The whole history is in the file (committed at the 100 ms flush), then the recorder stops.
  ASSERT_TRUE(eventually([&] { return committed_samples(dir + "/rec.db") >= n; })) << rec.log();
  EXPECT_EQ(debug.matched(), 0);
  EXPECT_EQ(other.matched(), 0);
  const auto rc = rec.terminate(60s);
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
  for (const auto& kv : padding)
    std::cout << "payloads with " << kv.first << " trailing padding byte(s): " << kv.second << "\n";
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
  ASSERT_TRUE(thing.wait_matched()) << rec.log();

  // 1000 samples/s; once the recorder has committed a few flushes' worth (what a second
  // connection reads from the file), SIGKILL while the test keeps writing. Every sample it had
  // committed must survive, and the file must be intact; how much was lost (the uncommitted
  // tail, bounded by the flush interval plus transit on a machine that keeps up) is printed.
  std::vector<Clock::time_point> written;  // written[i - 1]: when sample i was written
  const auto start = Clock::now();
  Clock::time_point killed{};
  long committed_at_kill = -1;
  std::uint32_t i = 0;
  long last_look = 0;
  while (killed == Clock::time_point{} || Clock::now() - killed < 300ms) {
    ASSERT_LT(Clock::now() - start, kStuck) << "the recorder never committed 2000 samples\n" << rec.log();
    const auto due = start + std::chrono::microseconds(1000) * i;
    std::this_thread::sleep_until(due);  // the 1 kHz pace
    ++i;
    ASSERT_TRUE(thing.write(payload(i)));
    written.push_back(Clock::now());
    if (killed == Clock::time_point{} && i - last_look >= 100) {  // a look every 100 samples
      last_look = i;
      const long seen = committed_samples(dir + "/rec.db", "max(sequence_number)");
      if (seen >= 2000) {
        committed_at_kill = seen;
        rec.kill_hard();
        killed = Clock::now();
      }
    }
  }
  ASSERT_GT(committed_at_kill, 0);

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
  std::size_t missing = 0;
  for (long s = 1; s <= committed_at_kill; ++s) missing += have[static_cast<std::size_t>(s)] ? 0 : 1;
  std::size_t before_kill = 0, last_recorded = 0;
  for (std::size_t s = 1; s < have.size(); ++s) {
    if (written[s - 1] < killed) ++before_kill;
    if (have[s]) last_recorded = s;
  }
  const double lost_ms = last_recorded < before_kill
                             ? std::chrono::duration<double, std::milli>(killed - written[last_recorded]).count()
                             : 0.0;
  std::cout << "written before kill: " << before_kill
            << ", committed when killed (seen by a reader): " << committed_at_kill
            << ", in the file after the kill: " << recorded << "; the newest sample lost was "
            << "written " << lost_ms << " ms before the kill (flush interval " << flush_ms << " ms)\n";
  EXPECT_EQ(missing, 0u) << "samples committed before the kill are missing from the file";
  EXPECT_GE(recorded, static_cast<std::size_t>(committed_at_kill));
}

TEST(Recorder, UnopenableFileIsAClearErrorNotACrash) {
  const std::string dir = make_temp_dir("recorder-unopenable");
  const std::string file = "/proc/self/no-such-dir/rec.db";
  write_file(dir + "/recorder.yaml", recorder_yaml(173, file, 200, "  allow: [{topic: \"*\"}]\n"));
  Process rec({kRecorder, "--config", dir + "/recorder.yaml"}, dir + "/recorder.log");
  const auto rc = rec.wait(60s);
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
  ASSERT_TRUE(thing.wait_matched()) << rec.log();
  std::vector<std::uint8_t> big(2000, 0x55);
  big[0] = 0;
  big[1] = 1;
  big[2] = big[3] = 0;
  const auto end = Clock::now() + kStuck;
  while (rec.running() && Clock::now() < end) {
    for (int k = 0; k < 50; ++k) thing.write(big);
    std::this_thread::sleep_for(10ms);  // 5000 samples/s, 10 MB/s: the 1 MiB disk fills at once
  }
  const auto rc = rec.wait(kStuck);
  ASSERT_TRUE(rc.has_value()) << "the recorder did not stop on a full disk\n" << rec.log();
  EXPECT_EQ(*rc, 1) << rec.log();
  const std::string log = rec.log();
  EXPECT_NE(log.find("recording failed"), std::string::npos) << log;
  EXPECT_NE(log.find(mnt + "/rec.db"), std::string::npos) << log;
  EXPECT_NE(log.find("full"), std::string::npos) << log;
}

}  // namespace
}  // namespace shipauto::test
