#pragma once
// The one mapping between the estimator core's wave::Status and the IDL's
// shipauto::WaveEstimateStatus, and the one name of a published status: wave::to_string()
// (INITIALIZING, TRACKING, AMBIGUOUS, LOST), which `shipauto watch`, `echo` and `export`
// print. Header-only, so that a user needs no library beyond the core and the IDL.

#include <cstdint>
#include <optional>
#include <string>

#include "services/wave_estimator/core/wave_estimator.hpp"
#include "shipauto_idl/WaveEstimate.h"

namespace shipauto::wave_estimator {

inline shipauto::WaveEstimateStatus to_idl(wave::Status status) {
  switch (status) {
    case wave::Status::kInitializing: return shipauto::WAVE_INITIALIZING;
    case wave::Status::kTracking: return shipauto::WAVE_TRACKING;
    case wave::Status::kAmbiguous: return shipauto::WAVE_AMBIGUOUS;
    case wave::Status::kLost: return shipauto::WAVE_LOST;
  }
  return shipauto::WAVE_LOST;
}

// nullopt for a value outside the IDL enum (a foreign or newer writer, a damaged recording).
[[nodiscard]] inline std::optional<wave::Status> from_idl(shipauto::WaveEstimateStatus status) {
  switch (status) {
    case shipauto::WAVE_INITIALIZING: return wave::Status::kInitializing;
    case shipauto::WAVE_TRACKING: return wave::Status::kTracking;
    case shipauto::WAVE_AMBIGUOUS: return wave::Status::kAmbiguous;
    case shipauto::WAVE_LOST: return wave::Status::kLost;
  }
  return std::nullopt;
}

// wave::to_string of the status; for a value outside the enum its number ("7").
inline std::string status_name(shipauto::WaveEstimateStatus status) {
  if (const auto core = from_idl(status)) return wave::to_string(*core);
  return std::to_string(static_cast<std::uint32_t>(status));
}

}  // namespace shipauto::wave_estimator
