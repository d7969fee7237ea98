#pragma once
// CLI11's Range lets NaN through (every comparison with NaN is false): `watch --period nan`
// then ran forever. Options that take a floating-point number add this check before Range.

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace shipauto::cli {

inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value)) return "not a number: " + text;
        return std::isfinite(value) ? std::string() : "must be a finite number, got " + text;
      },
      "", "FINITE");
}

}  // namespace shipauto::cli
