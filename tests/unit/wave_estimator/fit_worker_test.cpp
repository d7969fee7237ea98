// FitWorker: the periodic fit on its own thread gives exactly what the estimator gives on
// the loop thread, one fit at a time, and stops cleanly with a fit running.

#include "services/wave_estimator/fit_worker.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace shipauto::wave_estimator {
namespace {

using namespace std::chrono_literals;

wave::WaveEstimator estimator_with_a_wave() {
  const std::vector<wave::SensorGeometry> sensors{{"bow", 40, 0}, {"forward", 30, 0}, {"aft-port", -40, -6},
                                                  {"aft-starboard", -40, 6}};
  wave::WaveEstimator e(wave::EstimatorSettings{}, sensors);
  const double k = 2 * M_PI / 150.0, omega = std::sqrt(9.81 * k), q = 60.0 * M_PI / 180.0;
  for (int i = 0; i < 600; ++i) {
    const double t = 0.1 * i;
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      const double z = 3.0 * std::sin(omega * t + k * std::cos(q) * sensors[s].forward_m +
                                      k * std::sin(q) * sensors[s].starboard_m);
      e.add_sample(s, t, z);
    }
  }
  return e;
}

bool wait_for(const std::atomic<int>& n, int value) {
  for (int i = 0; i < 5000 && n.load() < value; ++i) std::this_thread::sleep_for(1ms);
  return n.load() >= value;
}

TEST(FitWorker, GivesWhatTheEstimatorGivesOneFitAtATime) {
  const wave::WaveEstimator estimator = estimator_with_a_wave();
  const wave::Estimate direct = estimator.estimate(60.0, 0.0);
  ASSERT_EQ(direct.status, wave::Status::kTracking) << direct.reason;

  std::atomic<int> done{0};
  FitWorker worker([&] { ++done; });
  EXPECT_FALSE(worker.take_result().has_value());
  ASSERT_TRUE(worker.submit({estimator, 60.0, 0.0, false, 1234}));
  EXPECT_FALSE(worker.submit({estimator, 61.0, 0.0, false, 5678})) << "one fit at a time";
  ASSERT_TRUE(wait_for(done, 1));
  EXPECT_FALSE(worker.submit({estimator, 61.0, 0.0, false, 5678})) << "busy until the result is taken";
  auto r = worker.take_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->now_ns, 1234);
  EXPECT_FALSE(r->speed_known);
  EXPECT_EQ(r->estimate.status, direct.status);
  EXPECT_EQ(r->estimate.amplitude_m, direct.amplitude_m);
  EXPECT_EQ(r->estimate.wavelength_m, direct.wavelength_m);
  EXPECT_EQ(r->estimate.phase_rad, direct.phase_rad);
  EXPECT_EQ(r->estimate.reason, direct.reason);
  EXPECT_FALSE(worker.take_result().has_value());
  EXPECT_TRUE(worker.submit({estimator, 61.0, 7.5, true, 5678})) << "free again";
  ASSERT_TRUE(wait_for(done, 2));
  r = worker.take_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->now_ns, 5678);
  EXPECT_TRUE(r->speed_known);
}

TEST(FitWorker, StopsWithAFitQueuedOrRunning) {
  const wave::WaveEstimator estimator = estimator_with_a_wave();
  for (int i = 0; i < 5; ++i) {
    std::atomic<int> done{0};
    FitWorker worker([&] { ++done; });
    ASSERT_TRUE(worker.submit({estimator, 60.0, 0.0, false, 1}));
  }  // destroyed at once: joins without hanging
  SUCCEED();
}

}  // namespace
}  // namespace shipauto::wave_estimator
