#pragma once
// `shipauto calc moment`: the restoring moment M_x of a box hull heeled on a regular wave
// (seed 000; docs/MODELS.md section 1), computed by the closed-form model in
// services/stability_monitor/core/restoring_moment.hpp.
//
// Prints M_x as defined [N·m] and M_x·cosθ, the reading that reproduces the paper's quoted
// totals (3.0e7, 7.8e7, 9.2e7 N·m for the Table 1 ship at θ = 10°, 30°, 60°).

#include <CLI/CLI.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "services/cli/command.hpp"

namespace shipauto::cli {

// Inputs as given on the command line: metres, degrees, SI.
struct MomentArgs {
  double length_m = 0.0;          // --length L > 0
  double beam_m = 0.0;            // --beam B > 0
  double depth_m = 0.0;           // --depth H > 0 (keel to deck)
  double draft_m = 0.0;           // --draft T, 0 < T < H
  double heel_deg = 0.0;          // --heel-deg θ, |θ| < 90, starboard positive
  double amplitude_m = 0.0;       // --amplitude A ≥ 0
  double wavelength_m = 0.0;      // --wavelength λ > 0, as met along the hull
  double phase_deg = 0.0;         // --phase-deg Δ at the aft end x = 0, any finite value
  double density_kgpm3 = 1025.0;  // --density ρ > 0
  double gravity_mps2 = 9.81;     // --gravity g > 0
};

// Empty if usable; otherwise one message naming the option, e.g.
// "--draft: must be less than --depth (10), got 12". Checked in the order of the options.
[[nodiscard]] std::optional<std::string> validate(const MomentArgs& args);

// Section cases (docs/MODELS.md section 1) met somewhere along x ∈ [0, L], in a fixed order:
// "both_sides_wet" (eq. 5), "side_deck" (eq. 10), "side_bottom" (eq. 16), "deck_bottom"
// (eq. 23), "dry", "submerged". Judged at |θ| (port heel mirrors the sides). Exact (from
// the range of sin(kx + Δ) over the hull), no sampling. Precondition: validate(args) empty.
std::vector<std::string> section_cases(const MomentArgs& args);

// Validates, computes and prints. Text: one line with the inputs and M_x, one with
// M_x·cosθ, one with the section cases. JSON (one object, doubles round-trip):
// restoring_moment_Nm, restoring_moment_cos_heel_Nm, inputs{...}, section_cases[...].
// Returns 0, or kExitBadConfig (2) with the message on `err` if validate() fails, or 1 if
// the model returns a non-finite value.
int calc_moment(const MomentArgs& args, bool json, std::ostream& out, std::ostream& err);

// Registers `moment` under `calc` (the `shipauto calc` parent); every option is required
// except --density and --gravity. CLI11 reports missing or unparsable options (main maps
// CLI::ParseError to exit 2); value ranges are checked by the action.
void add_calc_moment_command(CLI::App& calc, Action& action);

}  // namespace shipauto::cli
