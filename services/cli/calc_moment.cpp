#include "services/cli/calc_moment.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/core/angles.hpp"
#include "common/runtime/exit_codes.hpp"
#include "services/cli/text_format.hpp"
#include "services/stability_monitor/core/restoring_moment.hpp"

namespace shipauto::cli {

namespace {

std::string sci(double v) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(6) << v;
  return os.str();
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

stability::Hull hull_of(const MomentArgs& a) { return {a.length_m, a.beam_m, a.depth_m, a.draft_m}; }
stability::WaveProfile wave_of(const MomentArgs& a) {
  return {a.amplitude_m, a.wavelength_m, shipauto::deg_to_rad(a.phase_deg)};
}
stability::Water water_of(const MomentArgs& a) { return {a.density_kgpm3, a.gravity_mps2}; }

// Range [s_min, s_max] of sin φ over φ ∈ [p0, p0 + span], span ≥ 0.
void sin_range(double p0, double span, double& s_min, double& s_max) {
  if (span >= kTwoPi) {
    s_min = -1.0;
    s_max = 1.0;
    return;
  }
  const double a = shipauto::wrap_two_pi(p0);
  const double b = a + span;  // < 4π
  s_min = std::min(std::sin(a), std::sin(b));
  s_max = std::max(std::sin(a), std::sin(b));
  const auto crosses = [&](double extremum) {  // extremum ∈ [0, 2π): is it or +2π in [a, b]?
    return (a <= extremum && extremum <= b) || (a <= extremum + kTwoPi && extremum + kTwoPi <= b);
  };
  if (crosses(0.5 * kPi)) s_max = 1.0;
  if (crosses(1.5 * kPi)) s_min = -1.0;
}

}  // namespace

std::optional<std::string> validate(const MomentArgs& a) {
  const std::string positive = "must be a finite number > 0";
  if (!finite_positive(a.length_m)) return bad_value("--length", positive + " [m]", a.length_m);
  if (!finite_positive(a.beam_m)) return bad_value("--beam", positive + " [m]", a.beam_m);
  if (!finite_positive(a.depth_m)) return bad_value("--depth", positive + " [m]", a.depth_m);
  if (!finite_positive(a.draft_m)) return bad_value("--draft", positive + " [m]", a.draft_m);
  if (!(a.draft_m < a.depth_m))
    return bad_value("--draft", "must be less than --depth (" + num15(a.depth_m) + ")", a.draft_m);
  if (!(std::isfinite(a.heel_deg) && std::fabs(a.heel_deg) < 90.0))
    return bad_value("--heel-deg", "must be a finite number with |heel| < 90 [deg]", a.heel_deg);
  if (!(std::isfinite(a.amplitude_m) && a.amplitude_m >= 0.0))
    return bad_value("--amplitude", "must be a finite number >= 0 [m]", a.amplitude_m);
  if (!finite_positive(a.wavelength_m)) return bad_value("--wavelength", positive + " [m]", a.wavelength_m);
  if (!std::isfinite(a.phase_deg)) return bad_value("--phase-deg", "must be a finite number [deg]", a.phase_deg);
  if (!finite_positive(a.density_kgpm3)) return bad_value("--density", positive + " [kg/m^3]", a.density_kgpm3);
  if (!finite_positive(a.gravity_mps2)) return bad_value("--gravity", positive + " [m/s^2]", a.gravity_mps2);
  return std::nullopt;
}

std::vector<std::string> section_cases(const MomentArgs& a) {
  // Waterline at the centreline w = T + A s, s = sin(kx + Δ). With t = tan|θ| the case of a
  // section is decided by w alone (docs/MODELS.md section 1, y1 = (H − w)/t, y2 = −w/t):
  //   dry w ≤ −tB/2; side+bottom −tB/2 < w < tB/2 with w ≤ H − tB/2; both sides wet
  //   tB/2 ≤ w ≤ H − tB/2; side+deck H − tB/2 < w < H + tB/2 with w ≥ tB/2; deck+bottom
  //   H − tB/2 < w < tB/2; submerged w ≥ H + tB/2.
  const double t = std::tan(std::fabs(shipauto::deg_to_rad(a.heel_deg)));
  const double hb = 0.5 * t * a.beam_m;
  const double h = a.depth_m;
  const double k = kTwoPi / a.wavelength_m;
  double s_min = 0.0, s_max = 0.0;
  sin_range(shipauto::deg_to_rad(a.phase_deg), k * a.length_m, s_min, s_max);
  const double w_lo = a.draft_m + a.amplitude_m * s_min;
  const double w_hi = a.draft_m + a.amplitude_m * s_max;
  const double inf = HUGE_VAL;
  struct Region {
    const char* name;
    double lo, hi;  // the case holds for w in (lo, hi), closed ends as stated above
  };
  const Region regions[] = {
      {"both_sides_wet", hb, h - hb},
      {"side_deck", std::max(h - hb, hb), h + hb},
      {"side_bottom", -hb, std::min(hb, h - hb)},
      {"deck_bottom", h - hb, hb},
      {"dry", -inf, -hb},
      {"submerged", h + hb, inf},
  };
  std::vector<std::string> out;
  for (const Region& r : regions) {
    // A case that occupies a stretch of the hull has an overlap of positive length; with
    // A = 0 (one waterline for all sections) the closed test on the single w decides.
    const bool present =
        w_hi > w_lo ? std::max(r.lo, w_lo) < std::min(r.hi, w_hi) : (r.lo <= w_lo && w_lo <= r.hi && r.lo < r.hi);
    if (present) out.emplace_back(r.name);
  }
  return out;
}

int calc_moment(const MomentArgs& args, bool json, std::ostream& out, std::ostream& err) {
  if (const auto problem = validate(args)) {
    err << "shipauto calc moment: " << *problem << "\n";
    return runtime::kExitBadConfig;
  }
  const double heel_rad = shipauto::deg_to_rad(args.heel_deg);
  const double mx = stability::restoring_moment(hull_of(args), heel_rad, wave_of(args), water_of(args));
  if (!std::isfinite(mx)) {
    err << "shipauto calc moment: the model returned " << mx << " for valid inputs\n";
    return runtime::kExitRuntimeFailure;
  }
  const double mx_cos = mx * std::cos(heel_rad);
  const std::vector<std::string> cases = section_cases(args);
  if (json) {
    nlohmann::json j;
    j["restoring_moment_Nm"] = mx;
    j["restoring_moment_cos_heel_Nm"] = mx_cos;
    j["inputs"] = {
        {"length_m", args.length_m},         {"beam_m", args.beam_m},       {"depth_m", args.depth_m},
        {"draft_m", args.draft_m},           {"heel_deg", args.heel_deg},   {"amplitude_m", args.amplitude_m},
        {"wavelength_m", args.wavelength_m}, {"phase_deg", args.phase_deg}, {"density_kgpm3", args.density_kgpm3},
        {"gravity_mps2", args.gravity_mps2}};
    j["section_cases"] = cases;
    out << j.dump() << "\n";
    return runtime::kExitOk;
  }
  out << "M_x = " << sci(mx) << " N·m for L = " << num15(args.length_m) << " m, B = " << num15(args.beam_m)
      << " m, H = " << num15(args.depth_m) << " m, T = " << num15(args.draft_m) << " m, heel = " << num15(args.heel_deg)
      << " deg, A = " << num15(args.amplitude_m) << " m, lambda = " << num15(args.wavelength_m)
      << " m, Delta = " << num15(args.phase_deg) << " deg, rho = " << num15(args.density_kgpm3)
      << " kg/m^3, g = " << num15(args.gravity_mps2) << " m/s^2\n";
  out << "M_x·cos(heel) = " << sci(mx_cos)
      << " N·m (the reading that matches the paper's quoted totals, e.g. 7.8e7 N·m at 30 deg"
         " for its Table 1 ship)\n";
  out << "section cases along the hull:";
  for (const std::string& c : cases) out << ' ' << c;
  out << "\n";
  return runtime::kExitOk;
}

void add_calc_moment_command(CLI::App& calc, Action& action) {
  auto o = std::make_shared<MomentArgs>();
  auto json = std::make_shared<bool>(false);
  auto* cmd =
      calc.add_subcommand("moment", "restoring moment M_x [N·m] of a box hull heeled on a regular wave (seed 000)");
  cmd->add_option("--length", o->length_m, "hull length L [m]")->required();
  cmd->add_option("--beam", o->beam_m, "beam B [m]")->required();
  cmd->add_option("--depth", o->depth_m, "depth H, keel to deck [m]")->required();
  cmd->add_option("--draft", o->draft_m, "draft T [m], 0 < T < H")->required();
  cmd->add_option("--heel-deg", o->heel_deg, "heel θ [deg], starboard positive, |θ| < 90")->required();
  cmd->add_option("--amplitude", o->amplitude_m, "wave amplitude A [m], >= 0")->required();
  cmd->add_option("--wavelength", o->wavelength_m, "wavelength λ along the hull [m]")->required();
  cmd->add_option("--phase-deg", o->phase_deg, "wave phase Δ at the aft end x = 0 [deg]")->required();
  cmd->add_option("--density", o->density_kgpm3, "water density ρ [kg/m^3]")->capture_default_str();
  cmd->add_option("--gravity", o->gravity_mps2, "gravity g [m/s^2]")->capture_default_str();
  cmd->add_flag("--json", *json, "print one JSON object (full double precision)");
  cmd->callback([&action, o, json] { action = [o, json] { return calc_moment(*o, *json, std::cout, std::cerr); }; });
}

}  // namespace shipauto::cli
