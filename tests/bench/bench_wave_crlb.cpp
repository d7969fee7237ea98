// Wave estimator benchmark: accuracy against the Cramer-Rao bound and CPU cost.
//
// 1. Monte Carlo (fixed seed) of the encounter-frequency and amplitude errors of
//    WaveEstimator::estimate() for ONE sensor, N = 600 samples at Ts = 0.1 s (10 Hz), at
//    SNR eta = A^2 / (2 sigma^2) of 10 and 20 dB. The bounds (docs/MODELS.md section 3) for one
//    real tone in white noise:
//      var(omega) >= 12 / (eta N (N^2 - 1) Ts^2)  [rad^2/s^2],   var(A) >= 2 sigma^2 / N.
//    Printed: RMSE / sqrt(CRLB); goal <= 1.5 (<= 1.2 excellent). Each trial draws its own
//    phase and encounter frequency (0.8..1.4 rad/s) so that no grid alignment flatters it.
// 2. CPU time per estimate() with 1 and 4 sensors x 600 samples, as a ratio to a baseline
//    measured in the same run and interleaved with it: the plain linear least-squares fit of
//    a sinusoid at the KNOWN frequency (a sin + b cos + c, 3x3 normal equations) over the same
//    samples. Shared, noisy machines make absolute times meaningless; the ratio is the
//    median over batches. Thread CPU time (CLOCK_THREAD_CPUTIME_ID).
//
// Plain program; exit code 0 if both frequency ratios meet the goal, else 1.
// Build: g++ -std=c++17 -O2 -I. -I/usr/include/eigen3 services/wave_estimator/core/*.cpp
//        tests/bench/bench_wave_crlb.cpp -o bench_wave

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "services/wave_estimator/core/wave_estimator.hpp"

namespace {

using shipauto::wave::Estimate;
using shipauto::wave::EstimatorSettings;
using shipauto::wave::SensorGeometry;
using shipauto::wave::Status;
using shipauto::wave::WaveEstimator;

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = 600;         // samples per sensor
constexpr double kTs = 0.1;     // sample interval [s]
constexpr int kTrials = 400;    // per SNR; the RMSE itself then scatters by ~ 1/sqrt(2 x 400) = 3.5 %
constexpr double kA = 2.0;      // amplitude [m]
constexpr double kSpeed = 5.0;  // ship speed [m/s], only for the dispersion step
constexpr unsigned kSeed = 20240601;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

EstimatorSettings settings_60s() {
  EstimatorSettings s;  // defaults otherwise: min_cycles 3, band 2..30 s, head seas assumed
  s.window_s = 60;      // (t_now - 60, t_now] holds all 600 samples at t = 0 .. 59.9 s
  return s;
}

struct Accuracy {
  double rmse_w = 0, bias_w = 0, rmse_a = 0, crlb_w = 0, crlb_a = 0;
  int failures = 0;  // no finite encounter period
};

Accuracy monte_carlo(double snr_db) {
  const double eta = std::pow(10.0, snr_db / 10.0);
  const double sigma = kA / std::sqrt(2.0 * eta);
  std::mt19937 rng(kSeed + static_cast<unsigned>(snr_db));
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> phase(0.0, 2 * kPi), omega(0.8, 1.4);
  double se_w = 0, sum_w = 0, se_a = 0;
  int used = 0;
  Accuracy r;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double w = omega(rng), ph = phase(rng);
    WaveEstimator est(settings_60s(), {{"radar", 0.0, 0.0}});
    for (int j = 0; j < kN; ++j) est.add_sample(0, j * kTs, kA * std::sin(w * j * kTs + ph) + noise(rng));
    const Estimate e = est.estimate((kN - 1) * kTs, kSpeed);
    if (!std::isfinite(e.encounter_period_s) || !std::isfinite(e.amplitude_m)) {
      ++r.failures;
    } else {
      const double err = 2 * kPi / e.encounter_period_s - w;
      se_w += err * err;
      sum_w += err;
      se_a += (e.amplitude_m - kA) * (e.amplitude_m - kA);
      ++used;
    }
    if ((trial + 1) % 100 == 0) std::fprintf(stderr, "  %4.0f dB: %d/%d trials\n", snr_db, trial + 1, kTrials);
  }
  r.rmse_w = std::sqrt(se_w / std::max(1, used));
  r.bias_w = sum_w / std::max(1, used);
  r.rmse_a = std::sqrt(se_a / std::max(1, used));
  r.crlb_w = 12.0 / (eta * kN * (static_cast<double>(kN) * kN - 1.0) * kTs * kTs);
  r.crlb_a = 2.0 * sigma * sigma / kN;
  return r;
}

// Baseline: least-squares a sin(w t) + b cos(w t) + c at the known w over n samples
// (normal equations, Cramer's rule). Returns a so the work cannot be dropped.
double known_frequency_fit(const std::vector<double>& t, const std::vector<double>& y, double w) {
  double ss = 0, cc = 0, sc = 0, s1 = 0, c1 = 0, n = 0, ys = 0, yc = 0, y1 = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s = std::sin(w * t[i]), c = std::cos(w * t[i]);
    ss += s * s, cc += c * c, sc += s * c, s1 += s, c1 += c, n += 1;
    ys += y[i] * s, yc += y[i] * c, y1 += y[i];
  }
  const double det = ss * (cc * n - c1 * c1) - sc * (sc * n - c1 * s1) + s1 * (sc * c1 - cc * s1);
  const double det_a = ys * (cc * n - c1 * c1) - sc * (yc * n - c1 * y1) + s1 * (yc * c1 - cc * y1);
  return det_a / det;
}

struct Cost {
  double estimate_ms = 0, baseline_us = 0, ratio = 0;
};

Cost measure_cost(const std::vector<SensorGeometry>& sensors) {
  // A regular head sea (lambda 100 m, V 5 m/s) at 20 dB, as in service.
  const double k = 2 * kPi / 100.0, w = std::sqrt(9.81 * k) + k * kSpeed;
  std::mt19937 rng(kSeed);
  std::normal_distribution<double> noise(0.0, kA / std::sqrt(2.0 * 100.0));
  WaveEstimator est(settings_60s(), sensors);
  std::vector<std::vector<double>> ts(sensors.size()), ys(sensors.size());
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    for (int j = 0; j < kN; ++j) {
      const double t = j * kTs;
      const double z = kA * std::sin(w * t + k * sensors[i].forward_m + 0.3) + noise(rng);
      est.add_sample(i, t, z);
      ts[i].push_back(t);
      ys[i].push_back(z);
    }
  }
  constexpr int kBatches = 15, kEstimatesPerBatch = 10, kBaselinesPerBatch = 400;
  std::vector<double> est_s, base_s, ratios;
  volatile double sink = 0;
  for (int b = 0; b < kBatches; ++b) {
    double t0 = thread_cpu_s();
    for (int r = 0; r < kBaselinesPerBatch; ++r)
      for (std::size_t i = 0; i < sensors.size(); ++i) sink = sink + known_frequency_fit(ts[i], ys[i], w);
    const double base = (thread_cpu_s() - t0) / kBaselinesPerBatch;
    t0 = thread_cpu_s();
    for (int r = 0; r < kEstimatesPerBatch; ++r) sink = sink + est.estimate((kN - 1) * kTs, kSpeed).amplitude_m;
    const double one = (thread_cpu_s() - t0) / kEstimatesPerBatch;
    est_s.push_back(one);
    base_s.push_back(base);
    ratios.push_back(one / base);
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return {1e3 * median(est_s), 1e6 * median(base_s), median(ratios)};
}

}  // namespace

int main() {
  std::printf(
      "Wave estimator vs the Cramer-Rao bound: one sensor, N = %d samples, Ts = %.1f s, "
      "%d trials per SNR, seed %u\n",
      kN, kTs, kTrials, kSeed);
  std::fprintf(stderr, "Monte Carlo ...\n");
  const double snrs[] = {10.0, 20.0};
  Accuracy acc[2];
  for (int i = 0; i < 2; ++i) acc[i] = monte_carlo(snrs[i]);
  std::fprintf(stderr, "CPU time ...\n");
  const Cost cost1 = measure_cost({{"radar", 0.0, 0.0}});
  const Cost cost4 = measure_cost({{"bow", 40, 0}, {"forward", 30, 0}, {"aft_port", -40, -6}, {"aft_stbd", -40, 6}});

  std::printf(
      "\n| SNR | sqrt(CRLB) w [rad/s] | RMSE w [rad/s] | bias w [rad/s] | RMSE/sqrt(CRLB) w | "
      "sqrt(2s^2/N) A [m] | RMSE A [m] | RMSE/bound A | failed |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  bool ok = true;
  for (int i = 0; i < 2; ++i) {
    const Accuracy& a = acc[i];
    const double rw = a.rmse_w / std::sqrt(a.crlb_w), ra = a.rmse_a / std::sqrt(a.crlb_a);
    ok = ok && rw <= 1.5 && a.failures == 0;
    std::printf("| %.0f dB | %.3e | %.3e | %+.1e | **%.2f** | %.4f | %.4f | %.2f | %d |\n", snrs[i],
                std::sqrt(a.crlb_w), a.rmse_w, a.bias_w, rw, std::sqrt(a.crlb_a), a.rmse_a, ra, a.failures);
  }
  std::printf("\nGoal RMSE/sqrt(CRLB) of the encounter frequency <= 1.5 (<= 1.2 excellent): %s\n",
              ok ? "met" : "NOT MET");

  std::printf("\n| estimate() | CPU per call [ms] | baseline: known-frequency LS fit, same samples [us] | ratio |\n");
  std::printf("|---|---|---|---|\n");
  std::printf("| 1 sensor x %d | %.3f | %.2f | %.0f |\n", kN, cost1.estimate_ms, cost1.baseline_us, cost1.ratio);
  std::printf("| 4 sensors x %d | %.3f | %.2f | %.0f |\n", kN, cost4.estimate_ms, cost4.baseline_us, cost4.ratio);
  std::printf("(ratio: median over batches of estimate() time / baseline time, both measured in this run)\n");
  return ok ? 0 : 1;
}
