// The display's pure part: the latest-sample store, the state document (parsed back with
// nlohmann::json as an independent reader), the client limits and the request policy.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "services/web/core/limits.hpp"
#include "services/web/core/state_json.hpp"
#include "services/web/core/store.hpp"

namespace shipauto::web {
namespace {

using nlohmann::json;
constexpr SteadyNs kS = 1'000'000'000;

TEST(WebStore, KeepsOnlyTheLatestSampleOfARoleAndCountsThem) {
  Store store;
  store.put(Role::kStability, R"({"level":"NORMAL"})", 1 * kS);
  store.put(Role::kStability, R"({"level":"ALARM"})", 2 * kS);
  const Snapshot s = store.snapshot();
  ASSERT_TRUE(s.latest[static_cast<std::size_t>(Role::kStability)]);
  EXPECT_EQ(*s.latest[static_cast<std::size_t>(Role::kStability)]->json, R"({"level":"ALARM"})");
  EXPECT_EQ(s.latest[static_cast<std::size_t>(Role::kStability)]->count, 2u);
  EXPECT_EQ(s.latest[static_cast<std::size_t>(Role::kStability)]->received_ns, 2 * kS);
  EXPECT_FALSE(s.latest[static_cast<std::size_t>(Role::kWave)]);
  EXPECT_EQ(s.version, 2u);
}

TEST(WebStore, BoundsTheTargetsAndForgetsOldOnes) {
  StoreLimits limits;
  limits.max_targets = 3;
  Store store(limits);
  EXPECT_TRUE(store.put_target("a", "{}", 1 * kS));
  EXPECT_TRUE(store.put_target("b", "{}", 2 * kS));
  EXPECT_TRUE(store.put_target("c", "{}", 3 * kS));
  EXPECT_FALSE(store.put_target("d", "{}", 3 * kS));  // a fourth id is refused
  EXPECT_TRUE(store.put_target("a", "{}", 4 * kS));   // a known one is updated
  EXPECT_EQ(store.target_count(), 3u);
  EXPECT_EQ(store.drop_targets_older_than(1.5, 4 * kS), 1u);  // b, 2 s old (c is 1 s, a 0 s)
  EXPECT_EQ(store.target_count(), 2u);
}

TEST(WebStore, HistoryIsDecimatedAndLimitedInTime) {
  StoreLimits limits;
  limits.history_s = 10;
  limits.history_period_s = 0.5;
  Store store(limits);
  for (int i = 0; i <= 400; ++i) {  // 10 Hz for 40 s
    store.add_history({i * kS / 10, double(i), 1e7, 1e7, 0, "NORMAL"});
  }
  const auto h = store.snapshot().history;
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.back().received_ns, 40 * kS);
  EXPECT_LE(h.size(), 21u);  // 10 s at one point per 0.5 s
  EXPECT_GE(h.size(), 20u);
  for (std::size_t i = 1; i < h.size(); ++i) EXPECT_GE(h[i].received_ns - h[i - 1].received_ns, kS / 2);
  EXPECT_LE(h.back().received_ns - h.front().received_ns, 10 * kS);
}

TEST(WebStore, WaitForChangeWakesOnAPutAndOnStop) {
  Store store;
  const std::uint64_t v0 = store.version();
  std::thread writer([&] { store.put(Role::kPlan, "{}", 1); });
  // Generous: only a stuck test waits this long.
  EXPECT_NE(store.wait_for_change(v0, std::chrono::seconds(60), nullptr), v0);
  writer.join();
  std::atomic<bool> stop{false};
  const std::uint64_t v1 = store.version();
  std::thread stopper([&] {
    stop = true;
    store.notify_all();
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(store.wait_for_change(v1, std::chrono::seconds(60), &stop), v1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
  stopper.join();
}

TEST(WebStateJson, StaleByAgeOrLostWriterMissingWhenNeverReceived) {
  Store store;
  store.put(Role::kStability, R"({"level":"WARNING","heel_deg":12.5})", 10 * kS);
  store.put(Role::kPlan, R"({"trajectory_type":1})", 4 * kS);  // 6 s old at 10 s: stale (5 s)
  store.put(Role::kTrack, R"({"course_deg":0})", 0);           // never stale by age (0)
  store.put_target("t\"1", R"({"x_m":1})", 10 * kS);
  for (const Role r : kAllRoles) store.set_writer_alive(r, true);
  store.set_writer_alive(Role::kWave, false);
  store.add_history({9 * kS, 12.0, 5e7, 4e7, 10, "WARNING"});
  store.add_history({10 * kS, 12.5, 5.5e7, 4.5e7, 11, "WARNING"});
  DisplaySettings settings;
  const json j = json::parse(render_state(store.snapshot(), settings, 10 * kS + kS / 10));
  EXPECT_EQ(j["stability"]["sample"]["level"], "WARNING");
  EXPECT_FALSE(j["stability"]["stale"].get<bool>());
  EXPECT_NEAR(j["stability"]["age_s"].get<double>(), 0.1, 1e-9);
  EXPECT_TRUE(j["plan"]["stale"].get<bool>());
  EXPECT_NEAR(j["plan"]["age_s"].get<double>(), 6.1, 1e-9);
  EXPECT_FALSE(j["track"]["stale"].get<bool>());
  EXPECT_TRUE(j["wave"].is_null());
  EXPECT_EQ(j["stale"], json::array({"plan"}));
  EXPECT_EQ(j["missing"], json::array({"wave", "own_ship", "criteria"}));
  EXPECT_EQ(j["targets"]["t\"1"]["sample"]["x_m"], 1);
  EXPECT_EQ(j["history"]["heel_deg"], json::array({12.0, 12.5}));
  EXPECT_EQ(j["history"]["age_s"], json::array({1.1, 0.1}));
  EXPECT_EQ(j["history"]["level"], json::array({"WARNING", "WARNING"}));

  // The monitor's writer lost: stale at once, whatever the age.
  store.set_writer_alive(Role::kStability, false);
  const json k = json::parse(render_state(store.snapshot(), settings, 10 * kS + kS / 10));
  EXPECT_TRUE(k["stability"]["stale"].get<bool>());
  EXPECT_FALSE(k["stability"]["writer_alive"].get<bool>());
  EXPECT_EQ(k["stale"], json::array({"stability", "plan"}));
}

TEST(WebStateJson, TargetInfoIsMergedPerTargetAndUntrackedOnesListedApart) {
  StoreLimits limits;
  limits.max_targets = 2;
  Store store(limits);
  store.put_target("211000001", R"({"target_id":"211000001","x_m":100})", 10 * kS);
  store.put_target("211000002", R"({"target_id":"211000002","x_m":200})", 10 * kS);
  EXPECT_TRUE(store.put_target_info("211000001", R"({"name":"MV ONE","length_m":120.5,"beam_m":null})", 9 * kS));
  EXPECT_TRUE(store.put_target_info("211000003", R"({"name":"NO TRACK","missing":"course"})", 10 * kS));
  EXPECT_FALSE(store.put_target_info("211000004", R"({"name":"ONE TOO MANY"})", 10 * kS));  // bounded (2)
  EXPECT_EQ(store.target_info_count(), 2u);
  for (const Role r : kAllRoles) store.set_writer_alive(r, true);
  DisplaySettings settings;  // targets stale after 10 s
  json j = json::parse(render_state(store.snapshot(), settings, 12 * kS));
  const json& one = j["targets"]["211000001"];
  EXPECT_EQ(one["sample"]["x_m"], 100);
  EXPECT_EQ(one["info"]["sample"]["name"], "MV ONE");
  EXPECT_EQ(one["info"]["sample"]["length_m"], 120.5);
  EXPECT_TRUE(one["info"]["sample"]["beam_m"].is_null());
  EXPECT_NEAR(one["info"]["age_s"].get<double>(), 3.0, 1e-9);
  EXPECT_FALSE(one["info"]["stale"].get<bool>());
  EXPECT_TRUE(j["targets"]["211000002"]["info"].is_null());
  ASSERT_EQ(j["untracked_targets"].size(), 1u);
  EXPECT_EQ(j["untracked_targets"]["211000003"]["sample"]["missing"], "course");
  // The info ages by the targets' stale_after_s.
  j = json::parse(render_state(store.snapshot(), settings, 19 * kS + kS / 2));
  EXPECT_TRUE(j["targets"]["211000001"]["info"]["stale"].get<bool>());

  // A disposed TargetTrack takes its TargetInfo with it; a disposed TargetInfo only itself.
  EXPECT_TRUE(store.erase_target("211000001"));
  EXPECT_FALSE(store.knows_target("211000001"));
  EXPECT_TRUE(store.erase_target_info("211000003"));
  EXPECT_FALSE(store.erase_target_info("211000003"));
  EXPECT_EQ(store.target_info_count(), 0u);
  EXPECT_EQ(store.target_count(), 1u);
  EXPECT_TRUE(store.put_target_info("211000004", R"({"name":"NOW THERE IS ROOM"})", 22 * kS));
  // Infos are forgotten by age as the tracks are.
  EXPECT_EQ(store.drop_targets_older_than(5, 26 * kS), 1u);  // 211000002 (16 s)
  EXPECT_EQ(store.target_info_count(), 1u);                  // 4 s old: kept
  EXPECT_EQ(store.drop_targets_older_than(5, 30 * kS), 0u);
  EXPECT_EQ(store.target_info_count(), 0u);
  j = json::parse(render_state(store.snapshot(), settings, 30 * kS));
  EXPECT_TRUE(j["targets"].empty());
  EXPECT_TRUE(j["untracked_targets"].empty());
}

TEST(WebStateJson, OwnShipQualityIsOptionalNeverMissingButStaleWhenItStops) {
  Store store;
  for (const Role r : kAllRoles) store.set_writer_alive(r, true);
  store.put(Role::kOwnShip, R"({"x_m":1,"y_m":2,"heel_deg":null})", 10 * kS);
  DisplaySettings settings;  // own_ship_quality stale after 2 s
  json j = json::parse(render_state(store.snapshot(), settings, 10 * kS));
  EXPECT_TRUE(j["own_ship_quality"].is_null());  // the simulator publishes none: not "missing"
  for (const auto& m : j["missing"]) EXPECT_NE(m, "own_ship_quality");
  EXPECT_TRUE(j["own_ship"]["sample"]["heel_deg"].is_null());
  store.put(Role::kOwnShipQuality, R"({"heel":{"status":"MISSING","source":"","age_s":-1}})", 10 * kS);
  j = json::parse(render_state(store.snapshot(), settings, 11 * kS));
  EXPECT_EQ(j["own_ship_quality"]["sample"]["heel"]["status"], "MISSING");
  EXPECT_FALSE(j["own_ship_quality"]["stale"].get<bool>());
  j = json::parse(render_state(store.snapshot(), settings, 12 * kS + kS / 2));
  EXPECT_TRUE(j["own_ship_quality"]["stale"].get<bool>());
  EXPECT_NE(std::find(j["stale"].begin(), j["stale"].end(), "own_ship_quality"), j["stale"].end()) << j["stale"];
}

TEST(WebStateJson, StringsAreEscapedAndNumbersRoundTrip) {
  const std::string nasty =
      std::string("quote\" back\\ nl\n tab\t bell\x07 ctl\x1f del\x7f utf8 \xc3\xa9 ") + '\0' + "z";
  EXPECT_EQ(json::parse(json_string(nasty)).get<std::string>(), nasty);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double v = std::pow(10.0, exponent(rng)) * (i % 2 ? -1 : 1);
    EXPECT_EQ(json::parse(json_number(v)).get<double>(), v) << json_number(v);
  }
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(0.1), "0.1");
}

TEST(WebClientSlots, AtMostCapacityAndGivenBackWithTheToken) {
  ClientSlots slots(2);
  auto a = slots.try_acquire();
  auto b = slots.try_acquire();
  EXPECT_TRUE(a && b);
  EXPECT_FALSE(slots.try_acquire());
  EXPECT_EQ(slots.active(), 2u);
  EXPECT_EQ(slots.refused(), 1u);
  a.reset();
  EXPECT_EQ(slots.active(), 1u);
  EXPECT_TRUE(slots.try_acquire());  // a temporary: given back at once
  EXPECT_EQ(slots.active(), 1u);
}

TEST(WebRateLimiter, BurstThenRatePerClient) {
  RateLimiter limiter(10, 5);  // 10/s, bursts of 5
  int allowed = 0;
  for (int i = 0; i < 20; ++i) allowed += limiter.allow("a", 0);
  EXPECT_EQ(allowed, 5);
  EXPECT_TRUE(limiter.allow("b", 0));                  // another client has its own bucket
  EXPECT_FALSE(limiter.allow("a", kS / 20));           // half a token back
  EXPECT_TRUE(limiter.allow("a", kS / 10 + kS / 20));  // 1.5 tokens back, one taken
  // Over 10 s, 10/s on average.
  allowed = 0;
  for (SteadyNs t = 2 * kS; t < 12 * kS; t += kS / 100) allowed += limiter.allow("a", t);
  EXPECT_NEAR(allowed, 100 + 5, 2);
  EXPECT_TRUE(RateLimiter(0, 1).allow("x", 0));  // 0: no limit
}

TEST(WebRateLimiter, MemoryStaysBoundedWithManyClients) {
  RateLimiter limiter(1, 2, 100);
  for (int i = 0; i < 10000; ++i) limiter.allow("10.0.0." + std::to_string(i), 0);
  EXPECT_LE(limiter.tracked(), 100u);
  // The untracked ones share one bucket: most of them are refused.
  EXPECT_GT(limiter.refused(), 9000u);
}

TEST(WebRequestPolicy, ReadOnlyAndBounded) {
  const RequestLimits limits{100, 1000};
  EXPECT_EQ(request_refusal("GET", 10, 100, false, limits), 0);
  EXPECT_EQ(request_refusal("HEAD", 10, 100, false, limits), 0);
  for (const char* m : {"POST", "PUT", "DELETE", "PATCH", "OPTIONS", "TRACE", "CONNECT", "get"}) {
    EXPECT_EQ(request_refusal(m, 10, 100, false, limits), 405) << m;
  }
  EXPECT_EQ(request_refusal("GET", 101, 100, false, limits), 414);
  EXPECT_EQ(request_refusal("GET", 10, 1001, false, limits), 431);
  EXPECT_EQ(request_refusal("GET", 10, 100, true, limits), 413);
}

}  // namespace
}  // namespace shipauto::web
