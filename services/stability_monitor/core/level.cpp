#include "services/stability_monitor/core/level.hpp"

namespace shipauto::stability {

const char* to_string(Level level) {
  switch (level) {
    case Level::kNormal: return "NORMAL";
    case Level::kCaution: return "CAUTION";
    case Level::kWarning: return "WARNING";
    case Level::kAlarm: return "ALARM";
  }
  return "UNKNOWN";
}

}  // namespace shipauto::stability
