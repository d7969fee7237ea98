// The wave estimator's checks of one incoming sample (services/wave_estimator/validation.hpp):
// one case per rule, each naming the field in its reason.
#include "services/wave_estimator/validation.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace shipauto::wave_estimator {
namespace {

constexpr StampNs kNow = 1'700'000'000'000'000'000LL;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

WaveElevation good_elevation() {
  WaveElevation w;
  w.sensor_id("bow");
  w.vessel_id("own");
  w.stamp_ns(kNow - 1000);
  w.elevation_m(1.5);
  w.sensor_x_m(40);
  w.sensor_y_m(0);
  return w;
}

OwnShipState good_own() {
  OwnShipState s;
  s.vessel_id("own");
  s.stamp_ns(kNow);
  s.speed_mps(7.5);
  return s;
}

// The reason of the rejection, "" when accepted.
std::string reason(const check::Verdict& v) { return v ? v->reason : ""; }

TEST(WaveElevationValidation, AcceptsAGoodSampleAndTheLimits) {
  EXPECT_EQ(reason(validate(good_elevation(), kNow)), "");
  auto w = good_elevation();
  w.vessel_id("");  // optional: the sensor id selects
  w.elevation_m(-kMaxElevationM);
  w.sensor_x_m(kMaxSensorOffsetM);
  w.sensor_y_m(-kMaxSensorOffsetM);
  w.stamp_ns(kNow + check::kMaxFutureNs);
  EXPECT_EQ(reason(validate(w, kNow)), "");
  w.stamp_ns(1);  // any positive stamp in the past (replays)
  EXPECT_EQ(reason(validate(w, kNow)), "");
}

TEST(WaveElevationValidation, ElevationFiniteAndWithin100m) {
  for (double z : {kNaN, kInf, -kInf}) {
    auto w = good_elevation();
    w.elevation_m(z);
    EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.elevation_m not finite") << z;
  }
  auto w = good_elevation();
  w.elevation_m(100.5);
  const auto v = validate(w, kNow);
  EXPECT_EQ(reason(v), "WaveElevation.elevation_m out of range");
  EXPECT_EQ(v->text(), "WaveElevation.elevation_m out of range: 100.5 m (allowed [-100, 100] m)");
}

TEST(WaveElevationValidation, SensorPositionFiniteAndWithin1km) {
  auto w = good_elevation();
  w.sensor_x_m(kNaN);
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_x_m not finite");
  w = good_elevation();
  w.sensor_y_m(-1001);
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_y_m out of range");
  w = good_elevation();
  w.sensor_x_m(kInf);
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_x_m not finite");
}

TEST(WaveElevationValidation, SensorIdRequiredShortAndPrintable) {
  auto w = good_elevation();
  w.sensor_id("");
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_id empty");
  w.sensor_id(std::string(check::kMaxIdBytes, 'a'));
  EXPECT_EQ(reason(validate(w, kNow)), "");
  w.sensor_id(std::string(check::kMaxIdBytes + 1, 'a'));
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_id too long");
  w.sensor_id(std::string(1 << 20, 'a'));
  const auto v = validate(w, kNow);
  EXPECT_EQ(v->value, "1048576 bytes (at most 256)");
  w.sensor_id("bo\nw");
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_id has a control character");
  w.sensor_id(std::string("b\0w", 3));
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_id has a control character");
  w.sensor_id("bo\x7fw");
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_id has a control character");
  w.sensor_id("Bug-\xc3\xa9 1");  // UTF-8 and spaces are fine
  EXPECT_EQ(reason(validate(w, kNow)), "");
}

TEST(WaveElevationValidation, VesselIdShortAndPrintable) {
  auto w = good_elevation();
  w.vessel_id(std::string(1 << 20, 'v'));
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.vessel_id too long");
  w.vessel_id("o\tn");
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.vessel_id has a control character");
}

TEST(WaveElevationValidation, StampPositiveAndNotInTheFuture) {
  auto w = good_elevation();
  for (StampNs s : {StampNs{0}, StampNs{-1}, std::numeric_limits<StampNs>::min()}) {
    w.stamp_ns(s);
    EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.stamp_ns not positive") << s;
  }
  for (StampNs s : {kNow + check::kMaxFutureNs + 1, std::numeric_limits<StampNs>::max()}) {
    w.stamp_ns(s);
    EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.stamp_ns in the future") << s;
  }
}

TEST(WaveElevationValidation, TheFirstBrokenRuleIsNamed) {
  auto w = good_elevation();
  w.sensor_id("");
  w.elevation_m(kNaN);
  EXPECT_EQ(reason(validate(w, kNow)), "WaveElevation.sensor_id empty");
}

TEST(OwnShipStateValidationForTheEstimator, SpeedFiniteAndWithin0To50) {
  EXPECT_EQ(reason(validate(good_own(), kNow)), "");
  auto s = good_own();
  s.speed_mps(0);
  EXPECT_EQ(reason(validate(s, kNow)), "");
  s.speed_mps(kMaxSpeedMps);
  EXPECT_EQ(reason(validate(s, kNow)), "");
  for (double v : {kNaN, kInf, -kInf}) {
    s.speed_mps(v);
    EXPECT_EQ(reason(validate(s, kNow)), "OwnShipState.speed_mps not finite") << v;
  }
  for (double v : {-0.1, 50.1}) {
    s.speed_mps(v);
    EXPECT_EQ(reason(validate(s, kNow)), "OwnShipState.speed_mps out of range") << v;
  }
}

TEST(OwnShipStateValidationForTheEstimator, FieldsTheEstimatorDoesNotUseAreNotJudged) {
  auto s = good_own();
  s.heel_deg(kNaN);
  s.x_m(kInf);
  EXPECT_EQ(reason(validate(s, kNow)), "");
}

TEST(OwnShipStateValidationForTheEstimator, VesselIdAndStamp) {
  auto s = good_own();
  s.vessel_id("");
  EXPECT_EQ(reason(validate(s, kNow)), "OwnShipState.vessel_id empty");
  s.vessel_id(std::string(300, 'x'));
  EXPECT_EQ(reason(validate(s, kNow)), "OwnShipState.vessel_id too long");
  s = good_own();
  s.stamp_ns(0);
  EXPECT_EQ(reason(validate(s, kNow)), "OwnShipState.stamp_ns not positive");
  s.stamp_ns(kNow + 3600 * kNsPerSecond);
  EXPECT_EQ(reason(validate(s, kNow)), "OwnShipState.stamp_ns in the future");
}

}  // namespace
}  // namespace shipauto::wave_estimator
