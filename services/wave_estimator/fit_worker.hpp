#pragma once
// The periodic fit (WaveEstimator::estimate, a few ms) on a thread of its own, on a copy of
// the estimator taken by the node under its loop's lock: the loop, and in the input-driven
// mode the listener that processes samples at once, are not held for the fit. One fit at a
// time; the node picks the result up in its next on_wake (`on_done` wakes the loop).

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "common/core/time.hpp"
#include "services/wave_estimator/core/wave_estimator.hpp"

namespace shipauto::wave_estimator {

class FitWorker {
 public:
  struct Job {
    wave::WaveEstimator estimator;  // a copy: the samples as they were at the tick
    double t_model_s;               // fit time, model seconds
    double speed_mps;
    bool speed_known;  // false: no OwnShipState yet, speed_mps is 0
    StampNs now_ns;    // the tick's UTC time, which the estimate refers to
  };
  struct Result {
    wave::Estimate estimate;
    bool speed_known;
    StampNs now_ns;
  };

  explicit FitWorker(std::function<void()> on_done);
  ~FitWorker();  // waits for a running fit, then stops
  FitWorker(const FitWorker&) = delete;
  FitWorker& operator=(const FitWorker&) = delete;

  // False (nothing queued) while the previous fit has not been taken with take_result().
  bool submit(Job job);
  std::optional<Result> take_result();

 private:
  void run();

  std::function<void()> on_done_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Job> job_;
  std::optional<Result> result_;
  bool busy_ = false;  // from submit() until take_result() returned the result
  bool stop_ = false;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace shipauto::wave_estimator
