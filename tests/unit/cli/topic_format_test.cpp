// `shipauto topic`'s pure parts: the rate statistics of `topic hz` and the output forms of
// `topic list` (the DDS side is tests/integration/topic_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "services/cli/topic_graph.hpp"
#include "services/cli/topic_hz.hpp"

namespace shipauto::cli {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(RateWindow, MeanRateAndPeriodStatistics) {
  RateWindow w(100);
  EXPECT_FALSE(w.stats().has_value());
  w.add(0);
  EXPECT_FALSE(w.stats().has_value());  // one sample: no period yet
  // Periods 90, 110, 90, 110 ms: mean 100 ms (10 Hz), std dev 10 ms.
  for (std::int64_t t : {90 * kMs, 200 * kMs, 290 * kMs, 400 * kMs}) w.add(t);
  const auto s = w.stats();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->window, 4u);
  EXPECT_NEAR(s->rate_hz, 10.0, 1e-9);
  EXPECT_NEAR(s->min_s, 0.090, 1e-12);
  EXPECT_NEAR(s->max_s, 0.110, 1e-12);
  EXPECT_NEAR(s->std_dev_s, 0.010, 1e-12);
  EXPECT_EQ(w.samples(), 5u);
}

TEST(RateWindow, SlidesOverTheLastNPeriodsAndClampsOutOfOrderStamps) {
  RateWindow w(3);
  // 1 s periods, then 100 ms ones: after three of those only they count.
  for (std::int64_t t : {std::int64_t{0}, 1000 * kMs, 2000 * kMs, 2100 * kMs, 2200 * kMs, 2300 * kMs}) w.add(t);
  auto s = w.stats();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->window, 3u);
  EXPECT_NEAR(s->rate_hz, 10.0, 1e-9);
  // An earlier stamp (another writer's sample taken later) is a period of 0, and the next
  // period is measured from the latest stamp, not from the earlier one.
  w.add(2250 * kMs);
  w.add(2400 * kMs);
  s = w.stats();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->min_s, 0.0);
  EXPECT_NEAR(s->max_s, 0.1, 1e-12);
}

TEST(RateWindow, FormatsLikeRos2AndAsJson) {
  RateWindow::Stats s{10.0, 0.099, 0.101, 0.0005, 20};
  EXPECT_EQ(format_rate("OwnShipState", s, 21, false),
            "average rate: 10.000\n\tmin: 0.099s max: 0.101s std dev: 0.00050s window: 20");
  const auto j = nlohmann::json::parse(format_rate("OwnShipState", s, 21, true));
  EXPECT_EQ(j.at("topic"), "OwnShipState");
  EXPECT_EQ(j.at("rate_hz"), 10.0);
  EXPECT_EQ(j.at("window"), 20);
  EXPECT_EQ(j.at("samples"), 21);
  EXPECT_EQ(j.at("std_dev_s"), 0.0005);
}

TEST(TopicListFormat, AlignedLinesAndJson) {
  const std::vector<TopicSummary> topics{{"OwnShipState", "shipauto::OwnShipState", 1, 4}, {"Foo", "other::Foo", 0, 1}};
  EXPECT_EQ(format_topic_list(topics),
            "OwnShipState  shipauto::OwnShipState  writers 1  readers 4\n"
            "Foo           other::Foo              writers 0  readers 1\n");
  EXPECT_EQ(format_topic_list({}), "");
  EXPECT_EQ(format_topic_list_json(topics),
            R"([{"name":"OwnShipState","type":"shipauto::OwnShipState","writers":1,"readers":4},)"
            R"({"name":"Foo","type":"other::Foo","writers":0,"readers":1}])");
  EXPECT_EQ(format_topic_list_json({}), "[]");
}

}  // namespace
}  // namespace shipauto::cli
