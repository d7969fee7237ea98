// FitWorker: the periodic fit on its own thread gives exactly what the estimator gives on
// the loop thread, one fit at a time, and stops cleanly with a fit running or queued. The
// tests wait on the worker's own callback (no sleeps) and hold it at a gate to see the
// destructor wait for a running fit.

#include "services/wave_estimator/fit_worker.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "tests/support/eventually.hpp"

namespace shipauto::wave_estimator {
namespace {

using namespace std::chrono_literals;

wave::WaveEstimator estimator_with_a_wave() {
  const std::vector<wave::SensorGeometry> sensors{
      {"bow", 40, 0}, {"forward", 30, 0}, {"aft-port", -40, -6}, {"aft-starboard", -40, 6}};
  wave::WaveEstimator e(wave::EstimatorSettings{}, sensors);
  const double k = 2 * M_PI / 150.0, omega = std::sqrt(9.81 * k), q = 60.0 * M_PI / 180.0;
  for (int i = 0; i < 600; ++i) {
    const double t = 0.1 * i;
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      const double z =
          3.0 * std::sin(omega * t + k * std::cos(q) * sensors[s].forward_m + k * std::sin(q) * sensors[s].starboard_m);
      e.add_sample(s, t, z);
    }
  }
  return e;
}

// The worker's on_done: a gate it passes (counting the calls), closed when a test holds the
// worker inside its callback.
using Done = test::Gate;

TEST(FitWorker, GivesWhatTheEstimatorGivesOneFitAtATime) {
  const wave::WaveEstimator estimator = estimator_with_a_wave();
  const wave::Estimate direct = estimator.estimate(60.0, 0.0);
  ASSERT_EQ(direct.status, wave::Status::kTracking) << direct.reason;

  Done done;
  FitWorker worker([&] { done.pass(); });
  EXPECT_FALSE(worker.take_result().has_value());
  ASSERT_TRUE(worker.submit({estimator, 60.0, 0.0, false, 1234}));
  EXPECT_FALSE(worker.submit({estimator, 61.0, 0.0, false, 5678})) << "one fit at a time";
  ASSERT_TRUE(done.wait_arrived(1));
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
  ASSERT_TRUE(done.wait_arrived(2));
  r = worker.take_result();
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->now_ns, 5678);
  EXPECT_TRUE(r->speed_known);
}

TEST(FitWorker, DestructionWaitsForTheRunningFitAndItsCallback) {
  const wave::WaveEstimator estimator = estimator_with_a_wave();
  Done done;
  done.close();  // the worker will be held inside on_done, its fit finished
  auto worker = std::make_unique<FitWorker>([&] { done.pass(); });
  ASSERT_TRUE(worker->submit({estimator, 60.0, 0.0, false, 1}));
  ASSERT_TRUE(done.wait_arrived(1));
  std::atomic<bool> destroyed{false};
  std::thread destroyer([&] {
    worker.reset();
    destroyed = true;
  });
  // The worker thread is inside on_done: the destructor cannot have returned, whatever the
  // scheduling, since it joins that thread.
  EXPECT_FALSE(destroyed.load());
  done.open();
  destroyer.join();
  EXPECT_TRUE(destroyed.load());
  EXPECT_EQ(done.arrived(), 1);
}

TEST(FitWorker, DestructionRightAfterSubmitJoinsAndCallsBackAtMostOnce) {
  const wave::WaveEstimator estimator = estimator_with_a_wave();
  for (int i = 0; i < 5; ++i) {
    Done done;
    {
      FitWorker worker([&] { done.pass(); });
      ASSERT_TRUE(worker.submit({estimator, 60.0, 0.0, false, 1}));
    }  // the fit queued or running: the destructor runs it to its end or drops it, and joins
    const int calls = done.arrived();
    EXPECT_LE(calls, 1);
    // No callback after the destructor returned (the worker thread is joined): the count is final.
    EXPECT_EQ(done.arrived(), calls);
  }
}

}  // namespace
}  // namespace shipauto::wave_estimator
