#pragma once
// The stability level and its one name table (pure: no DDS, no YAML).
//
// These names are what the monitor logs and what `shipauto watch`, `echo` and `export` print
// (through services/stability_monitor/level_idl.hpp, the one mapping to the IDL enum).

#include <array>

namespace shipauto::stability {

enum class Level { kNormal, kCaution, kWarning, kAlarm };  // ordered: worse is larger

inline constexpr std::array<Level, 4> kAllLevels{Level::kNormal, Level::kCaution, Level::kWarning, Level::kAlarm};

// "NORMAL", "CAUTION", "WARNING", "ALARM" ("UNKNOWN" for a value outside the enum).
const char* to_string(Level level);

}  // namespace shipauto::stability
