// The recorder's configuration: allow/block patterns, the explicit topics list, rotation
// keys, and errors with file:line:col for bad or unknown keys.
#include "services/recorder/config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/config/document.hpp"

namespace shipauto::recorder {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string dir = std::string(SHIPAUTO_BINARY_DIR) + "/testing/recorder-config-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/" + name;
  std::ofstream(file) << text;
  return file;
}

const char* kHead = "service: {name: recorder}\ndds: {domain_id: 5}\n";

std::string error_of(const std::string& file) {
  try {
    load_recorder_config(file);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RecorderConfig, AllowAndBlockPatterns) {
  const auto c = load_recorder_config(
      write("rules.yaml", std::string(kHead) + "recorder:\n"
                                               "  rotate_mb: 100\n"
                                               "  rotate_s: 3600\n"
                                               "  allow: [{topic: \"*\", type: \"shipauto::*\"}, {topic: \"Ext?\"}]\n"
                                               "  block: [{topic: \"Debug*\"}]\n"));
  EXPECT_DOUBLE_EQ(c.rotate_mb, 100);
  EXPECT_DOUBLE_EQ(c.rotate_s, 3600);
  EXPECT_NE(c.rule_for("OwnShipState", "shipauto::OwnShipState"), nullptr);
  EXPECT_EQ(c.rule_for("DebugOwnShip", "shipauto::OwnShipState"), nullptr);
  EXPECT_EQ(c.rule_for("Thing", "thirdparty::Thing"), nullptr);
  EXPECT_NE(c.rule_for("Ext1", "thirdparty::Thing"), nullptr);
  EXPECT_EQ(c.rule_for("Ext12", "thirdparty::Thing"), nullptr);
}

TEST(RecorderConfig, ExplicitTopicsStillWorkAndDefaultToOurTypes) {
  const auto c = load_recorder_config(
      write("topics.yaml", std::string(kHead) + "recorder: {file: r.db}\n"
                                                "topics:\n"
                                                "  - {name: OwnShipState}\n"
                                                "  - {name: WaveEstimate, durability: transient_local}\n"
                                                "  - {name: Thing, type: \"thirdparty::Thing\", keyed: false, "
                                                "reliability: best_effort, depth: 10}\n"
                                                "  - {name: Any}\n"));
  ASSERT_EQ(c.allow.size(), 4u);
  EXPECT_NE(c.rule_for("OwnShipState", "shipauto::OwnShipState"), nullptr);
  EXPECT_EQ(c.rule_for("OwnShipState", "other::OwnShipState"), nullptr);
  EXPECT_EQ(c.rule_for("OwnShip", "shipauto::OwnShipState"), nullptr);
  const auto* thing = c.rule_for("Thing", "thirdparty::Thing");
  ASSERT_NE(thing, nullptr);
  EXPECT_EQ(thing->reliability, "best_effort");
  EXPECT_EQ(thing->depth, 10);
  EXPECT_NE(c.rule_for("Any", "whatever::T"), nullptr);
  // Names are literal in the explicit list.
  EXPECT_EQ(c.rule_for("A*", "x::A"), nullptr);
}

TEST(RecorderConfig, ProblemsAreReportedWithPositionsAndUnknownKeysRejected) {
  const std::string file = write("bad.yaml", std::string(kHead) +
                                                 "recorder:\n"
                                                 "  rotate_mb: -1\n"
                                                 "  allow: [{topic: \"[abc\", typo: 1}]\n"
                                                 "  block: [{type: \"\"}]\n");
  const std::string e = error_of(file);
  EXPECT_NE(e.find(file + ":4:"), std::string::npos) << e;
  EXPECT_NE(e.find("recorder.rotate_mb"), std::string::npos) << e;
  EXPECT_NE(e.find("unterminated"), std::string::npos) << e;
  EXPECT_NE(e.find("typo"), std::string::npos) << e;
  EXPECT_NE(e.find("recorder.block[0].type"), std::string::npos) << e;
}

TEST(RecorderConfig, NothingToRecordIsAnError) {
  const std::string e = error_of(write("none.yaml", std::string(kHead) + "recorder: {file: r.db}\n"));
  EXPECT_NE(e.find("nothing to record"), std::string::npos) << e;
}

TEST(RecorderConfig, ShippedFilesAreValid) {
  for (const char* f : {"/config/recorder.yaml", "/deploy/etc/recorder.yaml"}) {
    const auto c = load_recorder_config(std::string(SHIPAUTO_SOURCE_DIR) + f);
    for (const char* t : {"OwnShipState", "WaveElevation", "TargetTrack", "ProgrammedTrack", "WaveEstimate",
                          "StabilityStatus", "ReturnPlan"}) {
      EXPECT_NE(c.rule_for(t, std::string("shipauto::") + t), nullptr) << f << " " << t;
    }
  }
}

}  // namespace
}  // namespace shipauto::recorder
