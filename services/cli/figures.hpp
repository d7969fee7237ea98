#pragma once
// `shipauto figures --out DIR`: CSV data, gnuplot scripts and PNG plots that reproduce
// computational experiments of the seed papers. Each kind of figure is one writer function
// below; the command runs them in turn, so a new figure is one more call in
// figures_command().

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "services/cli/command.hpp"

namespace shipauto::cli {

struct FiguresOptions {
  std::string out_dir;  // --out, created if missing
};

// Seed 000's computational experiment for its Table 1 ship (L=100, B=13, H=10, T=4 m):
//   fig5_moment_along_length  M_x accumulated over [0, x], y1(x), y2(x); θ = 10°, 30°, 60°
//   fig6_moment_vs_heel       M_x(θ) for A = 0, 2, 4 m (λ = 100 m)
//   fig7_moment_vs_phase      M_x(Δ) for θ = 10°, 30°, 60° at λ = L (flat), 1.5 L, 3 L
//   fig8_moment_vs_wavelength M_x(λ) at θ = 10°, Δ = 0° and 90°, with the calm value
// each as .csv (SI units, degrees, in the column names), .gp (rerun with `gnuplot FILE.gp`
// in `out_dir`) and .png, showing M_x as defined and M_x·cosθ (the paper's reading).
// `out_dir` must exist. Prints one progress line per figure on `progress` and appends the
// paths written to `files`. Error: a file cannot be written or gnuplot fails (the CSVs
// written so far stay).
Result<bool> write_stability_figures(const std::string& out_dir, std::ostream& progress,
                                     std::vector<std::string>& files);

// Creates out_dir, runs the figure writers, lists the files on `out`. Returns 0, or 1 with
// a message on `err` naming the directory or file that failed.
int figures_command(const FiguresOptions& options, std::ostream& out, std::ostream& err);

// Registers `figures --out DIR` on `app` (the top-level shipauto app).
void add_figures_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
