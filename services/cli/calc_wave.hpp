#pragma once
// `shipauto calc wave`: the wave estimator (services/wave_estimator/core) run offline over a
// CSV of elevation samples (format: wave_csv.hpp), printing the estimate at the file's last
// time as text or JSON.

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <limits>
#include <string>

#include "services/cli/command.hpp"
#include "services/cli/wave_csv.hpp"
#include "services/wave_estimator/core/wave_estimator.hpp"

namespace shipauto::cli {

struct WaveArgs {
  std::string input;                                            // CSV file
  double speed_mps = std::numeric_limits<double>::quiet_NaN();  // ship speed through the water, required
  double wave_heading_deg = 0;     // assumed q (wave FROM, rel. to the bow) for one sensor / a line
  double aft_end_forward_m = -50;  // x of the hull's aft end: the phase is referred to it
  bool json = false;
};

// Largest accepted --speed-mps [m/s] (the wave estimator service drops faster OwnShipState).
inline constexpr double kMaxSpeedMps = 50;

// Empty if the arguments (not the file) are usable, otherwise why not.
std::string check_wave_args(const WaveArgs& args);

// The estimator as calc wave runs it: the sensors of the file, a window covering the whole
// file, every row added, estimate() at the last time. Precondition: csv has no error and
// at least one row.
wave::Estimate estimate_wave_csv(const WaveCsv& csv, const WaveArgs& args);

// The command: 0 with the estimate on out (whatever its status), 2 with
// "FILE:LINE: message" (or an argument message) on err for bad arguments or input,
// 1 when the output cannot be written.
int calc_wave(const WaveArgs& args, std::ostream& out, std::ostream& err);

// Registers `wave` under `calc` (the `shipauto calc` subcommand).
void add_calc_wave_command(CLI::App& calc, Action& action);

}  // namespace shipauto::cli
