// echo --from, export --csv and the replay's argument checks against a recording built
// here with the recorder's Storage from payloads serialized by the generated types.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "services/cli/echo.hpp"
#include "services/cli/export_csv.hpp"
#include "services/cli/recording_reader.hpp"
#include "services/cli/replay.hpp"
#include "services/cli/sample_fields.hpp"
#include "services/recorder/storage.hpp"
#include "services/stability_monitor/level_idl.hpp"
#include "services/wave_estimator/status_idl.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/ProgrammedTrackPubSubTypes.h"
#include "shipauto_idl/ReturnPlanPubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "shipauto_idl/WaveElevationPubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"

namespace shipauto::cli {
namespace {

template <typename PubSubType>
std::vector<std::uint8_t> serialize(const typename PubSubType::type& sample) {
  PubSubType type;
  auto s = const_cast<typename PubSubType::type*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(s)());
  EXPECT_TRUE(type.serialize(s, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::path(SHIPAUTO_BINARY_DIR) / "testing" / "recording_tools" /
                   (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

OwnShipState own(int i) {
  OwnShipState s;
  s.vessel_id("own");
  s.stamp_ns(1'000'000'000LL * i + 123);
  s.x_m(0.1 * i);
  s.y_m(-1.0 / 3.0);
  s.course_deg(30);
  s.heading_deg(31.25);
  s.speed_mps(7.5);
  s.rate_of_turn_dps(-0.01);
  s.heel_deg(15.000000000000002);
  s.draft_m(4);
  return s;
}

StabilityStatus status() {
  StabilityStatus s;
  s.vessel_id("own");
  s.stamp_ns(42);
  s.source_stamp_ns(41);
  s.heel_deg(12.5);
  s.restoring_moment_Nm(1.2345678901234567e7);
  s.restoring_moment_min_Nm(9.87e6);
  s.restoring_moment_calm_Nm(1.3e7);
  s.reduction_pct(24.1);
  s.reference_heel_deg({0, 10, 20});
  s.reference_moment_min_Nm({0, 5e6, 1e-300});
  s.reference_reduction_pct({});
  s.level(STABILITY_WARNING);
  s.inputs_fresh(true);
  s.reason("heel 12.5 deg, \"reduction\" 24 %, see table");
  return s;
}

WaveEstimate estimate() {
  WaveEstimate s;
  s.vessel_id("own");
  s.stamp_ns(7);
  s.amplitude_m(3);
  s.wavelength_m(150);
  s.encounter_frequency_radps(-0.25);
  s.quality(0.9);
  s.status(WAVE_AMBIGUOUS);
  s.reason("two candidates");
  return s;
}

ReturnPlan plan() {
  ReturnPlan s;
  s.vessel_id("own");
  s.stamp_ns(9);
  s.trajectory_type(2);
  s.return_course_deg(-12.5);
  s.admissible(true);
  s.iterations(17);
  s.situation("G7");
  s.paired_maneuver("");
  s.reason("line1\nline2");
  return s;
}

struct Recording {
  std::string dir;
  std::string file;
  std::vector<OwnShipState> own_samples;
};

Recording make_recording(const std::string& name) {
  Recording r;
  r.dir = temp_dir(name);
  r.file = r.dir + "/recording.db";
  recorder::Storage storage(recorder::StorageSettings{r.file});
  storage.set_meta("domain_id", "77");
  const auto own_id =
      storage.add_topic("OwnShipState", "shipauto::OwnShipState", true, "RELIABLE, VOLATILE, KEEP_LAST 1000", "");
  const auto status_id = storage.add_topic("StabilityStatus", "shipauto::StabilityStatus", true,
                                           "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000", "");
  const auto wave_id = storage.add_topic("WaveEstimate", "shipauto::WaveEstimate", true,
                                         "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000", "");
  const auto plan_id =
      storage.add_topic("ReturnPlan", "shipauto::ReturnPlan", true, "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000", "");
  const auto foo_id = storage.add_topic("Foo", "other::Foo", false, "BEST_EFFORT, VOLATILE, KEEP_LAST 10", "");
  auto push = [&](std::int64_t topic, std::int64_t seq, std::int64_t t_ns, std::vector<std::uint8_t> payload) {
    recorder::RecordedSample s;
    s.topic_id = topic;
    s.writer_guid = "01.0f.00.00.00.00.00.01.00.00.00.00|0.0.1.3";
    s.sequence_number = seq;
    s.source_timestamp_ns = t_ns - 1000;
    s.reception_timestamp_ns = t_ns;
    s.instance_handle = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    s.payload = std::move(payload);
    storage.push(std::move(s));
  };
  for (int i = 0; i < 5; ++i) {
    r.own_samples.push_back(own(i));
    push(own_id, i + 1, 1'000'000'000LL + i * 100'000'000LL, serialize<OwnShipStatePubSubType>(own(i)));
  }
  push(status_id, 1, 1'050'000'000LL, serialize<StabilityStatusPubSubType>(status()));
  push(wave_id, 1, 1'060'000'000LL, serialize<WaveEstimatePubSubType>(estimate()));
  push(plan_id, 1, 1'070'000'000LL, serialize<ReturnPlanPubSubType>(plan()));
  push(foo_id, 1, 1'080'000'000LL, {0x00, 0x01, 0x00, 0x00, 0xde, 0xad, 0xbe, 0xef});
  storage.close();
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// RFC 4180 records (quoted cells may hold commas, quotes and line breaks).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      rows.back().push_back(cell);
      cell.clear();
      rows.emplace_back();
    } else {
      cell += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SampleFields, DecodesEveryTypeWithItsFieldNames) {
  const std::vector<std::pair<std::string, std::vector<std::uint8_t>>> payloads{
      {"shipauto::OwnShipState", serialize<OwnShipStatePubSubType>(own(3))},
      {"shipauto::ProgrammedTrack", serialize<ProgrammedTrackPubSubType>(ProgrammedTrack())},
      {"shipauto::ReturnPlan", serialize<ReturnPlanPubSubType>(plan())},
      {"shipauto::StabilityStatus", serialize<StabilityStatusPubSubType>(status())},
      {"shipauto::TargetTrack", serialize<TargetTrackPubSubType>(TargetTrack())},
      {"shipauto::WaveElevation", serialize<WaveElevationPubSubType>(WaveElevation())},
      {"shipauto::WaveEstimate", serialize<WaveEstimatePubSubType>(estimate())},
  };
  for (const auto& [type, bytes] : payloads) {
    ASSERT_TRUE(is_shipauto_type(type)) << type;
    auto fields = decode_payload(type, bytes);
    ASSERT_TRUE(fields) << type << ": " << fields.error();
    std::vector<std::string> names;
    for (const auto& f : fields.value()) names.push_back(f.name);
    EXPECT_EQ(names, field_names(type)) << type;
    EXPECT_FALSE(names.empty());
  }
  EXPECT_FALSE(is_shipauto_type("other::Foo"));
  EXPECT_FALSE(decode_payload("other::Foo", {0, 1, 0, 0}));
  EXPECT_FALSE(decode_payload("shipauto::OwnShipState", {0, 1}));
  EXPECT_EQ(default_type_of_topic("StabilityStatus"), "shipauto::StabilityStatus");
  EXPECT_EQ(default_type_of_topic("Foo"), "");
}

TEST(SampleFields, EnumsUseTheOneNameTableOfEach) {
  // echo and export print the names the monitor logs and watch prints: the core's to_string
  // through the one IDL mapping of each enum; a value outside the enum as its number.
  for (const stability::Level level : stability::kAllLevels) {
    const shipauto::StabilityLevel idl = stability_monitor::to_idl(level);
    EXPECT_EQ(stability_monitor::from_idl(idl), level);
    EXPECT_EQ(stability_monitor::level_name(idl), stability::to_string(level));
  }
  EXPECT_EQ(stability_monitor::level_name(STABILITY_NORMAL), "NORMAL");
  EXPECT_EQ(stability_monitor::level_name(STABILITY_ALARM), "ALARM");
  EXPECT_EQ(stability_monitor::level_name(static_cast<shipauto::StabilityLevel>(7)), "7");
  EXPECT_FALSE(stability_monitor::from_idl(static_cast<shipauto::StabilityLevel>(7)).has_value());

  for (const WaveEstimateStatus st : {WAVE_INITIALIZING, WAVE_TRACKING, WAVE_AMBIGUOUS, WAVE_LOST}) {
    const auto core = wave_estimator::from_idl(st);
    ASSERT_TRUE(core.has_value());
    EXPECT_EQ(wave_estimator::to_idl(*core), st);
    EXPECT_EQ(wave_estimator::status_name(st), wave::to_string(*core));
  }
  EXPECT_EQ(wave_estimator::status_name(WAVE_TRACKING), "TRACKING");
  EXPECT_EQ(wave_estimator::status_name(static_cast<shipauto::WaveEstimateStatus>(9)), "9");

  // The level field of a decoded StabilityStatus, in every output form.
  StabilityStatus s;
  s.level(STABILITY_CAUTION);
  const auto fields = decode_payload("shipauto::StabilityStatus", serialize<StabilityStatusPubSubType>(s));
  ASSERT_TRUE(fields.ok());
  EXPECT_EQ(fields_to_json("StabilityStatus", fields.value()).at("level"), "CAUTION");
  EXPECT_NE(fields_to_text("StabilityStatus", fields.value()).find(" level=\"CAUTION\" "), std::string::npos);
}

TEST(EchoFrom, JsonLinesHoldEveryFieldExactly) {
  const auto r = make_recording("echo-json");
  std::ostringstream out, err;
  EchoOptions o;
  o.topic = "OwnShipState";
  o.from_file = r.file;
  o.json = true;
  ASSERT_EQ(echo_command(o, out, err), 0) << err.str();
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), r.own_samples.size());
  for (std::size_t i = 0; i < l.size(); ++i) {
    const auto j = nlohmann::json::parse(l[i]);
    const auto& s = r.own_samples[i];
    EXPECT_EQ(j.at("_topic"), "OwnShipState");
    EXPECT_EQ(j.at("vessel_id"), s.vessel_id());
    EXPECT_EQ(j.at("stamp_ns").get<std::int64_t>(), s.stamp_ns());
    EXPECT_EQ(j.at("x_m").get<double>(), s.x_m());
    EXPECT_EQ(j.at("y_m").get<double>(), s.y_m());
    EXPECT_EQ(j.at("heading_deg").get<double>(), s.heading_deg());
    EXPECT_EQ(j.at("rate_of_turn_dps").get<double>(), s.rate_of_turn_dps());
    EXPECT_EQ(j.at("heel_deg").get<double>(), s.heel_deg());
    EXPECT_EQ(j.at("draft_m").get<double>(), s.draft_m());
    EXPECT_EQ(j.size(), 11u);  // 10 fields + _topic
  }

  std::ostringstream out2;
  o.topic = "StabilityStatus";
  ASSERT_EQ(echo_command(o, out2, err), 0) << err.str();
  const auto j = nlohmann::json::parse(lines(out2.str()).at(0));
  const auto s = status();
  EXPECT_EQ(j.at("level"), "WARNING");  // the names watch prints
  EXPECT_EQ(j.at("inputs_fresh"), true);
  EXPECT_EQ(j.at("reason"), s.reason());
  EXPECT_EQ(j.at("restoring_moment_Nm").get<double>(), s.restoring_moment_Nm());
  EXPECT_EQ(j.at("reference_heel_deg").get<std::vector<double>>(), s.reference_heel_deg());
  EXPECT_EQ(j.at("reference_moment_min_Nm").get<std::vector<double>>(), s.reference_moment_min_Nm());
  EXPECT_TRUE(j.at("reference_reduction_pct").is_array());
  EXPECT_TRUE(j.at("reference_reduction_pct").empty());

  std::ostringstream out3;
  o.topic = "WaveEstimate";
  ASSERT_EQ(echo_command(o, out3, err), 0) << err.str();
  EXPECT_EQ(nlohmann::json::parse(lines(out3.str()).at(0)).at("status"), "AMBIGUOUS");
}

TEST(EchoFrom, TextCountUnknownTypeAndErrors) {
  const auto r = make_recording("echo-text");
  EchoOptions o;
  o.topic = "OwnShipState";
  o.from_file = r.file;
  o.count = 2;
  std::ostringstream out, err;
  ASSERT_EQ(echo_command(o, out, err), 0) << err.str();
  const auto l = lines(out.str());
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].rfind("OwnShipState vessel_id=\"own\" stamp_ns=123 x_m=0 ", 0), 0u) << l[0];
  EXPECT_NE(l[1].find("x_m=0.1 "), std::string::npos) << l[1];

  // A type we do not know: the payload as hex with its metadata.
  std::ostringstream hex, hex_json;
  o.topic = "Foo";
  o.count = 0;
  ASSERT_EQ(echo_command(o, hex, err), 0);
  EXPECT_NE(hex.str().find("other::Foo"), std::string::npos) << hex.str();
  EXPECT_NE(hex.str().find("00010000deadbeef"), std::string::npos) << hex.str();
  o.json = true;
  ASSERT_EQ(echo_command(o, hex_json, err), 0);
  const auto j = nlohmann::json::parse(lines(hex_json.str()).at(0));
  EXPECT_EQ(j.at("_payload_hex"), "00010000deadbeef");
  EXPECT_EQ(j.at("_sequence_number"), 1);
  EXPECT_EQ(j.at("_reception_timestamp_ns"), 1'080'000'000LL);

  std::ostringstream none, none_err;
  o.topic = "NoSuchTopic";
  EXPECT_EQ(echo_command(o, none, none_err), 2);
  EXPECT_NE(none_err.str().find("NoSuchTopic"), std::string::npos);
  o.from_file = r.dir + "/missing.db";
  EXPECT_EQ(echo_command(o, none, none_err), 2);

  // Live: only our types.
  EchoOptions live;
  live.topic = "Foo";
  std::ostringstream live_err;
  EXPECT_EQ(echo_command(live, none, live_err), 2);
  EXPECT_NE(live_err.str().find("not a shipauto type"), std::string::npos) << live_err.str();
}

TEST(ExportCsv, OneFilePerTopicOfOurTypes) {
  const auto r = make_recording("export");
  const auto dir = r.dir + "/csv";
  std::ostringstream out, err;
  ASSERT_EQ(export_csv_command(r.file, dir, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("skipped Foo: other::Foo is not a shipauto type"), std::string::npos) << out.str();
  EXPECT_FALSE(std::filesystem::exists(dir + "/Foo.csv"));

  const auto own_rows = parse_csv(read(dir + "/OwnShipState.csv"));
  ASSERT_EQ(own_rows.size(), 1 + r.own_samples.size());
  std::vector<std::string> header{"reception_timestamp_ns", "source_timestamp_ns", "writer_guid", "sequence_number"};
  for (const auto& n : field_names("shipauto::OwnShipState")) header.push_back(n);
  EXPECT_EQ(own_rows[0], header);
  for (std::size_t i = 0; i < r.own_samples.size(); ++i) {
    const auto& row = own_rows[i + 1];
    ASSERT_EQ(row.size(), header.size());
    EXPECT_EQ(std::stoll(row[0]), 1'000'000'000LL + static_cast<long long>(i) * 100'000'000LL);
    EXPECT_EQ(std::stoll(row[1]), 1'000'000'000LL + static_cast<long long>(i) * 100'000'000LL - 1000);
    EXPECT_EQ(row[2], "01.0f.00.00.00.00.00.01.00.00.00.00|0.0.1.3");
    EXPECT_EQ(std::stoll(row[3]), static_cast<long long>(i) + 1);
    EXPECT_EQ(row[4], "own");
    EXPECT_EQ(std::stoll(row[5]), r.own_samples[i].stamp_ns());
    EXPECT_EQ(std::stod(row[6]), r.own_samples[i].x_m());
    EXPECT_EQ(std::stod(row[7]), r.own_samples[i].y_m());
    EXPECT_EQ(std::stod(row[12]), r.own_samples[i].heel_deg());
  }

  const auto st = parse_csv(read(dir + "/StabilityStatus.csv"));
  ASSERT_EQ(st.size(), 2u);
  ASSERT_EQ(st[1].size(), 4 + field_names("shipauto::StabilityStatus").size());
  EXPECT_EQ(st[1][4 + 8], "0;10;20");
  EXPECT_EQ(st[1][4 + 9], "0;5000000;1e-300");
  EXPECT_EQ(st[1][4 + 10], "");
  EXPECT_EQ(st[1][4 + 11], "WARNING");
  EXPECT_EQ(st[1][4 + 12], "1");
  EXPECT_EQ(st[1][4 + 13], status().reason());  // quoted: commas and quotes survive
  EXPECT_EQ(std::stod(st[1][4 + 4]), status().restoring_moment_Nm());

  const auto pl = parse_csv(read(dir + "/ReturnPlan.csv"));
  ASSERT_EQ(pl.size(), 2u);
  EXPECT_EQ(pl[1].back(), "line1\nline2");
  EXPECT_EQ(parse_csv(read(dir + "/WaveEstimate.csv")).at(1).at(4 + 12), "AMBIGUOUS");

  std::ostringstream bad;
  EXPECT_EQ(export_csv_command(r.dir + "/missing.db", dir, out, bad), 2);
  // Not a recording: any other SQLite or text file.
  std::ofstream(r.dir + "/text.db") << "not sqlite";
  EXPECT_EQ(export_csv_command(r.dir + "/text.db", dir, out, bad), 2);
}

TEST(Replay, ArgumentsAndFileAreCheckedBeforeAnythingStarts) {
  const auto r = make_recording("replay-args");
  std::ostringstream out, err;
  ReplayOptions o;
  o.file = r.dir + "/missing.db";
  EXPECT_EQ(replay_command(o, out, err), 2);
  o.file = r.file;
  o.rate = "fast";
  EXPECT_EQ(replay_command(o, out, err), 2);
  o.rate = "-1";
  EXPECT_EQ(replay_command(o, out, err), 2);
  o.rate = "max";
  o.topics = "OwnShipState, Nope,Other";
  std::ostringstream names;
  EXPECT_EQ(replay_command(o, out, names), 2);
  EXPECT_NE(names.str().find("Nope, Other"), std::string::npos) << names.str();
}

TEST(Replay, RateAndQosParsing) {
  EXPECT_EQ(parse_rate("max"), 0.0);
  EXPECT_EQ(parse_rate("0"), 0.0);
  EXPECT_EQ(parse_rate("2"), 2.0);
  EXPECT_EQ(parse_rate("0.5"), 0.5);
  EXPECT_FALSE(parse_rate(""));
  EXPECT_FALSE(parse_rate("2x"));
  EXPECT_FALSE(parse_rate("-0.1"));
  EXPECT_EQ(split_topic_list(" A, B ,,C"), (std::vector<std::string>{"A", "B", "C"}));

  auto q = parse_recorded_qos("RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1000, deadline 200 ms, liveliness lease 1500 ms");
  EXPECT_TRUE(q.reliable);
  EXPECT_TRUE(q.transient_local);
  EXPECT_EQ(q.depth, 1000);
  EXPECT_EQ(q.deadline_ms, 200);
  EXPECT_EQ(q.liveliness_lease_ms, 1500);
  q = parse_recorded_qos("BEST_EFFORT, VOLATILE, KEEP_LAST 5");
  EXPECT_FALSE(q.reliable);
  EXPECT_FALSE(q.transient_local);
  EXPECT_EQ(q.depth, 5);
  q = parse_recorded_qos("");
  EXPECT_TRUE(q.reliable);
  EXPECT_FALSE(q.transient_local);
}

TEST(RecordingReader, TopicsMetaAndOrder) {
  const auto r = make_recording("reader");
  RecordingReader rec(r.file);
  EXPECT_EQ(rec.domain_id(), 77);
  ASSERT_EQ(rec.topics().size(), 5u);
  EXPECT_EQ(rec.topics()[0].name, "Foo");
  EXPECT_FALSE(rec.topics()[0].keyed);
  EXPECT_EQ(rec.count_samples({}), 9);
  std::int64_t last = 0;
  int n = 0;
  rec.for_each_sample({}, [&](const StoredSample& s) {
    EXPECT_GE(s.reception_timestamp_ns, last);
    last = s.reception_timestamp_ns;
    EXPECT_EQ(s.instance_handle.size(), 16u);
    return ++n < 3;
  });
  EXPECT_EQ(n, 3);
}

}  // namespace
}  // namespace shipauto::cli
