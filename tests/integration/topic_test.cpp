// `shipauto topic list` and `shipauto topic hz` against a real shipauto-simulator process
// (shipped configuration moved to a test domain, 180..182) over real Fast DDS. Every wait
// is on a condition (a listed topic, a printed rate, a received sample), never a sleep.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "services/cli/topic_graph.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;

const std::string kBin = SHIPAUTO_BINARY_DIR "/bin";
const std::string kConfig = SHIPAUTO_SOURCE_DIR "/config";

// The four topics the shipped simulator publishes, with their types.
const std::map<std::string, std::string> kSimulatorTopics{{"OwnShipState", "shipauto::OwnShipState"},
                                                          {"WaveElevation", "shipauto::WaveElevation"},
                                                          {"TargetTrack", "shipauto::TargetTrack"},
                                                          {"ProgrammedTrack", "shipauto::ProgrammedTrack"}};

std::unique_ptr<Process> start_simulator(const std::string& dir, int domain) {
  std::string text = read_file(kConfig + "/simulator.yaml");
  EXPECT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(domain)));
  write_file(dir + "/simulator.yaml", text);
  return std::make_unique<Process>(
      std::vector<std::string>{kBin + "/shipauto-simulator", "--config", dir + "/simulator.yaml"},
      dir + "/simulator.log");
}

// Runs the CLI to its end; its exit code and what it printed (stdout and stderr).
int run_cli(const std::vector<std::string>& args, const std::string& log, std::string* output) {
  std::vector<std::string> argv{kBin + "/shipauto"};
  argv.insert(argv.end(), args.begin(), args.end());
  Process p(argv, log);
  const auto code = p.wait(kStuck);
  *output = p.log();
  return code.value_or(-1);
}

// The lines of `text` that start with `first`.
std::vector<std::string> lines_starting(const std::string& text, char first) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == first) out.push_back(line);
  }
  return out;
}

struct Counts {
  std::string type;
  int writers = -1;
  int readers = -1;
};

// `topic list --json` as name -> counts (a name listed twice fails the test).
std::map<std::string, Counts> topic_list(int domain, const std::string& log) {
  std::string output;
  EXPECT_EQ(run_cli({"topic", "list", "--domain", std::to_string(domain), "--json", "--settle", "0.5"}, log, &output),
            0)
      << output;
  const auto json_lines = lines_starting(output, '[');
  EXPECT_EQ(json_lines.size(), 1u) << output;
  std::map<std::string, Counts> topics;
  if (json_lines.size() != 1) return topics;
  for (const auto& t : nlohmann::json::parse(json_lines[0])) {
    const std::string name = t.at("name");
    EXPECT_EQ(topics.count(name), 0u) << name << " listed twice: " << output;
    topics[name] = {t.at("type"), t.at("writers"), t.at("readers")};
  }
  return topics;
}

TEST(TopicList, NamesTheSimulatorsTopicsWithTypesAndCountsButNotItsOwn) {
  const int domain = 180;
  const std::string dir = make_temp_dir("topic-list");
  // A participant of the test with a reader on OwnShipState (one remote reader for the
  // CLI) and the CLI's discovery listener (which must not count that reader: it is its own).
  config::DdsSettings settings;
  settings.domain_id = domain;
  cli::TopicGraph graph;
  dds::Participant participant(settings, "topic-test", &graph);
  graph.ignore_participant(dds::guid_prefix_text(participant.get()->guid().guidPrefix));
  config::TopicSettings own_topic;
  own_topic.name = "OwnShipState";
  own_topic.depth = 50;
  dds::Reader<OwnShipStatePubSubType> reader(participant, own_topic, nullptr);

  auto simulator = start_simulator(dir, domain);
  // Our reader matched the simulator's writer once a sample arrived.
  long received = 0;
  ASSERT_TRUE(eventually([&] {
    reader.take([&](const OwnShipState&, const auto&) { ++received; });
    return received > 0;
  })) << simulator->log();

  std::map<std::string, Counts> topics;
  int runs = 0;
  const bool complete = eventually(
      [&] {
        topics = topic_list(domain, dir + "/list-" + std::to_string(++runs) + ".log");
        if (topics.size() != kSimulatorTopics.size()) return false;
        for (const auto& [name, type] : kSimulatorTopics) {
          auto it = topics.find(name);
          if (it == topics.end() || it->second.writers != 1) return false;
        }
        return topics["OwnShipState"].readers == 1;
      },
      kStuck);
  ASSERT_TRUE(complete) << "after " << runs
                        << " run(s); last: " << read_file(dir + "/list-" + std::to_string(runs) + ".log");
  for (const auto& [name, type] : kSimulatorTopics) {
    EXPECT_EQ(topics[name].type, type) << name;
    EXPECT_EQ(topics[name].writers, 1) << name;
    EXPECT_EQ(topics[name].readers, name == "OwnShipState" ? 1 : 0) << name;
  }

  // The same domain seen by the test's participant: the simulator's writers, not its own reader.
  ASSERT_TRUE(eventually([&] {
    for (const auto& t : graph.summary()) {
      if (t.name == "OwnShipState" && t.writers == 1) return true;
    }
    return false;
  }));
  for (const auto& t : graph.summary()) {
    EXPECT_EQ(t.readers, 0) << t.name << ": the participant's own reader is counted";
    EXPECT_EQ(t.writers, 1) << t.name;
  }
  const auto w = graph.writer_of("OwnShipState");
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->type_name, "shipauto::OwnShipState");
  EXPECT_TRUE(w->keyed);
  EXPECT_TRUE(w->reliable);
}

TEST(TopicList, AnEmptyDomainGivesAnEmptyList) {
  const std::string dir = make_temp_dir("topic-list-empty");
  std::string output;
  ASSERT_EQ(run_cli({"topic", "list", "--domain", "181", "--json", "--settle", "0.5"}, dir + "/list.log", &output), 0);
  EXPECT_EQ(lines_starting(output, '['), std::vector<std::string>{"[]"}) << output;
  ASSERT_EQ(run_cli({"topic", "list", "--domain", "181", "--wait", "0"}, dir + "/text.log", &output), 0);
  EXPECT_EQ(output, "");
}

TEST(TopicHz, RateCloseToTheConfiguredOneAndStopsOnSigterm) {
  const int domain = 182;
  const std::string dir = make_temp_dir("topic-hz");
  auto simulator = start_simulator(dir, domain);
  // OwnShipState at simulation.own_ship_rate_hz = 10 in the shipped file.
  Process hz({kBin + "/shipauto", "topic", "hz", "OwnShipState", "--domain", std::to_string(domain), "--json",
              "--window", "50"},
             dir + "/hz.log");
  nlohmann::json last;
  ASSERT_TRUE(eventually([&] {
    const auto lines = lines_starting(hz.log(), '{');
    if (lines.empty()) return false;
    last = nlohmann::json::parse(lines.back());
    return last.at("window").get<int>() >= 50;  // a full window of periods
  })) << hz.log()
      << simulator->log();
  EXPECT_EQ(last.at("topic"), "OwnShipState");
  EXPECT_NEAR(last.at("rate_hz").get<double>(), 10.0, 3.0) << last.dump();
  EXPECT_GE(last.at("min_s").get<double>(), 0.0) << last.dump();
  EXPECT_LE(last.at("min_s").get<double>(), last.at("max_s").get<double>());
  EXPECT_GE(last.at("std_dev_s").get<double>(), 0.0);
  EXPECT_GE(last.at("samples").get<int>(), 51);
  EXPECT_NE(hz.log().find("topic hz: OwnShipState (shipauto::OwnShipState)"), std::string::npos) << hz.log();
  const auto code = hz.terminate(std::chrono::duration_cast<std::chrono::milliseconds>(kStuck));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << hz.log();
}

TEST(TopicHz, NoSampleWithinTheDurationIsExit1) {
  const std::string dir = make_temp_dir("topic-hz-none");
  std::string output;
  EXPECT_EQ(run_cli({"topic", "hz", "OwnShipState", "--domain", "183", "--duration", "1"}, dir + "/a.log", &output), 1);
  EXPECT_NE(output.find("topic hz: no sample of OwnShipState on domain 183 in 1 s (no writer of it)"),
            std::string::npos)
      << output;
}

TEST(TopicHz, BadArgumentsAreExit2NamingTheProblem) {
  const std::string dir = make_temp_dir("topic-hz-args");
  std::string output;
  EXPECT_EQ(run_cli({"topic", "hz"}, dir + "/a.log", &output), 2);
  EXPECT_NE(output.find("topic is required"), std::string::npos) << output;
  EXPECT_EQ(run_cli({"topic", "hz", "OwnShipState", "--window", "0"}, dir + "/b.log", &output), 2);
  EXPECT_NE(output.find("--window"), std::string::npos) << output;
  EXPECT_EQ(run_cli({"topic", "hz", "OwnShipState", "--domain", "233"}, dir + "/c.log", &output), 2);
  EXPECT_NE(output.find("--domain"), std::string::npos) << output;
  EXPECT_EQ(run_cli({"topic", "hz", ""}, dir + "/d.log", &output), 2);
  EXPECT_NE(output.find("topic name is empty"), std::string::npos) << output;
  EXPECT_EQ(run_cli({"topic", "list", "--wait", "nan"}, dir + "/e.log", &output), 2);
  EXPECT_NE(output.find("--wait"), std::string::npos) << output;
  EXPECT_EQ(run_cli({"topic", "frobnicate"}, dir + "/f.log", &output), 2);
  EXPECT_NE(output.find("frobnicate"), std::string::npos) << output;
}

}  // namespace
}  // namespace shipauto::test
