// The return planner's Table 1 classification in the service, over real Fast DDS: a
// target's own programmed track arrives as a ProgrammedTrack keyed by the target's id.
// Without it the published situation is empty and the reason says why; with it, the
// situation of tests/data/scenarios/passed_g1.yaml (G1, M(+,-)) is published.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <thread>

#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/ProgrammedTrackPubSubTypes.h"
#include "shipauto_idl/ReturnPlanPubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"
#include "tests/support/passed_g1.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr int kDomain = 195;

config::TopicSettings topic(const std::string& name, bool transient_local, double deadline_ms = 0,
                            double lease_ms = 0) {
  config::TopicSettings t;
  t.name = name;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  t.depth = transient_local ? 1 : 5;
  t.deadline_ms = deadline_ms;
  t.liveliness_lease_ms = lease_ms;
  return t;
}

ProgrammedTrack track(const std::string& vessel, double x, double y, double course) {
  ProgrammedTrack t;
  t.vessel_id(vessel);
  t.stamp_ns(utc_now_ns());
  t.x_m(x);
  t.y_m(y);
  t.course_deg(course);
  return t;
}

class PlannerSituation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir("planner-situation");
    std::string text = read_file(SHIPAUTO_SOURCE_DIR "/config/return_planner.yaml");
    ASSERT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(kDomain)));
    // The scenario's safe distance (passed_g1.yaml), so that a type-1 plan is admissible.
    ASSERT_TRUE(replace_all(text, "safe_distance_m: 1000", "safe_distance_m: 500"));
    write_file(dir_ + "/planner.yaml", text);
    config::DdsSettings dds;
    dds.domain_id = kDomain;
    participant_ = std::make_unique<dds::Participant>(dds, "planner-situation-test");
    own_writer_ = std::make_unique<dds::Writer<OwnShipStatePubSubType>>(*participant_, topic("OwnShipState", false));
    target_writer_ = std::make_unique<dds::Writer<TargetTrackPubSubType>>(*participant_, topic("TargetTrack", false));
    track_writer_ =
        std::make_unique<dds::Writer<ProgrammedTrackPubSubType>>(*participant_, topic("ProgrammedTrack", true));
    plan_reader_ = std::make_unique<dds::Reader<ReturnPlanPubSubType>>(*participant_,
                                                                       topic("ReturnPlan", true, 2000, 3000), nullptr);
    planner_ = std::make_unique<Process>(std::vector<std::string>{SHIPAUTO_BINARY_DIR "/bin/shipauto-return-planner",
                                                                  "--config", dir_ + "/planner.yaml"},
                                         dir_ + "/planner.log");
  }

  // passed_g1.yaml: own ship 1 km to port of its northbound track, the target on its
  // starboard quarter on 315 deg. Publishes for up to `timeout` until `until(plan)`.
  template <typename Pred>
  std::optional<ReturnPlan> publish_until(std::chrono::milliseconds timeout, Pred until) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      const StampNs now = utc_now_ns();
      own_writer_->write(test::passed_g1_own_ship(now));
      target_writer_->write(test::passed_g1_target(now));
      std::optional<ReturnPlan> hit;
      plan_reader_->take([&](const ReturnPlan& p, const auto&) {
        if (!hit && until(p)) hit = p;
      });
      if (hit) return hit;
      std::this_thread::sleep_for(100ms);  // the inputs' 10 Hz
    }
    return std::nullopt;
  }

  std::string dir_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<OwnShipStatePubSubType>> own_writer_;
  std::unique_ptr<dds::Writer<TargetTrackPubSubType>> target_writer_;
  std::unique_ptr<dds::Writer<ProgrammedTrackPubSubType>> track_writer_;
  std::unique_ptr<dds::Reader<ReturnPlanPubSubType>> plan_reader_;
  std::unique_ptr<Process> planner_;
};

TEST_F(PlannerSituation, TargetTrackKeyedByTargetIdClassifiesTheSituation) {
  track_writer_->write(track("own", 0, 0, 0));
  // No track of T1 yet: a plan, with an empty situation and the reason.
  auto first = publish_until(
      kStuck, [](const ReturnPlan& p) { return p.reason().find("situation with target") != std::string::npos; });
  ASSERT_TRUE(first) << planner_->log();
  EXPECT_TRUE(first->admissible()) << first->reason();
  EXPECT_EQ(first->situation(), "");
  EXPECT_EQ(first->paired_maneuver(), "");
  EXPECT_NE(first->reason().find("situation with target 'T1': unclassified, no ProgrammedTrack with vessel_id 'T1'"),
            std::string::npos)
      << first->reason();

  // T1's own programmed track (500 m to starboard of it): q_c = -1, Table 1 G1.
  track_writer_->write(track("T1", 60.66017177982119, -1767.766952966369, 315));
  auto second = publish_until(kStuck, [](const ReturnPlan& p) { return !p.situation().empty(); });
  ASSERT_TRUE(second) << planner_->log();
  EXPECT_EQ(second->situation(), "G1");
  EXPECT_EQ(second->paired_maneuver(), "M(+,-)");
  EXPECT_NE(second->reason().find("situation with target 'T1': G1 M(+,-)"), std::string::npos) << second->reason();
  EXPECT_EQ(second->trajectory_type(), 1);
  EXPECT_NE(planner_->log().find("programmed track of 'T1'"), std::string::npos) << planner_->log();
  EXPECT_NE(planner_->log().find("situation (Table 1): G1 M(+,-)"), std::string::npos) << planner_->log();

  // SIGTERM: clean exit.
  EXPECT_EQ(planner_->terminate(5000ms), 0) << planner_->log();
}

}  // namespace
}  // namespace shipauto::test
