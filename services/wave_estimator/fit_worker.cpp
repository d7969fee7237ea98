#include "services/wave_estimator/fit_worker.hpp"

#include <exception>
#include <string>

namespace shipauto::wave_estimator {

FitWorker::FitWorker(std::function<void()> on_done) : on_done_(std::move(on_done)), thread_([this] { run(); }) {}

FitWorker::~FitWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

bool FitWorker::submit(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) return false;
    busy_ = true;
    job_.emplace(std::move(job));
  }
  cv_.notify_one();
  return true;
}

std::optional<FitWorker::Result> FitWorker::take_result() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!result_) return std::nullopt;
  std::optional<Result> r = std::move(result_);
  result_.reset();
  busy_ = false;
  return r;
}

void FitWorker::run() {
  for (;;) {
    std::optional<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || job_.has_value(); });
      if (stop_) return;
      job = std::move(job_);
      job_.reset();
    }
    Result r{{}, job->speed_known, job->now_ns};
    try {
      r.estimate = job->estimator.estimate(job->t_model_s, job->speed_mps);
    } catch (const std::exception& e) {
      r.estimate = wave::Estimate{};
      r.estimate.status = wave::Status::kLost;
      r.estimate.reason = std::string("the fit failed: ") + e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      result_.emplace(std::move(r));
    }
    on_done_();
  }
}

}  // namespace shipauto::wave_estimator
