// The stability monitor's checks of one incoming sample (services/stability_monitor/validation.hpp):
// one case per rule, each naming the field in its reason.
#include "services/stability_monitor/validation.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

namespace shipauto::stability_monitor {
namespace {

constexpr StampNs kNow = 1'700'000'000'000'000'000LL;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDepth = 10.0;

WaveEstimate tracking() {
  WaveEstimate w;
  w.vessel_id("own");
  w.stamp_ns(kNow - 100);
  w.source_stamp_ns(kNow - 200);
  w.amplitude_m(3.0);
  w.wavelength_m(150.0);
  w.wave_period_s(9.8);
  w.encounter_period_s(6.88);
  w.encounter_frequency_radps(0.913);
  w.celerity_mps(15.3);
  w.relative_heading_deg(30.0);
  w.phase_rad(1.0);
  w.quality(0.98);
  w.status(WAVE_TRACKING);
  w.reason("explained variance 98 %");
  return w;
}

OwnShipState own() {
  OwnShipState s;
  s.vessel_id("own");
  s.stamp_ns(kNow);
  s.heel_deg(15);
  s.draft_m(4);
  s.speed_mps(7.5);
  return s;
}

std::string reason(const check::Verdict& v) { return v ? v->reason : ""; }

std::string wave_reason(const std::function<void(WaveEstimate&)>& change) {
  WaveEstimate w = tracking();
  change(w);
  return reason(validate(w, kNow));
}

std::string own_reason(const std::function<void(OwnShipState&)>& change) {
  OwnShipState s = own();
  change(s);
  return reason(validate(s, kNow, kDepth));
}

TEST(WaveEstimateValidation, AcceptsTrackingAndTheOtherStatuses) {
  EXPECT_EQ(wave_reason([](WaveEstimate&) {}), "");
  // What the estimator publishes while not tracking: zeros.
  for (auto st : {WAVE_INITIALIZING, WAVE_AMBIGUOUS, WAVE_LOST}) {
    EXPECT_EQ(wave_reason([st](WaveEstimate& w) {
                w.status(st);
                w.amplitude_m(0);
                w.wavelength_m(0);
                w.encounter_period_s(0);
                w.encounter_frequency_radps(0);
                w.quality(0);
                w.source_stamp_ns(0);
              }),
              "")
        << st;
  }
  // ω_e = 0 while tracking: the monitor falls back to the dispersion relation.
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.encounter_frequency_radps(0); }), "");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.encounter_frequency_radps(-0.5); }), "");  // overtaking
}

TEST(WaveEstimateValidation, EveryNumberFinite) {
  const std::pair<const char*, std::function<void(WaveEstimate&, double)>> fields[] = {
      {"amplitude_m", [](WaveEstimate& w, double v) { w.amplitude_m(v); }},
      {"wavelength_m", [](WaveEstimate& w, double v) { w.wavelength_m(v); }},
      {"wave_period_s", [](WaveEstimate& w, double v) { w.wave_period_s(v); }},
      {"encounter_period_s", [](WaveEstimate& w, double v) { w.encounter_period_s(v); }},
      {"encounter_frequency_radps", [](WaveEstimate& w, double v) { w.encounter_frequency_radps(v); }},
      {"celerity_mps", [](WaveEstimate& w, double v) { w.celerity_mps(v); }},
      {"relative_heading_deg", [](WaveEstimate& w, double v) { w.relative_heading_deg(v); }},
      {"phase_rad", [](WaveEstimate& w, double v) { w.phase_rad(v); }},
      {"quality", [](WaveEstimate& w, double v) { w.quality(v); }},
  };
  for (const auto& [name, set] : fields) {
    for (double v : {kNaN, kInf, -kInf}) {
      for (auto st : {WAVE_TRACKING, WAVE_LOST}) {
        EXPECT_EQ(wave_reason([&](WaveEstimate& w) {
                    w.status(st);
                    set(w, v);
                  }),
                  std::string("WaveEstimate.") + name + " not finite")
            << name << " " << v << " status " << st;
      }
    }
  }
}

TEST(WaveEstimateValidation, StatusOneOfTheDeclaredValues) {
  for (std::uint32_t raw : {4u, 7u, 0x7fffffffu, 0xffffffffu}) {
    const auto v = validate(
        [&] {
          WaveEstimate w = tracking();
          w.status(static_cast<WaveEstimateStatus>(raw));
          return w;
        }(),
        kNow);
    EXPECT_EQ(reason(v), "WaveEstimate.status unknown value") << raw;
    EXPECT_EQ(v->value, std::to_string(raw) + " (declared 0..3)");
  }
}

TEST(WaveEstimateValidation, QualityWithin0To1) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.quality(1.0); }), "");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.quality(1.01); }), "WaveEstimate.quality out of range");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.quality(-0.01); }), "WaveEstimate.quality out of range");
}

TEST(WaveEstimateValidation, RelativeHeadingWithin360Degrees) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.relative_heading_deg(-180); }), "");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.relative_heading_deg(360.5); }),
            "WaveEstimate.relative_heading_deg out of range");
}

TEST(WaveEstimateValidation, WhenTrackingWavelengthPositiveAndBelow10km) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.wavelength_m(0); }), "WaveEstimate.wavelength_m out of range");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.wavelength_m(-150); }), "WaveEstimate.wavelength_m out of range");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.wavelength_m(kMaxWavelengthM); }), "");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.wavelength_m(1e6); }), "WaveEstimate.wavelength_m out of range");
  // Not used unless tracking: not judged.
  EXPECT_EQ(wave_reason([](WaveEstimate& w) {
              w.status(WAVE_AMBIGUOUS);
              w.wavelength_m(-1);
            }),
            "");
}

TEST(WaveEstimateValidation, WhenTrackingAmplitudeWithin0To50m) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.amplitude_m(0); }), "");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.amplitude_m(-0.1); }), "WaveEstimate.amplitude_m out of range");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.amplitude_m(50.5); }), "WaveEstimate.amplitude_m out of range");
}

TEST(WaveEstimateValidation, WhenTrackingEncounterPeriodPositive) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.encounter_period_s(0); }),
            "WaveEstimate.encounter_period_s out of range");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.encounter_period_s(-6.88); }),
            "WaveEstimate.encounter_period_s out of range");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.encounter_period_s(1e9); }), "");
}

TEST(WaveEstimateValidation, WhenTrackingEncounterFrequencyBounded) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.encounter_frequency_radps(-kMaxEncounterFrequencyRadps); }), "");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.encounter_frequency_radps(1e300); }),
            "WaveEstimate.encounter_frequency_radps out of range");
}

TEST(WaveEstimateValidation, ReasonAtMost16KiB) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.reason(std::string(check::kMaxTextBytes, 'r')); }), "");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.reason(std::string(1 << 20, 'r')); }), "WaveEstimate.reason too long");
}

TEST(WaveEstimateValidation, VesselIdAndStamps) {
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.vessel_id(""); }), "WaveEstimate.vessel_id empty");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.vessel_id(std::string(1 << 20, 'v')); }),
            "WaveEstimate.vessel_id too long");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.vessel_id("o\rwn"); }),
            "WaveEstimate.vessel_id has a control character");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.stamp_ns(0); }), "WaveEstimate.stamp_ns not positive");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.stamp_ns(kNow + 2 * check::kMaxFutureNs); }),
            "WaveEstimate.stamp_ns in the future");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.source_stamp_ns(-1); }), "WaveEstimate.source_stamp_ns negative");
  EXPECT_EQ(wave_reason([](WaveEstimate& w) { w.source_stamp_ns(std::numeric_limits<StampNs>::max()); }),
            "WaveEstimate.source_stamp_ns in the future");
}

TEST(OwnShipStateValidationForTheMonitor, AcceptsAGoodSample) {
  EXPECT_EQ(own_reason([](OwnShipState&) {}), "");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.heel_deg(-89.9); }), "");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.x_m(kNaN); }), "");  // not used by the monitor
}

TEST(OwnShipStateValidationForTheMonitor, HeelFiniteAndBelow90Degrees) {
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.heel_deg(kNaN); }), "OwnShipState.heel_deg not finite");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.heel_deg(-kInf); }), "OwnShipState.heel_deg not finite");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.heel_deg(90); }), "OwnShipState.heel_deg out of range");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.heel_deg(-95); }), "OwnShipState.heel_deg out of range");
}

TEST(OwnShipStateValidationForTheMonitor, DraftWithinTheHull) {
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.draft_m(kInf); }), "OwnShipState.draft_m not finite");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.draft_m(0); }), "OwnShipState.draft_m out of range");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.draft_m(kDepth); }), "OwnShipState.draft_m out of range");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.draft_m(9.99); }), "");
}

TEST(OwnShipStateValidationForTheMonitor, SpeedFiniteAndWithin0To50) {
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.speed_mps(kNaN); }), "OwnShipState.speed_mps not finite");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.speed_mps(-1); }), "OwnShipState.speed_mps out of range");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.speed_mps(51); }), "OwnShipState.speed_mps out of range");
}

TEST(OwnShipStateValidationForTheMonitor, VesselIdAndStamp) {
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.vessel_id(""); }), "OwnShipState.vessel_id empty");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.vessel_id(std::string(257, 'x')); }), "OwnShipState.vessel_id too long");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.stamp_ns(-7); }), "OwnShipState.stamp_ns not positive");
  EXPECT_EQ(own_reason([](OwnShipState& s) { s.stamp_ns(kNow + 61 * kNsPerSecond); }),
            "OwnShipState.stamp_ns in the future");
}

}  // namespace
}  // namespace shipauto::stability_monitor
