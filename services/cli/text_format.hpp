#pragma once
// Number and message text shared by the command files.

#include <string>

namespace shipauto::cli {

// A number for messages: up to 15 significant digits, no trailing zeros ("0.1", "1e-06",
// "12.3456789012346").
std::string num15(double v);

// An argument's rule broken: "--beam-m: must be > 0, got -1".
std::string bad_value(const char* option, const std::string& rule, double got);

}  // namespace shipauto::cli
