#pragma once
// Figure of one return plan: own ship's and the targets' simulated tracks with the
// programmed track(s), the turn points t_bn, t_bk, t_kn, t_kk and the closest approach.
// Used by `shipauto calc plan --figure DIR` and by `shipauto figures`.

#include <string>

#include "common/core/result.hpp"
#include "services/cli/calc_plan.hpp"

namespace shipauto::cli {

struct PlanFigureFiles {
  std::string csv;     // <out_dir>/<stem>.csv: the trace (write_trace_csv columns)
  std::string script;  // <out_dir>/<stem>.gp: the gnuplot script (rerun with `gnuplot stem.gp`)
  std::string png;     // <out_dir>/<stem>.png
};

// Plans `scenario` (plan_scenario), traces the plan over the horizon and draws it (PNG,
// 1000×800, x m east / y m north, equal scales, titled with the scenario name, the chosen
// type, K_b, min L and L_d). Creates out_dir. Error: no admissible plan (nothing to draw),
// a file cannot be written, or gnuplot is missing or fails.
Result<PlanFigureFiles> write_plan_figure(const std::string& out_dir, const Scenario& scenario,
                                          const std::string& stem = "plan");

// The same from a scenario file; throws config::ConfigError if the file has problems.
Result<PlanFigureFiles> write_plan_figure_from_file(const std::string& out_dir, const std::string& scenario_file,
                                                    const std::string& stem = "plan");

}  // namespace shipauto::cli
