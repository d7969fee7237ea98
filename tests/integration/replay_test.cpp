// shipauto replay, echo and the recorder together over real Fast DDS on this machine:
// record -> replay -> record again gives the same payloads in the same order; the replay
// keeps the recorded timing scaled by --rate; echo prints live samples.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "services/cli/recording_reader.hpp"
#include "services/recorder/storage.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"
#include "tests/support/recording_rows.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

const std::string kBin = SHIPAUTO_BINARY_DIR "/bin";
const std::string kConfig = SHIPAUTO_SOURCE_DIR "/config";

std::string config_on(const std::string& dir, const std::string& service, int domain, const std::string& db = "") {
  std::string text = read_file(kConfig + "/" + service + ".yaml");
  EXPECT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(domain))) << service;
  if (!db.empty()) {
    EXPECT_TRUE(replace_all(text, "file: ../demo-output/recording.db", "file: " + db));
  }
  const std::string path = dir + "/" + service + "-" + std::to_string(domain) + (db.empty() ? "" : "-" + db) + ".yaml";
  write_file(path, text);
  return path;
}

bool wait_for_log(Process& p, const std::string& text, std::chrono::milliseconds timeout = kStuck) {
  return eventually([&] { return p.log().find(text) != std::string::npos; }, timeout);
}

std::unique_ptr<Process> start_recorder(const std::string& dir, int domain, const std::string& db) {
  auto p = std::make_unique<Process>(
      std::vector<std::string>{kBin + "/shipauto-recorder", "--config", config_on(dir, "recorder", domain, db)},
      dir + "/" + db + ".log");
  EXPECT_TRUE(wait_for_log(*p, "topic(s) into")) << p->log();
  return p;
}

struct TopicSamples {
  std::vector<Bytes> payloads;
  std::vector<std::int64_t> reception_ns;
};

std::map<std::string, TopicSamples> samples_by_topic(const std::string& file) {
  cli::RecordingReader rec(file);
  std::map<std::int64_t, std::string> names;
  for (const auto& t : rec.topics()) names[t.id] = t.name;
  std::map<std::string, TopicSamples> out;
  rec.for_each_sample({}, [&](const cli::StoredSample& s) {
    auto& t = out[names.at(s.topic_id)];
    t.payloads.push_back(s.payload);
    t.reception_ns.push_back(s.reception_timestamp_ns);
    return true;
  });
  return out;
}

int run_replay(const std::vector<std::string>& args, const std::string& log, std::string* output = nullptr) {
  std::vector<std::string> argv{kBin + "/shipauto", "replay"};
  argv.insert(argv.end(), args.begin(), args.end());
  Process replay(argv, log);
  const auto rc = replay.wait(3 * kStuck);
  if (output) *output = replay.log();
  EXPECT_TRUE(rc.has_value()) << replay.log();
  EXPECT_EQ(rc.value_or(-1), 0) << replay.log();
  return rc.value_or(-1);
}

template <typename PubSubType>
Bytes serialize(const typename PubSubType::type& sample) {
  PubSubType type;
  auto s = const_cast<typename PubSubType::type*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(s)());
  EXPECT_TRUE(type.serialize(s, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

// Record the simulator live (recorder A), replay A into another domain recorded by B:
// both files hold the same payloads, byte for byte, in the same order, per topic.
TEST(Replay, RecordReplayRecordIsByteExact) {
  const std::string dir = make_temp_dir("replay-exact");
  {
    auto recorder = start_recorder(dir, 160, "a.db");
    Process simulator({kBin + "/shipauto-simulator", "--config", config_on(dir, "simulator", 160)},
                      dir + "/simulator.log");
    // Until A holds the four topics, with more than 20 wave samples.
    ASSERT_TRUE(eventually([&] {
      const auto n = committed_per_topic(dir + "/a.db");
      return n.size() >= 4 && n.count("WaveElevation") && n.at("WaveElevation") > 20;
    })) << recorder->log();
    ASSERT_EQ(simulator.terminate(kStuck), 0) << simulator.log();
    ASSERT_EQ(recorder->terminate(kStuck), 0) << recorder->log();
  }
  const auto a = samples_by_topic(dir + "/a.db");
  ASSERT_GE(a.size(), 4u);  // OwnShipState, WaveElevation, TargetTrack, ProgrammedTrack
  ASSERT_GT(a.at("WaveElevation").payloads.size(), 20u);

  auto recorder_b = start_recorder(dir, 161, "b.db");
  std::string output;
  run_replay({dir + "/a.db", "--domain", "161", "--rate", "max", "--wait", "5"}, dir + "/replay.log", &output);
  EXPECT_NE(output.find("replay: done"), std::string::npos) << output;
  EXPECT_EQ(output.find("no reader matched"), std::string::npos) << output;
  // B has committed every sample of A (the replay waited for B's acknowledgements).
  std::map<std::string, long> want;
  for (const auto& [topic, sa] : a) want[topic] = static_cast<long>(sa.payloads.size());
  EXPECT_TRUE(eventually([&] { return committed_per_topic(dir + "/b.db") == want; })) << recorder_b->log();
  ASSERT_EQ(recorder_b->terminate(kStuck), 0) << recorder_b->log();
  const auto b = samples_by_topic(dir + "/b.db");

  for (const auto& [topic, sa] : a) {
    ASSERT_EQ(b.count(topic), 1u) << topic << " not recorded after the replay";
    const auto& sb = b.at(topic);
    EXPECT_EQ(sb.payloads.size(), sa.payloads.size()) << topic;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < std::min(sa.payloads.size(), sb.payloads.size()); ++i) {
      if (sa.payloads[i] != sb.payloads[i]) ++differing;
    }
    EXPECT_EQ(differing, 0u) << topic;
    std::cout << "[byte-exact] " << topic << ": " << sa.payloads.size() << " recorded, " << sb.payloads.size()
              << " re-recorded, " << differing << " differing payload(s)" << std::endl;
  }
}

// A recording made here with the generated serializer, replayed at --rate 2: the gaps
// are halved, and the re-recorded payloads equal the originals up to the 0-3 trailing
// padding bytes RTPS adds to serialized data (docs/FASTDDS_NOTES.md).
TEST(Replay, TimingScalesWithRateAndPayloadsKeepTheirBytes) {
  const std::string dir = make_temp_dir("replay-timing");
  const std::string file = dir + "/generated.db";
  std::vector<Bytes> own_payloads, status_payloads;
  {
    recorder::Storage storage(recorder::StorageSettings{file});
    storage.set_meta("domain_id", "42");
    const auto own_id =
        storage.add_topic("OwnShipState", "shipauto::OwnShipState", true, "RELIABLE, VOLATILE, KEEP_LAST 1000", "");
    const auto status_id = storage.add_topic("StabilityStatus", "shipauto::StabilityStatus", true,
                                             "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000", "");
    const std::int64_t t0 = 1'700'000'000'000'000'000LL;
    for (int i = 0; i < 11; ++i) {
      OwnShipState s;
      s.vessel_id(i % 2 ? "own" : "own-2");  // two keys, two string lengths
      s.stamp_ns(t0 + i * 200'000'000LL);
      s.heel_deg(0.5 * i);
      recorder::RecordedSample r;
      r.topic_id = own_id;
      r.writer_guid = "generated";
      r.sequence_number = i + 1;
      r.source_timestamp_ns = r.reception_timestamp_ns = t0 + i * 200'000'000LL;  // every 200 ms
      r.payload = serialize<OwnShipStatePubSubType>(s);
      own_payloads.push_back(r.payload);
      storage.push(std::move(r));
    }
    for (int i = 0; i < 4; ++i) {
      StabilityStatus s;
      s.vessel_id("own");
      s.reference_heel_deg(std::vector<double>(static_cast<std::size_t>(i), 1.5));
      s.reason(std::string(static_cast<std::size_t>(i + 1), 'x'));  // lengths 1..4: every padding
      s.level(STABILITY_CAUTION);
      recorder::RecordedSample r;
      r.topic_id = status_id;
      r.writer_guid = "generated";
      r.sequence_number = i + 1;
      r.reception_timestamp_ns = t0 + 50'000'000LL + i * 500'000'000LL;
      r.payload = serialize<StabilityStatusPubSubType>(s);
      status_payloads.push_back(r.payload);
      storage.push(std::move(r));
    }
    storage.close();
  }

  auto recorder = start_recorder(dir, 162, "b.db");
  const auto start = std::chrono::steady_clock::now();
  std::string output;
  run_replay({file, "--domain", "162", "--rate", "2", "--wait", "5"}, dir + "/replay.log", &output);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::map<std::string, long> want{{"OwnShipState", static_cast<long>(own_payloads.size())},
                                         {"StabilityStatus", static_cast<long>(status_payloads.size())}};
  EXPECT_TRUE(eventually([&] { return committed_per_topic(dir + "/b.db") == want; })) << recorder->log();
  ASSERT_EQ(recorder->terminate(kStuck), 0) << recorder->log();
  // The pacing: 2 s of recording at twice the speed cannot take less than 1 s, and no sample
  // is written before its due time. How late the writes were depends on the machine: printed.
  EXPECT_GT(took, 1.0);
  const auto timing = output.find("replay: timing: written ");
  ASSERT_NE(timing, std::string::npos) << output;
  const std::string line = output.substr(timing, output.find('\n', timing) - timing);
  std::cout << line << "\n";
  EXPECT_NE(line.find(", 0 early"), std::string::npos) << line;

  const auto b = samples_by_topic(dir + "/b.db");
  ASSERT_EQ(b.count("OwnShipState"), 1u);
  const auto& own = b.at("OwnShipState");
  ASSERT_EQ(own.payloads.size(), own_payloads.size());
  for (std::size_t i = 1; i < own.reception_ns.size(); ++i) {
    EXPECT_GE(own.reception_ns[i], own.reception_ns[i - 1]) << "in the recorded order";
  }
  std::cout << "OwnShipState received over " << (own.reception_ns.back() - own.reception_ns.front()) * 1e-6
            << " ms (recorded: 2000 ms, at x2: 1000 ms)\n";
  const auto& st = b.at("StabilityStatus");
  ASSERT_EQ(st.payloads.size(), status_payloads.size());

  auto compare = [](const std::string& topic, const std::vector<Bytes>& sent, const std::vector<Bytes>& got) {
    std::size_t exact = 0, padded = 0;
    for (std::size_t i = 0; i < sent.size(); ++i) {
      const auto& s = sent[i];
      const auto& g = got[i];
      ASSERT_GE(g.size(), s.size()) << topic << " " << i;
      ASSERT_LE(g.size() - s.size(), 3u) << topic << " " << i;
      EXPECT_TRUE(std::equal(s.begin(), s.end(), g.begin())) << topic << " " << i;
      for (std::size_t k = s.size(); k < g.size(); ++k) EXPECT_EQ(g[k], 0) << topic << " " << i;
      (g.size() == s.size() ? exact : padded)++;
      std::cout << "[padding] " << topic << " #" << i << ": serialized " << s.size() << " B, re-recorded " << g.size()
                << " B" << std::endl;
    }
    std::cout << "[padding] " << topic << ": " << exact << " identical, " << padded
              << " with trailing zero padding only" << std::endl;
  };
  compare("OwnShipState", own_payloads, own.payloads);
  compare("StabilityStatus", status_payloads, st.payloads);
}

TEST(Replay, LoopStopsOnSigterm) {
  const std::string dir = make_temp_dir("replay-loop");
  const std::string file = dir + "/loop.db";
  {
    recorder::Storage storage(recorder::StorageSettings{file});
    const auto id =
        storage.add_topic("OwnShipState", "shipauto::OwnShipState", true, "RELIABLE, VOLATILE, KEEP_LAST 1", "");
    for (int i = 0; i < 3; ++i) {
      OwnShipState s;
      s.vessel_id("own");
      recorder::RecordedSample r;
      r.topic_id = id;
      r.writer_guid = "generated";
      r.reception_timestamp_ns = i * 100'000'000LL;
      r.payload = serialize<OwnShipStatePubSubType>(s);
      storage.push(std::move(r));
    }
    storage.close();
  }
  Process replay({kBin + "/shipauto", "replay", file, "--loop", "--domain", "164", "--wait", "0", "--progress", "0.5"},
                 dir + "/replay.log");
  // Running its second pass or later (the progress line of a later pass), then SIGTERM.
  const std::regex later_pass(R"(, pass ([2-9]|[1-9][0-9]+))");
  ASSERT_TRUE(eventually([&] { return std::regex_search(replay.log(), later_pass); })) << replay.log();
  ASSERT_TRUE(replay.running()) << replay.log();
  std::chrono::milliseconds took{};
  EXPECT_EQ(replay.terminate(kStuck, &took), 0) << replay.log();
  std::cout << "replay --loop stopped " << took.count() << " ms after SIGTERM\n";
  EXPECT_NE(replay.log().find("replay: stopped by SIGTERM"), std::string::npos) << replay.log();
}

TEST(Echo, LiveCountAgainstTheSimulator) {
  const std::string dir = make_temp_dir("echo-live");
  Process simulator({kBin + "/shipauto-simulator", "--config", config_on(dir, "simulator", 163)},
                    dir + "/simulator.log");
  Process echo({kBin + "/shipauto", "echo", "OwnShipState", "--domain", "163", "--json", "--count", "3"},
               dir + "/echo.log");
  EXPECT_EQ(echo.wait(kStuck), 0) << echo.log();
  Process text({kBin + "/shipauto", "echo", "ProgrammedTrack", "--domain", "163", "--count", "1"}, dir + "/text.log");
  EXPECT_EQ(text.wait(kStuck), 0) << text.log();
  EXPECT_EQ(simulator.terminate(60s), 0) << simulator.log();

  int objects = 0;
  std::istringstream in(echo.log());
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("_topic"), "OwnShipState");
    EXPECT_EQ(j.at("vessel_id"), "own");
    EXPECT_TRUE(j.at("heel_deg").is_number());
    ++objects;
  }
  EXPECT_EQ(objects, 3) << echo.log();
  EXPECT_NE(text.log().find("ProgrammedTrack vessel_id=\"own\" stamp_ns="), std::string::npos) << text.log();

  Process unknown({kBin + "/shipauto", "echo", "NotOurs", "--domain", "163", "--count", "1"}, dir + "/unknown.log");
  EXPECT_EQ(unknown.wait(60s), 2);
  EXPECT_NE(unknown.log().find("not a shipauto type"), std::string::npos) << unknown.log();
}

}  // namespace
}  // namespace shipauto::test
