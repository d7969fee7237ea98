#include "services/stability_monitor/level_idl.hpp"

#include <cstdint>

namespace shipauto::stability_monitor {

shipauto::StabilityLevel to_idl(stability::Level level) {
  switch (level) {
    case stability::Level::kNormal: return shipauto::STABILITY_NORMAL;
    case stability::Level::kCaution: return shipauto::STABILITY_CAUTION;
    case stability::Level::kWarning: return shipauto::STABILITY_WARNING;
    case stability::Level::kAlarm: return shipauto::STABILITY_ALARM;
  }
  return shipauto::STABILITY_ALARM;  // not a declared Level: the safe side
}

std::optional<stability::Level> from_idl(shipauto::StabilityLevel level) {
  switch (level) {
    case shipauto::STABILITY_NORMAL: return stability::Level::kNormal;
    case shipauto::STABILITY_CAUTION: return stability::Level::kCaution;
    case shipauto::STABILITY_WARNING: return stability::Level::kWarning;
    case shipauto::STABILITY_ALARM: return stability::Level::kAlarm;
  }
  return std::nullopt;
}

std::string level_name(shipauto::StabilityLevel level) {
  if (const auto core = from_idl(level)) return stability::to_string(*core);
  return std::to_string(static_cast<std::uint32_t>(level));
}

}  // namespace shipauto::stability_monitor
