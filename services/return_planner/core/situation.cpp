#include "services/return_planner/core/situation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "common/core/angles.hpp"

namespace shipauto::planner {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kBoundaryEpsDeg = 1e-9;  // closed arcs are widened by this for rounding
constexpr double kOnTrackM = 1e-3;

using CC = CourseCondition;
using SC = SpeedCondition;

constexpr PairedManeuver M(int own, int target) { return PairedManeuver{own, target}; }

const char* const kG4Note =
    "G4: printed Tr_v = 2, Tr_c = 1 read as column-swapped (mirror image of G2; own ship "
    "turning to its side q_v is type 1): used Tr_v = 1, Tr_c = 2";
const char* const kG5Note =
    "G5 and G6 have identical conditions; first match in table order returns G5 (both "
    "ships type 1, the fastest return)";
const char* const kG6Note = "G6: same conditions as G5, which comes first: never returned";
const char* const kG7Note =
    "G7: printed M(-,+) repeats G8; read as M(-,-) (mirror image of G5, and the printed "
    "Tr_c = 1 needs the target to turn to its side q_c = -1); G7 and G8 have identical "
    "conditions, first match returns G7 (both ships type 1)";
const char* const kG8Note = "G8: same conditions as G7, which comes first: never returned";

// Table 1 of seed 001, in the paper's order. Arcs in degrees; see situation.hpp.
const std::array<Table1Row, 18> kTable1{{
    {1, 1, -1, CC::kDeltaKArc, 0, 90, 90, 180, SC::kAny, M(1, -1), 1, 1, M(1, -1), 1, 1, ""},
    {2, 1, -1, CC::kAny, 0, 0, 90, 180, SC::kAny, M(1, 1), 1, 2, M(1, 1), 1, 2, ""},
    {3, -1, 1, CC::kDeltaKArc, 270, 360, 180, 270, SC::kAny, M(-1, 1), 1, 1, M(-1, 1), 1, 1, ""},
    {4, -1, 1, CC::kAny, 0, 0, 180, 270, SC::kAny, M(-1, -1), 2, 1, M(-1, -1), 1, 2, kG4Note},
    {5, 1, 1, CC::kAny, 0, 0, 90, 270, SC::kAny, M(1, 1), 1, 1, M(1, 1), 1, 1, kG5Note},
    {6, 1, 1, CC::kAny, 0, 0, 90, 270, SC::kAny, M(1, -1), 1, 2, M(1, -1), 1, 2, kG6Note},
    {7, -1, -1, CC::kAny, 0, 0, 90, 270, SC::kAny, M(-1, 1), 1, 1, M(-1, -1), 1, 1, kG7Note},
    {8, -1, -1, CC::kAny, 0, 0, 90, 270, SC::kAny, M(-1, 1), 1, 2, M(-1, 1), 1, 2, kG8Note},
    {9, 0, 1, CC::kTargetCourseMinMax, 0, 0, 90, 180, SC::kOwnFaster, M(0, 1), 0, 1, M(0, 1), 0, 1, ""},
    {10, 0, 1, CC::kAny, 0, 0, 90, 180, SC::kOwnNotFaster, M(0, 1), 0, 1, M(0, 1), 0, 1, ""},
    {11, 0, 1, CC::kTargetCourseMaxMin, 0, 0, 180, 270, SC::kOwnFaster, M(0, 1), 0, 1, M(0, 1), 0, 1, ""},
    {12, 0, -1, CC::kTargetCourseMinMax, 0, 0, 180, 270, SC::kOwnFaster, M(0, -1), 0, 1, M(0, -1), 0, 1, ""},
    {13, 0, -1, CC::kAny, 0, 0, 180, 270, SC::kOwnNotFaster, M(0, -1), 0, 1, M(0, -1), 0, 1, ""},
    {14, 1, 0, CC::kOwnCourseMinMax, 0, 0, 90, 180, SC::kTargetFaster, M(1, 0), 1, 0, M(1, 0), 1, 0, ""},
    {15, 1, 0, CC::kAny, 0, 0, 90, 180, SC::kTargetNotFaster, M(1, 0), 1, 0, M(1, 0), 1, 0, ""},
    {16, 1, 0, CC::kOwnCourseMaxMin, 0, 0, 180, 270, SC::kTargetFaster, M(1, 0), 1, 0, M(1, 0), 1, 0, ""},
    {17, -1, 0, CC::kOwnCourseMinMax, 0, 0, 180, 270, SC::kTargetFaster, M(-1, 0), 1, 0, M(-1, 0), 1, 0, ""},
    {18, -1, 0, CC::kAny, 0, 0, 180, 270, SC::kTargetNotFaster, M(-1, 0), 1, 0, M(-1, 0), 1, 0, ""},
}};

// x on the closed clockwise arc from lo to hi (degrees, any representatives).
bool on_arc(double x, double lo, double hi) {
  const double len = hi - lo >= 360.0 ? 360.0 : wrap_360(hi - lo);
  const double d = wrap_360(x - lo);
  return d <= len + kBoundaryEpsDeg || d >= 360.0 - kBoundaryEpsDeg;
}

std::string fmt_deg(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string sign_text(int q) { return q > 0 ? "+1" : (q < 0 ? "-1" : "0"); }

struct Derived {
  double kv_deg, kc_deg, dk_deg, gamma_deg, vv, vc;
};

// Empty if the row's conditions hold; otherwise the first that does not.
std::string failed_condition(const Table1Row& r, const Derived& d) {
  switch (r.speed) {
    case SC::kAny: break;
    case SC::kOwnFaster:
      if (!(d.vv > d.vc)) return "needs Vv > Vc";
      break;
    case SC::kOwnNotFaster:
      if (!(d.vv <= d.vc)) return "needs Vv <= Vc";
      break;
    case SC::kTargetFaster:
      if (!(d.vc > d.vv)) return "needs Vc > Vv";
      break;
    case SC::kTargetNotFaster:
      if (!(d.vc <= d.vv)) return "needs Vc <= Vv";
      break;
  }
  if (!on_arc(d.gamma_deg, r.gamma_lo_deg, r.gamma_hi_deg)) {
    return "needs gamma in [" + fmt_deg(r.gamma_lo_deg) + ", " + fmt_deg(r.gamma_hi_deg) + "] deg";
  }
  switch (r.course) {
    case CC::kAny: break;
    case CC::kDeltaKArc:
      if (!on_arc(d.dk_deg, r.dk_lo_deg, r.dk_hi_deg)) {
        return "needs dK in [" + fmt_deg(r.dk_lo_deg) + ", " + fmt_deg(r.dk_hi_deg) + "] deg";
      }
      break;
    case CC::kTargetCourseMinMax:
    case CC::kTargetCourseMaxMin: {
      // K_cmin = Kv + arccos ρ, K_cmax = Kv − arccos ρ, ρ = Vc/Vv < 1 (the row has Vv > Vc).
      const double a = rad_to_deg(std::acos(d.vc / d.vv));
      const double kmin = d.kv_deg + a;
      const double kmax = d.kv_deg - a;
      const bool min_max = r.course == CC::kTargetCourseMinMax;
      if (min_max ? !on_arc(d.kc_deg, kmin, kmax) : !on_arc(d.kc_deg, kmax, kmin)) {
        return std::string("needs Kc in ") + (min_max ? "[Kc_min, Kc_max] = [" : "[Kc_max, Kc_min] = [") +
               fmt_deg(wrap_360(min_max ? kmin : kmax)) + ", " + fmt_deg(wrap_360(min_max ? kmax : kmin)) + "] deg";
      }
      break;
    }
    case CC::kOwnCourseMinMax:
    case CC::kOwnCourseMaxMin: {
      // K_vmin = Kc + arccos(Vv/Vc), K_vmax = Kc − arccos(Vv/Vc) (the row has Vc > Vv).
      const double a = rad_to_deg(std::acos(d.vv / d.vc));
      const double kmin = d.kc_deg + a;
      const double kmax = d.kc_deg - a;
      const bool min_max = r.course == CC::kOwnCourseMinMax;
      if (min_max ? !on_arc(d.kv_deg, kmin, kmax) : !on_arc(d.kv_deg, kmax, kmin)) {
        return std::string("needs Kv in ") + (min_max ? "[Kv_min, Kv_max] = [" : "[Kv_max, Kv_min] = [") +
               fmt_deg(wrap_360(min_max ? kmin : kmax)) + ", " + fmt_deg(wrap_360(min_max ? kmax : kmin)) + "] deg";
      }
      break;
    }
  }
  return {};
}

Situation classify_rows(const SituationInput& in);

Situation unclassified(const std::string& why, double dk_deg, double gamma_deg) {
  Situation s;
  s.reason = why;
  s.delta_k_deg = dk_deg;
  s.gamma_deg = gamma_deg;
  return s;
}

}  // namespace

bool operator==(const PairedManeuver& a, const PairedManeuver& b) { return a.own == b.own && a.target == b.target; }

std::string maneuver_name(const PairedManeuver& m) {
  auto c = [](int s) { return s > 0 ? '+' : (s < 0 ? '-' : '0'); };
  return std::string("M(") + c(m.own) + "," + c(m.target) + ")";
}

const std::array<Table1Row, 18>& table1() { return kTable1; }

int trajectory_type_for(int q, int turn) {
  if (turn == 0) return 0;
  return turn == q ? 1 : 2;
}

int side_from_offset(double offset_m) {
  if (!(std::fabs(offset_m) > kOnTrackM)) return 0;  // also NaN → 0 (callers check finiteness)
  return offset_m > 0.0 ? -1 : 1;
}

std::string to_string(const Situation& s) {
  return s.classified ? "G" + std::to_string(s.g) : "unclassified: " + s.reason;
}

Situation classify_situation(const SituationInput& in) {
  Situation s = classify_rows(in);
  s.q_v = in.q_v;
  s.q_c = in.q_c;
  return s;
}

namespace {
Situation classify_rows(const SituationInput& in) {
  const bool finite = std::isfinite(in.own_course_rad) && std::isfinite(in.target_course_rad) &&
                      std::isfinite(in.own_speed_mps) && std::isfinite(in.target_speed_mps);
  const double dk_deg = finite ? wrap_360(rad_to_deg(in.own_course_rad - in.target_course_rad)) : kNaN;
  const double gamma_deg = std::isfinite(in.gamma_rad) ? wrap_360(rad_to_deg(in.gamma_rad)) : kNaN;
  auto valid_q = [](int q) { return q >= -1 && q <= 1; };
  if (!valid_q(in.q_v) || !valid_q(in.q_c)) {
    return unclassified("q_v and q_c must be -1, 0 or +1", dk_deg, gamma_deg);
  }
  if (!finite) return unclassified("courses and speeds must be finite", dk_deg, gamma_deg);
  if (in.own_speed_mps < 0.0 || in.target_speed_mps < 0.0) {
    return unclassified("speeds must be >= 0", dk_deg, gamma_deg);
  }
  if (in.q_v == 0 && in.q_c == 0) {
    return unclassified(
        "both ships on their programmed tracks (q_v = q_c = 0): no paired manoeuvre "
        "(M(0,0) is excluded by the paper)",
        dk_deg, gamma_deg);
  }
  if (!std::isfinite(gamma_deg)) {
    return unclassified("relative bearing gamma undefined (target at own ship's position)", dk_deg, gamma_deg);
  }
  const Derived d{wrap_360(rad_to_deg(in.own_course_rad)),
                  wrap_360(rad_to_deg(in.target_course_rad)),
                  dk_deg,
                  gamma_deg,
                  in.own_speed_mps,
                  in.target_speed_mps};
  Situation out;
  std::string why;
  for (const Table1Row& r : kTable1) {
    if (r.q_v != in.q_v || r.q_c != in.q_c) continue;
    const std::string failed = failed_condition(r, d);
    if (!failed.empty()) {
      if (!out.classified) why += (why.empty() ? "" : "; ") + ("G" + std::to_string(r.g) + " " + failed);
      continue;
    }
    if (out.classified) {
      out.also_matching.push_back(r.g);
      continue;
    }
    out.classified = true;
    out.g = r.g;
    out.maneuver = r.maneuver;
    out.own_type = r.tr_v;
    out.target_type = r.tr_c;
    out.note = r.note;
  }
  if (!out.classified) {
    return unclassified("no row of Table 1 for q_v = " + sign_text(in.q_v) + ", q_c = " + sign_text(in.q_c) +
                            ", dK = " + fmt_deg(dk_deg) + " deg, gamma = " + fmt_deg(gamma_deg) +
                            " deg, Vv = " + fmt_deg(d.vv) + " m/s, Vc = " + fmt_deg(d.vc) + " m/s (" + why + ")",
                        dk_deg, gamma_deg);
  }
  out.delta_k_deg = dk_deg;
  out.gamma_deg = gamma_deg;
  return out;
}
}  // namespace

SituationInput make_situation_input(const ShipState& own, int q_v, const ShipState& target, int q_c) {
  SituationInput in;
  in.q_v = q_v;
  in.q_c = q_c;
  in.own_course_rad = own.course_rad;
  in.target_course_rad = target.course_rad;
  in.own_speed_mps = own.speed_mps;
  in.target_speed_mps = target.speed_mps;
  const double dx = target.x_m - own.x_m;
  const double dy = target.y_m - own.y_m;
  in.gamma_rad = (dx == 0.0 && dy == 0.0) || !std::isfinite(dx) || !std::isfinite(dy)
                     ? kNaN
                     : wrap_two_pi(std::atan2(dx, dy) - own.course_rad);
  return in;
}

std::size_t situation_target_index(const ShipState& own, const std::vector<ShipState>& targets) {
  std::size_t best = targets.size();
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const RelativeMotion m = relative_motion(own, targets[i]);
    const double range = std::hypot(targets[i].x_m - own.x_m, targets[i].y_m - own.y_m);
    double d = m.defined && m.tcpa_s >= 0.0 ? m.dcpa_m : range;
    if (std::isnan(d)) d = std::numeric_limits<double>::infinity();
    if (best == targets.size() || d < best_d) {
      best = i;
      best_d = d;
    }
  }
  return best;
}

}  // namespace shipauto::planner
