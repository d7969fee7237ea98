#pragma once

#include <string>

#include "common/core/result.hpp"

namespace shipauto::cli {

// Writes `script` to `script_path` (kept beside the figure so a reader can rerun it with
// `gnuplot FILE.gp`) and runs gnuplot on it. The script sets its own terminal and output
// (e.g. `set terminal pngcairo size 1000,700; set output 'fig5.png'`); it runs in the
// script's directory. Error: gnuplot missing (package gnuplot-nox) or its message.
Result<bool> run_gnuplot(const std::string& script_path, const std::string& script);

}  // namespace shipauto::cli
