#pragma once
// Regular-wave estimator from hull-mounted elevation sensors (docs/MODELS.md section 3).
//
// Hull frame: xi forward, eta to starboard (m), from the ship's reference point. In that
// frame a regular deep-water wave met at relative heading q (wave FROM, relative to the
// bow, clockwise; 0 = head seas, pi/2 = from starboard, pi = following) reads
//   zeta(xi, eta, t) = A sin(omega_e t + k cos(q) xi + k sin(q) eta + phi),
//   omega_e = sqrt(g k) + k V cos(q)   (signed: negative when the ship overtakes the waves).
// The estimate's phase is the one the stability model wants: Delta(t) = omega_e t +
// k cos(q) xi_aft + phi, so that the profile along the hull from the aft end is
// sin(k cos(q) x + Delta) and Delta advances at omega_e.
//
// Method (per estimate(), over the sliding window):
//  1. all sensors jointly: one tone of common encounter frequency, per-sensor amplitude,
//     phase and mean offset (coarse periodogram scan + variable-projection Gauss-Newton;
//     uneven sampling and gaps are fine) -- see tone_fit.hpp;
//  2. n >= 3 non-collinear sensors: wave vector (k cos q, k sin q) from the phases by
//     weighted least squares, lambda = 2 pi / |k|, q = atan2 -- no dispersion assumption.
//     Sensor spacing >= lambda/2 makes several wave vectors fit the wrapped phases
//     (aliasing); they are all found (wave_vector.hpp) and the deep-water dispersion check
//     omega^2 = g k, omega = omega_e - k V cos(q), chooses among them, which the reason says;
//     if it cannot, the status is AMBIGUOUS. With a unique wave vector, a failed check
//     lowers the quality and says why;
//  3. one sensor or a collinear array: k from omega_e = sqrt(g k) + k V cos(q) with q from
//     the settings (dispersion.hpp); several roots (following seas) give AMBIGUOUS with
//     all of them, never a silent choice.
// Accuracy: step 1 is the maximum-likelihood tone fit, at the Cramer-Rao bound for white
// noise at moderate SNR; the direction accuracy then scales as phase noise / baseline, so
// long baselines in both axes are what make it precise (aliasing is handled as above).

#include <cstddef>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace shipauto::wave {

struct SensorGeometry {
  std::string id;
  double forward_m;    // xi of the measured surface point
  double starboard_m;  // eta
};

enum class Status {
  kInitializing,  // not yet enough data in the window (fewer than min_cycles encounter cycles)
  kTracking,      // a unique estimate
  kAmbiguous,     // several (or no) wavelengths fit; see candidate_wavelengths_m and reason
  kLost,          // no samples, stale samples, or no usable fit (reason says which)
};

const char* to_string(Status status);

struct EstimatorSettings {
  double window_s = 60;
  double min_cycles = 3;    // INITIALIZING until the window holds this many encounter cycles
  double min_period_s = 2;  // search band of the encounter period [s]
  double max_period_s = 30;
  double stale_after_s = 3;  // a sensor whose newest sample is older is ignored; LOST if all are
  double gravity_mps2 = 9.81;
  double aft_end_forward_m = -50;           // xi_aft: forward coordinate of the hull's aft end
  double assumed_relative_heading_rad = 0;  // q used with one sensor / a collinear array
  // Plausible wavelengths: the wave-vector search region and the accepted dispersion roots.
  double min_wavelength_m = 20;
  double max_wavelength_m = 1500;
  double dispersion_tolerance = 0.2;  // check passes if |omega^2 / (g k) - 1| <= this
  // Aliased wave vectors (several fit the phases): the dispersion check picks one only if
  // the runner-up's |ln(omega^2 / (g k))| is larger by at least this; else AMBIGUOUS.
  double alias_dispersion_margin = 0.05;
  std::size_t min_samples_per_sensor = 8;
};

// Empty if the settings and geometry are usable, otherwise why not (the estimator then
// reports LOST with this reason).
[[nodiscard]] std::optional<std::string> check_configuration(const EstimatorSettings& settings,
                                                             const std::vector<SensorGeometry>& sensors);

struct Estimate {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  Status status = Status::kLost;
  // NaN (kUnknown) where unknown, e.g. the wavelength-dependent values when AMBIGUOUS.
  double amplitude_m = kUnknown;
  double wavelength_m = kUnknown;
  double wave_period_s = kUnknown;         // intrinsic (Earth-frame) period 2 pi / omega
  double encounter_period_s = kUnknown;    // 2 pi / |omega_e|, > 0
  double celerity_mps = kUnknown;          // omega / k
  double relative_heading_rad = kUnknown;  // q in [0, 2 pi) (measured, or the assumed one)
  double phase_rad = kUnknown;             // Delta at t_now at the aft end, centreline, [0, 2 pi)
  double quality = 0;                      // [0, 1]: explained variance x phase coherence, lowered by failed checks
  std::string reason;                      // why the status/quality is what it is
  std::vector<double> candidate_wavelengths_m;  // AMBIGUOUS: all roots / aliases, ascending
  // Additions to the interface of the brief:
  double encounter_frequency_radps = kUnknown;  // signed omega_e; Delta advances at this rate
  bool heading_measured = false;                // true: q from the array; false: q assumed from settings
  std::size_t sensors_used = 0;
};

class WaveEstimator {
 public:
  WaveEstimator(EstimatorSettings settings, std::vector<SensorGeometry> sensors);

  // false (and nothing stored) for an unknown sensor index, non-finite values, or time
  // going backwards for that sensor (equal times are accepted). Samples older than
  // window_s + stale_after_s before the newest one of that sensor are dropped.
  bool add_sample(std::size_t sensor_index, double t_s, double elevation_m);

  // Estimate from the samples in (t_now_s - window_s, t_now_s]; speed_mps is the ship's
  // speed through the water (used for the dispersion relation). Cost: a few ms for
  // 4 sensors x 600 samples.
  Estimate estimate(double t_now_s, double speed_mps) const;

  const EstimatorSettings& settings() const { return settings_; }
  const std::vector<SensorGeometry>& sensors() const { return sensors_; }

 private:
  struct Sample {
    double t_s;
    double elevation_m;
  };
  EstimatorSettings settings_;
  std::vector<SensorGeometry> sensors_;
  std::optional<std::string> config_error_;
  std::vector<std::deque<Sample>> samples_;
};

}  // namespace shipauto::wave
