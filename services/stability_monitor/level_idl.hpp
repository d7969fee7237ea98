#pragma once
// The one mapping between the core's stability::Level and the IDL's shipauto::StabilityLevel,
// and the one name of a published level. The monitor (logs, status line) and the CLI
// (`shipauto watch`, `echo`, `export`) all print level_name(), i.e. stability::to_string():
// NORMAL, CAUTION, WARNING, ALARM.

#include <optional>
#include <string>

#include "services/stability_monitor/core/level.hpp"
#include "shipauto_idl/StabilityStatus.h"

namespace shipauto::stability_monitor {

shipauto::StabilityLevel to_idl(stability::Level level);

// nullopt for a value outside the IDL enum (a sample of a foreign or newer writer, a damaged
// recording).
[[nodiscard]] std::optional<stability::Level> from_idl(shipauto::StabilityLevel level);

// stability::to_string of the level; for a value outside the enum its number ("7").
std::string level_name(shipauto::StabilityLevel level);

}  // namespace shipauto::stability_monitor
