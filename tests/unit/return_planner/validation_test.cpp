// The return planner's checks of one incoming sample (services/return_planner/validation.hpp):
// one case per rule, each naming the field in its reason.
#include "services/return_planner/validation.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

namespace shipauto::return_planner {
namespace {

constexpr StampNs kNow = 1'700'000'000'000'000'000LL;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

OwnShipState own() {
  OwnShipState s;
  s.vessel_id("own");
  s.stamp_ns(kNow);
  s.x_m(0);
  s.y_m(0);
  s.course_deg(30);
  s.speed_mps(7.5);
  s.rate_of_turn_dps(0);
  return s;
}

TargetTrack target() {
  TargetTrack t;
  t.target_id("target-1");
  t.stamp_ns(kNow);
  t.x_m(3000);
  t.y_m(3200);
  t.course_deg(250);
  t.speed_mps(6);
  t.rate_of_turn_dps(0);
  return t;
}

ProgrammedTrack track() {
  ProgrammedTrack t;
  t.vessel_id("own");
  t.stamp_ns(kNow);
  t.x_m(-600);
  t.y_m(0);
  t.course_deg(0);
  return t;
}

std::string reason(const check::Verdict& v) { return v ? v->reason : ""; }

template <typename T>
std::string reason_of(T sample, const std::function<void(T&)>& change) {
  change(sample);
  return reason(validate(sample, kNow));
}

TEST(PlannerValidation, AcceptsGoodSamplesAndTheLimits) {
  EXPECT_EQ(reason(validate(own(), kNow)), "");
  EXPECT_EQ(reason(validate(target(), kNow)), "");
  EXPECT_EQ(reason(validate(track(), kNow)), "");
  EXPECT_EQ(reason_of<OwnShipState>(own(),
                                    [](OwnShipState& s) {
                                      s.x_m(-kMaxPlaneM);
                                      s.course_deg(-180);
                                      s.speed_mps(0);
                                      s.rate_of_turn_dps(-kMaxRateOfTurnDps);
                                      s.heel_deg(kNaN);  // not used by the planner
                                    }),
            "");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.course_deg(360); }), "");
}

TEST(PlannerValidation, PositionFiniteAndWithin10000km) {
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.x_m(kNaN); }), "OwnShipState.x_m not finite");
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.y_m(kInf); }), "OwnShipState.y_m not finite");
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.x_m(1e12); }), "OwnShipState.x_m out of range");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.y_m(-kInf); }), "TargetTrack.y_m not finite");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.x_m(1.1e7); }), "TargetTrack.x_m out of range");
  EXPECT_EQ(reason_of<ProgrammedTrack>(track(), [](ProgrammedTrack& t) { t.x_m(kNaN); }),
            "ProgrammedTrack.x_m not finite");
  EXPECT_EQ(reason_of<ProgrammedTrack>(track(), [](ProgrammedTrack& t) { t.y_m(2e7); }),
            "ProgrammedTrack.y_m out of range");
}

TEST(PlannerValidation, CourseFiniteAndWithin360Degrees) {
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.course_deg(-kInf); }),
            "OwnShipState.course_deg not finite");
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.course_deg(720); }),
            "OwnShipState.course_deg out of range");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.course_deg(kNaN); }),
            "TargetTrack.course_deg not finite");
  EXPECT_EQ(reason_of<ProgrammedTrack>(track(), [](ProgrammedTrack& t) { t.course_deg(-361); }),
            "ProgrammedTrack.course_deg out of range");
}

TEST(PlannerValidation, SpeedWithin0To50) {
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.speed_mps(kNaN); }),
            "OwnShipState.speed_mps not finite");
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.speed_mps(60); }),
            "OwnShipState.speed_mps out of range");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.speed_mps(-2); }),
            "TargetTrack.speed_mps out of range");
}

TEST(PlannerValidation, RateOfTurnWithin30DegreesPerSecond) {
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.rate_of_turn_dps(45); }),
            "OwnShipState.rate_of_turn_dps out of range");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.rate_of_turn_dps(kInf); }),
            "TargetTrack.rate_of_turn_dps not finite");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.rate_of_turn_dps(-90); }),
            "TargetTrack.rate_of_turn_dps out of range");
}

TEST(PlannerValidation, IdsRequiredShortAndPrintable) {
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.vessel_id(""); }), "OwnShipState.vessel_id empty");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.target_id(""); }), "TargetTrack.target_id empty");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.target_id(std::string(1 << 20, 't')); }),
            "TargetTrack.target_id too long");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.target_id("t\x01"); }),
            "TargetTrack.target_id has a control character");
  EXPECT_EQ(reason_of<ProgrammedTrack>(track(), [](ProgrammedTrack& t) { t.vessel_id(std::string(257, 'v')); }),
            "ProgrammedTrack.vessel_id too long");
}

TEST(PlannerValidation, StampsPositiveAndNotInTheFuture) {
  EXPECT_EQ(reason_of<OwnShipState>(own(), [](OwnShipState& s) { s.stamp_ns(0); }),
            "OwnShipState.stamp_ns not positive");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.stamp_ns(-1); }),
            "TargetTrack.stamp_ns not positive");
  EXPECT_EQ(reason_of<ProgrammedTrack>(track(), [](ProgrammedTrack& t) { t.stamp_ns(kNow + 86400 * kNsPerSecond); }),
            "ProgrammedTrack.stamp_ns in the future");
  EXPECT_EQ(reason_of<TargetTrack>(target(), [](TargetTrack& t) { t.stamp_ns(1); }), "");  // old (a replay): fine
}

}  // namespace
}  // namespace shipauto::return_planner
