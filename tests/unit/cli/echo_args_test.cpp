// `shipauto echo`'s arguments: one positional is a live topic, two are FILE TOPIC (the
// recording first, as record-info/export/replay take it), --from FILE stays the older form;
// each wrong combination fails with a message naming the problem. Against a recording built
// here with the recorder's Storage.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "services/cli/echo.hpp"
#include "services/recorder/storage.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"

namespace shipauto::cli {
namespace {

struct Files {
  std::string dir;
  std::string recording;  // one OwnShipState sample
  std::string not_a_recording;
};

Files make_files(const std::string& name) {
  Files f;
  const auto dir =
      std::filesystem::path(SHIPAUTO_BINARY_DIR) / "testing" / "echo_args" / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  f.dir = dir.string();
  f.recording = f.dir + "/recording.db";
  f.not_a_recording = f.dir + "/notes.txt";
  std::ofstream(f.not_a_recording) << "not a database\n";

  OwnShipState own;
  own.vessel_id("own");
  own.stamp_ns(123);
  own.x_m(1.5);
  OwnShipStatePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&own)());
  EXPECT_TRUE(type.serialize(&own, &payload));

  recorder::Storage storage(recorder::StorageSettings{f.recording});
  const auto id =
      storage.add_topic("OwnShipState", "shipauto::OwnShipState", true, "RELIABLE, VOLATILE, KEEP_LAST 5", "");
  recorder::RecordedSample s;
  s.topic_id = id;
  s.writer_guid = "01.0f.00.00.00.00.00.01.00.00.00.00|0.0.1.3";
  s.sequence_number = 1;
  s.source_timestamp_ns = 1000;
  s.reception_timestamp_ns = 2000;
  s.instance_handle = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  s.payload.assign(payload.data, payload.data + payload.length);
  storage.push(std::move(s));
  storage.close();
  return f;
}

// Parses `shipauto echo ARGS...` as main does; the error text of a parse failure, "" if none.
std::string parse(const std::vector<std::string>& args, Action& action) {
  CLI::App app{"test", "shipauto"};
  add_echo_command(app, action);
  std::vector<std::string> argv{"shipauto", "echo"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> pointers;
  for (auto& a : argv) pointers.push_back(a.data());
  try {
    app.parse(static_cast<int>(pointers.size()), pointers.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(EchoArguments, OnePositionalIsLiveTwoAreFileThenTopic) {
  EchoOptions o;
  EXPECT_EQ(resolve_echo_arguments({"StabilityStatus"}, "", o), "");
  EXPECT_EQ(o.topic, "StabilityStatus");
  EXPECT_EQ(o.from_file, "");  // live

  EchoOptions f;
  EXPECT_EQ(resolve_echo_arguments({"rec.db", "StabilityStatus"}, "", f), "");
  EXPECT_EQ(f.topic, "StabilityStatus");
  EXPECT_EQ(f.from_file, "rec.db");

  // The older form: one positional with --from.
  EchoOptions old;
  EXPECT_EQ(resolve_echo_arguments({"StabilityStatus"}, "rec.db", old), "");
  EXPECT_EQ(old.topic, "StabilityStatus");
  EXPECT_EQ(old.from_file, "rec.db");
}

TEST(EchoArguments, WrongCombinationsNameTheProblem) {
  EchoOptions o;
  const std::string twice = resolve_echo_arguments({"a.db", "T"}, "b.db", o);
  EXPECT_NE(twice.find("given twice"), std::string::npos) << twice;
  EXPECT_NE(twice.find("a.db"), std::string::npos) << twice;
  EXPECT_NE(twice.find("b.db"), std::string::npos) << twice;
  EXPECT_NE(resolve_echo_arguments({}, "", o).find("got 0 argument"), std::string::npos);
  EXPECT_NE(resolve_echo_arguments({"a", "b", "c"}, "", o).find("got 3 argument"), std::string::npos);
  EXPECT_NE(resolve_echo_arguments({""}, "", o).find("topic name is empty"), std::string::npos);
  EXPECT_NE(resolve_echo_arguments({"rec.db", ""}, "", o).find("topic name is empty"), std::string::npos);
  EXPECT_NE(resolve_echo_arguments({"", "T"}, "", o).find("file name is empty"), std::string::npos);
}

TEST(EchoArguments, CommandLineForms) {
  const auto f = make_files("forms");
  // echo FILE TOPIC prints the recording's sample.
  Action action;
  ASSERT_EQ(parse({f.recording, "OwnShipState", "--json"}, action), "");
  ASSERT_TRUE(action);
  testing::internal::CaptureStdout();
  const int code = action();
  const std::string out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out.substr(0, out.find('\n')));
  EXPECT_EQ(j.at("_topic"), "OwnShipState");
  EXPECT_EQ(j.at("x_m"), 1.5);

  // The older form gives the same line.
  Action old_action;
  ASSERT_EQ(parse({"OwnShipState", "--from", f.recording, "--json"}, old_action), "");
  testing::internal::CaptureStdout();
  ASSERT_EQ(old_action(), 0);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), out);

  Action unused;
  EXPECT_NE(parse({}, unused).find("file_or_topic is required"), std::string::npos);
  EXPECT_NE(parse({"a", "b", "c"}, unused).find("not expected: c"), std::string::npos);
  EXPECT_NE(parse({f.recording, "OwnShipState", "--from", f.recording}, unused).find("given twice"), std::string::npos);
  EXPECT_NE(parse({"OwnShipState", "--domain", "233"}, unused), "");
}

TEST(EchoArguments, BadFileOrTopicIsExit2NamingIt) {
  const auto f = make_files("errors");
  auto run = [](const std::vector<std::string>& positionals, std::string* err_text) {
    EchoOptions o;
    EXPECT_EQ(resolve_echo_arguments(positionals, "", o), "");
    std::ostringstream out, err;
    const int code = echo_command(o, out, err);
    *err_text = err.str();
    EXPECT_EQ(out.str(), "");
    return code;
  };
  std::string err;
  // A file that does not exist.
  EXPECT_EQ(run({f.dir + "/missing.db", "OwnShipState"}, &err), 2);
  EXPECT_NE(err.find("missing.db: no such recording file"), std::string::npos) << err;
  // A file that is not a recording.
  EXPECT_EQ(run({f.not_a_recording, "OwnShipState"}, &err), 2);
  EXPECT_NE(err.find("notes.txt: not a shipauto recording"), std::string::npos) << err;
  // A topic that is not in the recording: named, with the recording's topics.
  EXPECT_EQ(run({f.recording, "StabilityStatus"}, &err), 2);
  EXPECT_NE(err.find("no topic StabilityStatus in"), std::string::npos) << err;
  EXPECT_NE(err.find("(topics: OwnShipState)"), std::string::npos) << err;
  // TOPIC FILE, swapped: the hint says the recording comes first.
  EXPECT_EQ(run({"OwnShipState", f.recording}, &err), 2);
  EXPECT_NE(err.find("OwnShipState: no such recording file"), std::string::npos) << err;
  EXPECT_NE(err.find("takes the recording first"), std::string::npos) << err;
  // A recording given alone is taken as a live topic, which is not ours: the hint says how.
  EXPECT_EQ(run({f.recording}, &err), 2);
  EXPECT_NE(err.find("not a shipauto type"), std::string::npos) << err;
  EXPECT_NE(err.find("shipauto echo FILE TOPIC"), std::string::npos) << err;
}

}  // namespace
}  // namespace shipauto::cli
