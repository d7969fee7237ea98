#pragma once

#include <array>
#include <string>

#include "services/web/core/store.hpp"

namespace shipauto::web {

// When a role's latest sample counts as stale: older than `stale_after_s[role]` (0: never by
// age, e.g. a ProgrammedTrack written once), or its writer is no longer alive.
struct DisplaySettings {
  std::string vessel_id = "own";
  std::array<double, kRoleCount> stale_after_s{3, 3, 5, 2, 0, 10, 2, 10};  // by Role
};

struct RoleState {
  bool present = false;
  bool stale = false;
  double age_s = 0;
};

// Age and staleness of one latest sample at `now_ns`.
RoleState role_state(const std::optional<Latest>& latest, bool writer_alive, double stale_after_s, SteadyNs now_ns);

// The document of GET /api/state and of every /events message (one line, no newline):
//   {"version":N,"vessel_id":"own","stale":["plan",...],"missing":["criteria",...],
//    "stability":{"age_s":0.1,"stale":false,"writer_alive":true,"count":12,"sample":{...}} | null,
//    ... "targets":{"<id>":{"age_s":..,"stale":..,"count":..,"sample":{..},"info":{..} | null}},
//    "untracked_targets":{"<id>":{"age_s":..,"stale":..,"count":..,"sample":{..}}},  (a TargetInfo, no TargetTrack)
//    "history":{"age_s":[..],"heel_deg":[..],"moment_Nm":[..],"moment_min_Nm":[..],
//               "reduction_pct":[..],"level":[..]}}
// Ages are seconds before `now_ns` (history ages too, oldest first). A target's "info" is its
// TargetInfo, stale by the targets' stale_after_s; an optional role (role_optional) is never
// listed as missing.
std::string render_state(const Snapshot& snapshot, const DisplaySettings& settings, SteadyNs now_ns);

// `text` as a JSON string literal, quoted and escaped (control characters as \u00XX).
std::string json_string(const std::string& text);
// A finite number in the shortest form that reads back as the same double; null if not finite.
std::string json_number(double v);

}  // namespace shipauto::web
