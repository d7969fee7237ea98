// shipauto-web's configuration: the shipped file, the defaults, and every problem of a file
// reported at once with its dotted key.
#include <gtest/gtest.h>

#include <string>

#include "common/config/document.hpp"
#include "services/web/config.hpp"
#include "tests/integration/process.hpp"

namespace shipauto::web {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string dir = test::make_temp_dir("web-config");
  test::write_file(dir + "/" + name, text);
  return dir + "/" + name;
}

TEST(WebConfig, TheShippedFileLoads) {
  const WebConfig c = load_web_config(SHIPAUTO_SOURCE_DIR "/config/web.yaml");
  EXPECT_EQ(c.common.dds.domain_id, 42);
  EXPECT_EQ(c.http.address, "127.0.0.1");
  EXPECT_EQ(c.http.port, 8080);
  EXPECT_EQ(c.display.vessel_id, "own");
  EXPECT_EQ(c.polar.length_m, 100);
  EXPECT_EQ(c.stability_topic.name, "StabilityStatus");
  EXPECT_EQ(c.stability_topic.durability, config::Durability::kTransientLocal);
  EXPECT_EQ(c.own_ship_topic.durability, config::Durability::kVolatile);
  EXPECT_EQ(c.stability_topic.liveliness_lease_ms, 0);  // any writer matches
  // The sensor bridge's two further topics, as it writes them (RELIABLE, VOLATILE).
  EXPECT_EQ(c.own_ship_quality_topic.name, "OwnShipStateQuality");
  EXPECT_EQ(c.own_ship_quality_topic.durability, config::Durability::kVolatile);
  EXPECT_EQ(c.own_ship_quality_topic.reliability, config::Reliability::kReliable);
  EXPECT_EQ(c.target_info_topic.name, "TargetInfo");
  EXPECT_EQ(c.target_info_topic.durability, config::Durability::kVolatile);
  EXPECT_EQ(c.display.stale_after_s[static_cast<std::size_t>(Role::kOwnShipQuality)], 2);
}

TEST(WebConfig, DefaultsAreLoopbackAndBounded) {
  const WebConfig c = load_web_config(write("empty.yaml", "service: {name: web}\n"));
  EXPECT_EQ(c.http.address, "127.0.0.1");
  EXPECT_EQ(c.http.port, 8080);
  EXPECT_EQ(c.http.max_event_clients, 64u);
  EXPECT_EQ(c.http.requests_per_s, 50);
  EXPECT_EQ(c.store.max_targets, 64u);
  EXPECT_EQ(c.polar.length_m, 0);  // no polar without the ship's length
  EXPECT_EQ(c.display.stale_after_s[static_cast<std::size_t>(Role::kStability)], 3);
  EXPECT_EQ(c.display.stale_after_s[static_cast<std::size_t>(Role::kTrack)], 0);
  EXPECT_EQ(c.display.stale_after_s[static_cast<std::size_t>(Role::kOwnShipQuality)], 2);
  EXPECT_EQ(c.own_ship_quality_topic.name, "OwnShipStateQuality");
  EXPECT_EQ(c.own_ship_quality_topic.depth, 1);
  EXPECT_EQ(c.target_info_topic.name, "TargetInfo");
  EXPECT_EQ(c.target_info_topic.depth, 1);
}

// The target readers keep as many instances as the display shows targets.
TEST(WebConfig, TargetReadersKeepAsManyInstancesAsTheDisplayShows) {
  const WebConfig c = load_web_config(write("many.yaml", "web: {max_targets: 500}\n"));
  EXPECT_EQ(c.target_topic.max_instances, 500);
  EXPECT_EQ(c.target_info_topic.max_instances, 500);
  EXPECT_EQ(c.own_ship_topic.max_instances, 64);  // other topics keep the common default
  const WebConfig more =
      load_web_config(write("more.yaml", "web: {max_targets: 100}\ntopics: {target_track: {max_instances: 300}}\n"));
  EXPECT_EQ(more.target_topic.max_instances, 300);
  EXPECT_EQ(more.target_info_topic.max_instances, 100);
  try {
    load_web_config(write("few.yaml", "web: {max_targets: 200}\ntopics: {target_info: {max_instances: 50}}\n"));
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("web.max_targets: 200 is more than topics.target_info.max_instances 50"),
              std::string::npos)
        << e.what();
  }
}

TEST(WebConfig, EveryProblemAtOnceWithItsKey) {
  const std::string file = write("bad.yaml",
                                 "http:\n"
                                 "  address: example.org\n"
                                 "  port: -1\n"
                                 "  max_event_clients: 0\n"
                                 "  colour: red\n"
                                 "web:\n"
                                 "  vessel_id: \"\"\n"
                                 "  history_s: 3600\n"
                                 "  history_period_s: 0.01\n"
                                 "  polar: {length_m: 2000}\n");
  try {
    load_web_config(file);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    for (const char* key : {"http.address", "http.port", "http.max_event_clients", "http.colour: unknown key",
                            "web.vessel_id", "web.history_period_s", "web.polar.length_m"}) {
      EXPECT_NE(what.find(key), std::string::npos) << key << "\n" << what;
    }
    EXPECT_EQ(e.issues().size(), 7u) << what;
  }
}

}  // namespace
}  // namespace shipauto::web
