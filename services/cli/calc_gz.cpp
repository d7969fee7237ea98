#include "services/cli/calc_gz.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/core/angles.hpp"
#include "common/runtime/exit_codes.hpp"
#include "services/cli/gnuplot.hpp"
#include "services/stability_monitor/core/loading_report.hpp"

namespace shipauto::cli {

namespace {

std::string num_g(double v, int digits = 6) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

struct Hull {
  std::optional<stability::HullForm> form;
  nlohmann::json description;
  std::string text;
};

Result<Hull> load_hull(const GzArgs& a) {
  const bool box_any = a.length_m || a.beam_m || a.depth_m;
  const bool box_all = a.length_m && a.beam_m && a.depth_m;
  Hull h;
  if (!a.offsets_path.empty()) {
    if (box_any) return Error{"--offsets: give either --offsets or the box's --length, --beam and --depth, not both"};
    if (std::filesystem::is_directory(a.offsets_path))
      return Error{"--offsets: '" + a.offsets_path + "' is a directory, not an offsets table"};
    std::ifstream in(a.offsets_path, std::ios::binary);
    if (!in) return Error{"--offsets: cannot read '" + a.offsets_path + "'"};
    std::ostringstream ss;
    ss << in.rdbuf();
    if (ss.str().size() > 16u * 1024u * 1024u)
      return Error{"--offsets: '" + a.offsets_path + "' is larger than 16 MiB"};
    auto form = stability::parse_offsets_csv(ss.str(), a.offsets_path);
    if (!form) return Error{form.error()};
    const auto& f = form.value();
    h.description = {{"type", "offsets"},
                     {"file", a.offsets_path},
                     {"stations", f.station_count()},
                     {"waterlines", f.waterline_count()},
                     {"length_m", f.length()},
                     {"depth_m", f.depth()},
                     {"symmetric_fore_aft", f.symmetric_fore_aft()}};
    h.text = "offsets " + a.offsets_path + " (" + std::to_string(f.station_count()) + " stations x " +
             std::to_string(f.waterline_count()) + " waterlines, length " + num_g(f.length()) + " m, depth " +
             num_g(f.depth()) + " m)";
    h.form = std::move(form).value();
    return h;
  }
  if (!box_all)
    return Error{"give the hull: --offsets FILE.csv, or a box with --length, --beam and --depth (missing: " +
                 std::string(!a.length_m ? "--length " : "") + (!a.beam_m ? "--beam " : "") +
                 (!a.depth_m ? "--depth" : "") + ")"};
  auto form = stability::make_box_hull(*a.length_m, *a.beam_m, *a.depth_m);
  if (!form) return Error{"box hull: " + form.error()};
  h.description = {{"type", "box"}, {"length_m", *a.length_m}, {"beam_m", *a.beam_m}, {"depth_m", *a.depth_m}};
  h.text = "box L = " + num_g(*a.length_m) + " m, B = " + num_g(*a.beam_m) + " m, D = " + num_g(*a.depth_m) + " m";
  h.form = std::move(form).value();
  return h;
}

const char* verdict(bool pass) { return pass ? "PASS" : "FAIL"; }

Result<bool> draw_figure(const std::string& path, const stability::HullForm& hull, const stability::LoadingInput& in,
                         const stability::LoadingReport& r, const std::string& title) {
  auto calm = stability::GzModel::create(hull, in.loading, in.water);
  if (!calm) return Error{calm.error()};
  std::ostringstream data;
  data << "$calm << EOD\n";
  stability::GzEvaluator ev(calm.value());
  for (int d = 0; d <= 90; ++d) data << d << " " << num_g(ev.gz(deg_to_rad(d)), 10) << "\n";
  data << "EOD\n";
  if (r.wave) {
    auto wm = stability::GzModel::create(hull, in.loading, in.water, r.wave->wave, stability::Balance::kHeave);
    if (!wm) return Error{wm.error()};
    stability::GzEvaluator wv(wm.value());
    data << "$wave << EOD\n";
    for (int d = 0; d <= 90; ++d) data << d << " " << num_g(wv.gz(deg_to_rad(d)), 10) << "\n";
    data << "EOD\n";
  }
  std::ostringstream label;
  for (const auto& c : r.criteria.general)
    label << c.name << " " << num_g(c.value, 4) << " (>= " << num_g(c.required, 3) << ") " << verdict(c.pass) << "\\n";
  const auto& w = r.criteria.weather;
  if (w.evaluated)
    label << "weather: a " << num_g(w.area_a_mrad, 4) << ", b " << num_g(w.area_b_mrad, 4) << ", theta0 "
          << num_g(w.theta0_deg, 3) << " deg " << verdict(w.pass) << "\\n";
  else
    label << "weather: not evaluated\\n";
  label << "IS Code 2008 Part A: " << verdict(r.criteria.pass);
  std::ostringstream gp;
  const std::filesystem::path png = std::filesystem::absolute(path);
  gp << "set terminal pngcairo size 1100,700 font 'DejaVu Sans,11'\n"
     << "set termoption noenhanced\n"
     << "set output '" << png.filename().string() << "'\n"
     << data.str() << "set title '" << title << "'\n"
     << "set xlabel 'heel (deg)'\nset ylabel 'GZ (m)'\nset grid\nset xrange [0:90]\nset xtics 10\n"
     << "set key top right\n"
     << "set arrow from 30, graph 0 to 30, graph 1 nohead dt 2 lc rgb '#888888'\n"
     << "set arrow from 40, graph 0 to 40, graph 1 nohead dt 2 lc rgb '#888888'\n"
     << "set arrow from graph 0, first 0 to graph 1, first 0 nohead lc rgb '#000000'\n";
  if (in.criteria.flooding_angle_deg)
    gp << "set arrow from " << *in.criteria.flooding_angle_deg << ", graph 0 to " << *in.criteria.flooding_angle_deg
       << ", graph 1 nohead dt 3 lc rgb '#cc0000'\n";
  gp << "set label 1 \"" << label.str() << "\" at graph 0.02, graph 0.97 left front font ',10'\n";
  gp << "set label 2 'GZmax " << num_g(r.summary.gz_max_m, 4) << " m' at " << r.summary.angle_gz_max_deg << ", "
     << r.summary.gz_max_m << " offset 0.5,0.8 front\n";
  gp << "plot $calm using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'GZ, calm water'";
  if (r.wave)
    gp << ", $wave using 1:2 with lines lw 2 lc rgb '#d62728' title 'GZ on the wave (lambda " +
              num_g(r.wave->wave.length_m, 4) + " m, H " + num_g(r.wave->wave.height_m, 3) + " m, phase " +
              num_g(rad_to_deg(r.wave->wave.phase_rad), 3) + " deg)'";
  if (w.evaluated)
    gp << ", " << w.lw1_m << " with lines dt 4 lc rgb '#2ca02c' title 'lw1 " << num_g(w.lw1_m, 3) << " m', " << w.lw2_m
       << " with lines dt 5 lc rgb '#ff7f0e' title 'lw2 " << num_g(w.lw2_m, 3) << " m'";
  gp << ", '+' using (" << r.summary.angle_gz_max_deg << "):(" << r.summary.gz_max_m
     << ") every ::0::0 with points pt 7 ps 1.3 lc rgb '#000000' notitle\n";
  std::string script_path = png.string();
  const auto dot = script_path.rfind('.');
  script_path = (dot == std::string::npos ? script_path : script_path.substr(0, dot)) + ".gp";
  return run_gnuplot(script_path, gp.str());
}

}  // namespace

int calc_gz(const GzArgs& a, bool json, std::ostream& out, std::ostream& err) {
  const char* me = "shipauto calc gz: ";
  const auto fail = [&](const std::string& msg) {
    err << me << msg << "\n";
    return runtime::kExitBadConfig;
  };
  auto hull = load_hull(a);
  if (!hull) return fail(hull.error());
  const stability::HullForm& form = *hull.value().form;
  if (!(std::isfinite(a.draft_m) && a.draft_m > form.keel_z() && a.draft_m < form.depth()))
    return fail("--draft: must be a finite number above the keel and below the depth (" + num_g(form.depth()) +
                " m), got " + num_g(a.draft_m));
  if (!std::isfinite(a.kg_m)) return fail("--kg: must be a finite number [m], got " + num_g(a.kg_m));
  if (!(std::isfinite(a.free_surface_m) && a.free_surface_m >= 0.0))
    return fail("--fsc: must be a finite number >= 0 [m], got " + num_g(a.free_surface_m));
  if (!(std::isfinite(a.density_kgpm3) && a.density_kgpm3 > 0.0)) return fail("--density: must be > 0 [kg/m^3]");
  if (!(std::isfinite(a.gravity_mps2) && a.gravity_mps2 > 0.0)) return fail("--gravity: must be > 0 [m/s^2]");
  if (a.flooding_angle_deg &&
      !(std::isfinite(*a.flooding_angle_deg) && *a.flooding_angle_deg > 0.0 && *a.flooding_angle_deg <= 90.0))
    return fail("--flooding-angle-deg: must be in (0, 90], got " + num_g(*a.flooding_angle_deg));
  auto heels = stability::parse_heel_range(a.heels);
  if (!heels) return fail("--heels: " + heels.error());
  const bool is_box = a.offsets_path.empty();
  if (!a.bilge.empty() && a.bilge != "sharp" && a.bilge != "round")
    return fail("--bilge: must be 'sharp' or 'round', got '" + a.bilge + "'");
  if (a.bilge == "sharp" && a.bilge_keel_area_m2 > 0.0)
    return fail("--bilge-keel-area: applies to round bilges (k from the table); sharp bilges take k = 0.7");
  if (!(std::isfinite(a.bilge_keel_area_m2) && a.bilge_keel_area_m2 >= 0.0))
    return fail("--bilge-keel-area: must be a finite number >= 0 [m^2]");
  if (a.wind_area_m2.has_value() != a.wind_lever_m.has_value())
    return fail(std::string(a.wind_area_m2 ? "--wind-lever" : "--wind-area") +
                ": the weather criterion needs both --wind-area and --wind-lever");
  if (a.wind_area_m2 && !(std::isfinite(*a.wind_area_m2) && *a.wind_area_m2 >= 0.0))
    return fail("--wind-area: must be a finite number >= 0 [m^2]");
  if (a.wind_lever_m && !(std::isfinite(*a.wind_lever_m) && *a.wind_lever_m >= 0.0))
    return fail("--wind-lever: must be a finite number >= 0 [m]");
  if (a.wave_length_m.has_value() != a.wave_height_m.has_value())
    return fail(std::string(a.wave_length_m ? "--wave-height" : "--wave-length") +
                ": a wave needs both --wave-length and --wave-height");
  if (a.wave_length_m && !(std::isfinite(*a.wave_length_m) && *a.wave_length_m > 0.0))
    return fail("--wave-length: must be a finite number > 0 [m]");
  if (a.wave_height_m && !(std::isfinite(*a.wave_height_m) && *a.wave_height_m >= 0.0))
    return fail("--wave-height: must be a finite number >= 0 [m] (crest to trough)");
  if (!std::isfinite(a.wave_phase_deg)) return fail("--wave-phase-deg: must be a finite number");

  stability::LoadingInput in;
  in.loading.draft_m = a.draft_m;
  in.loading.kg_m = a.kg_m;
  in.loading.free_surface_m = a.free_surface_m;
  in.loading.lcg_m = a.lcg_m;
  in.water = {a.density_kgpm3, a.gravity_mps2};
  in.heels_deg = heels.value();
  in.criteria.flooding_angle_deg = a.flooding_angle_deg;
  std::string windage_note;
  if (a.wind_area_m2) {
    stability::WeatherInput w;
    w.wind_area_m2 = *a.wind_area_m2;
    w.wind_lever_m = *a.wind_lever_m;
    w.bilge =
        (a.bilge.empty() ? is_box : a.bilge == "sharp") ? stability::BilgeType::kSharp : stability::BilgeType::kRound;
    w.bilge_keel_area_m2 = a.bilge_keel_area_m2;
    in.criteria.weather = w;
    windage_note = "windage as given";
  } else if (is_box) {
    in.criteria.weather = stability::box_weather_defaults(*a.length_m, *a.depth_m, a.draft_m);
    if (a.bilge == "round") {
      in.criteria.weather->bilge = stability::BilgeType::kRound;
      in.criteria.weather->bilge_keel_area_m2 = a.bilge_keel_area_m2;
    }
    windage_note = "box defaults: A = L(D - T), Z = D/2, no superstructure";
  } else {
    windage_note = "not evaluated: give --wind-area and --wind-lever for this hull";
  }
  if (a.wave_length_m)
    in.wave = stability::RegularWave{*a.wave_height_m, *a.wave_length_m, deg_to_rad(a.wave_phase_deg)};

  auto report = stability::assess_loading(form, in);
  if (!report) return fail(report.error());
  const stability::LoadingReport& r = report.value();
  const auto& u = r.upright;
  const auto& w = r.criteria.weather;
  const char* balance = r.balance == stability::Balance::kHeave ? "heave" : "heave_and_trim";

  if (json) {
    nlohmann::json j;
    j["hull"] = hull.value().description;
    j["loading"] = {
        {"draft_m", a.draft_m}, {"kg_m", a.kg_m}, {"free_surface_m", a.free_surface_m}, {"lcg_m", opt(a.lcg_m)}};
    j["balance"] = balance;
    j["volume_m3"] = u.volume_m3;
    j["displacement_t"] = u.displacement_t;
    j["kb_m"] = u.kb_m;
    j["bm_m"] = u.bm_m;
    j["km_m"] = u.km_m;
    j["gm_solid_m"] = u.gm_solid_m;
    j["gm_m"] = u.gm_m;
    j["lcb_m"] = u.lcb_m;
    j["waterplane_area_m2"] = u.waterplane_area_m2;
    j["lwl_m"] = u.lwl_m;
    j["bwl_m"] = u.bwl_m;
    j["block_coefficient"] = u.block_coefficient;
    j["gz_max_m"] = r.summary.gz_max_m;
    j["angle_gz_max_deg"] = r.summary.angle_gz_max_deg;
    j["deck_edge_immersion_deg"] = opt(r.summary.deck_edge_immersion_deg);
    j["vanishing_angle_deg"] = opt(r.summary.vanishing_angle_deg);
    j["loll_angle_deg"] = opt(r.summary.loll_angle_deg);
    j["curve"] = nlohmann::json::array();
    for (const auto& p : r.summary.curve) j["curve"].push_back({{"heel_deg", p.heel_deg}, {"gz_m", p.gz_m}});
    j["criteria"] = nlohmann::json::array();
    for (const auto& c : r.criteria.general)
      j["criteria"].push_back({{"name", c.name},
                               {"value", c.value},
                               {"required", c.required},
                               {"pass", c.pass},
                               {"unit", c.unit},
                               {"note", c.note}});
    j["general_pass"] = r.criteria.general_pass;
    j["weather"] = {{"evaluated", w.evaluated},
                    {"windage", windage_note},
                    {"lw1_m", w.lw1_m},
                    {"lw2_m", w.lw2_m},
                    {"theta0_deg", w.theta0_deg},
                    {"theta0_limit_deg", w.theta0_limit_deg},
                    {"theta1_deg", w.theta1_deg},
                    {"x1", w.x1},
                    {"x2", w.x2},
                    {"k", w.k},
                    {"s", w.s},
                    {"r", w.r},
                    {"og_m", w.og_m},
                    {"c", w.c},
                    {"roll_period_s", w.roll_period_s},
                    {"b_over_d", w.b_over_d},
                    {"block_coefficient", w.block_coefficient},
                    {"theta_c1_deg", w.theta_c1_deg},
                    {"theta_c_deg", opt(w.theta_c_deg)},
                    {"theta2_deg", w.theta2_deg},
                    {"area_a_mrad", w.area_a_mrad},
                    {"area_b_mrad", w.area_b_mrad},
                    {"pass", w.pass},
                    {"notes", w.notes}};
    j["pass"] = r.criteria.pass;
    if (r.wave) {
      nlohmann::json jw = {{"length_m", r.wave->wave.length_m}, {"height_m", r.wave->wave.height_m},
                           {"phase_deg", a.wave_phase_deg},     {"balance", "heave"},
                           {"gz_max_m", r.wave->gz_max_m},      {"angle_gz_max_deg", r.wave->angle_gz_max_deg}};
      jw["curve"] = nlohmann::json::array();
      for (const auto& p : r.wave->curve)
        jw["curve"].push_back(
            {{"heel_deg", p.heel_deg}, {"calm_gz_m", p.calm_gz_m}, {"gz_m", p.wave_gz_m}, {"loss_m", p.loss_m}});
      jw["areas"] = nlohmann::json::array();
      for (const auto& ar : r.wave->areas)
        jw["areas"].push_back(
            {{"name", ar.name}, {"calm_mrad", ar.calm_mrad}, {"wave_mrad", ar.wave_mrad}, {"loss_mrad", ar.loss_mrad}});
      j["wave"] = jw;
    }
    out << j.dump() << "\n";
  } else {
    out << "hull: " << hull.value().text << "\n";
    out << "loading: draft " << num_g(a.draft_m) << " m (even keel), KG " << num_g(a.kg_m) << " m, FSC "
        << num_g(a.free_surface_m) << " m; balance at each heel: " << balance << "\n";
    out << "upright: volume " << num_g(u.volume_m3, 8) << " m^3, displacement " << num_g(u.displacement_t, 8)
        << " t, KB " << num_g(u.kb_m) << " m, BM " << num_g(u.bm_m) << " m, KM " << num_g(u.km_m) << " m, GM "
        << num_g(u.gm_m) << " m (solid " << num_g(u.gm_solid_m) << " m), LCB " << num_g(u.lcb_m) << " m, CB "
        << num_g(u.block_coefficient) << "\n";
    out << "GZmax " << num_g(r.summary.gz_max_m) << " m at " << num_g(r.summary.angle_gz_max_deg, 4)
        << " deg; deck edge "
        << (r.summary.deck_edge_immersion_deg ? "immersed at " + num_g(*r.summary.deck_edge_immersion_deg, 4) + " deg"
                                              : std::string("dry to 90 deg"))
        << "; vanishing stability "
        << (r.summary.vanishing_angle_deg ? "at " + num_g(*r.summary.vanishing_angle_deg, 4) + " deg"
                                          : std::string("beyond 90 deg"));
    if (r.summary.loll_angle_deg)
      out << "; NEGATIVE GM: angle of loll " << num_g(*r.summary.loll_angle_deg, 4) << " deg";
    else if (u.gm_m <= 0.0)
      out << "; NEGATIVE GM: no positive GZ up to 90 deg";
    out << "\n  heel_deg      gz_m\n";
    for (const auto& p : r.summary.curve) {
      char line[64];
      std::snprintf(line, sizeof line, "  %8.2f  %8.4f\n", p.heel_deg, p.gz_m);
      out << line;
    }
    out << "2008 IS Code, Part A, 2.2 general criteria:\n";
    for (const auto& c : r.criteria.general) {
      char line[160];
      std::snprintf(line, sizeof line, "  %-13s %9.4f %-6s required >= %-6g %s  (%s)\n", c.name.c_str(), c.value,
                    c.unit.c_str(), c.required, verdict(c.pass), c.note.c_str());
      out << line;
    }
    out << "2.3 severe wind and rolling (" << windage_note << "):\n";
    if (in.criteria.weather) {
      out << "  lw1 " << num_g(w.lw1_m) << " m, lw2 " << num_g(w.lw2_m) << " m; B/d " << num_g(w.b_over_d) << " X1 "
          << num_g(w.x1) << ", CB " << num_g(w.block_coefficient) << " X2 " << num_g(w.x2) << ", k " << num_g(w.k)
          << ", OG " << num_g(w.og_m) << " m r " << num_g(w.r) << ", C " << num_g(w.c) << " T "
          << num_g(w.roll_period_s) << " s s " << num_g(w.s) << "\n";
      if (w.evaluated)
        out << "  theta0 " << num_g(w.theta0_deg, 5) << " deg (limit " << num_g(w.theta0_limit_deg, 4) << "), theta1 "
            << num_g(w.theta1_deg, 5) << " deg, lw2 meets GZ at " << num_g(w.theta_c1_deg, 5) << " deg"
            << (w.theta_c_deg ? " and " + num_g(*w.theta_c_deg, 5) + " deg" : std::string()) << ", theta2 "
            << num_g(w.theta2_deg, 4) << " deg; area a " << num_g(w.area_a_mrad) << " m·rad, area b "
            << num_g(w.area_b_mrad) << " m·rad: " << verdict(w.pass) << "\n";
    }
    for (const auto& n : w.notes) out << "  note: " << n << "\n";
    if (r.wave) {
      out << "on the wave (lambda " << num_g(r.wave->wave.length_m) << " m, H " << num_g(r.wave->wave.height_m)
          << " m, phase " << num_g(a.wave_phase_deg) << " deg: 0 crest amidships; heave balance): GZmax "
          << num_g(r.wave->gz_max_m) << " m at " << num_g(r.wave->angle_gz_max_deg, 4) << " deg\n";
      out << "  heel_deg   calm_gz   wave_gz    loss_m\n";
      for (const auto& p : r.wave->curve) {
        char line[80];
        std::snprintf(line, sizeof line, "  %8.2f  %8.4f  %8.4f  %8.4f\n", p.heel_deg, p.calm_gz_m, p.wave_gz_m,
                      p.loss_m);
        out << line;
      }
      for (const auto& ar : r.wave->areas)
        out << "  " << ar.name << ": calm " << num_g(ar.calm_mrad) << ", on the wave " << num_g(ar.wave_mrad)
            << " m·rad, lost " << num_g(ar.loss_mrad) << "\n";
    }
    out << "verdict (2008 IS Code Part A 2.2 and 2.3): " << verdict(r.criteria.pass) << "\n";
  }
  if (!a.figure_path.empty()) {
    const std::string title =
        hull.value().text + ", T " + num_g(a.draft_m) + " m, KG " + num_g(a.kg_m) + " m, GM " + num_g(u.gm_m, 4) + " m";
    const auto drawn = draw_figure(a.figure_path, form, in, r, title);
    if (!drawn) {
      err << me << "--figure: " << drawn.error() << "\n";
      return runtime::kExitRuntimeFailure;
    }
    if (!json) out << "figure: " << a.figure_path << "\n";
  }
  return runtime::kExitOk;
}

void add_calc_gz_command(CLI::App& calc, Action& action) {
  auto o = std::make_shared<GzArgs>();
  auto json = std::make_shared<bool>(false);
  auto* cmd = calc.add_subcommand(
      "gz", "hydrostatics, GZ curve and 2008 IS Code criteria of a loading condition (box or offsets hull)");
  cmd->add_option("--length", o->length_m, "box hull length L [m]");
  cmd->add_option("--beam", o->beam_m, "box hull beam B [m]");
  cmd->add_option("--depth", o->depth_m, "box hull depth D, keel to deck [m]");
  cmd->add_option("--offsets", o->offsets_path, "offsets table CSV: station_x_m,waterline_z_m,half_breadth_m")
      ->type_name("FILE");
  cmd->add_option("--draft", o->draft_m, "even-keel draft T [m]")->required();
  cmd->add_option("--kg", o->kg_m, "KG, centre of gravity above the keel [m]")->required();
  cmd->add_option("--fsc", o->free_surface_m, "free-surface correction to GM [m]")->capture_default_str();
  cmd->add_option("--lcg", o->lcg_m, "LCG from the aft end [m] (default: the upright LCB, even keel)");
  cmd->add_option("--heels", o->heels, "curve heels A:STEP:B [deg]")->capture_default_str();
  cmd->add_option("--flooding-angle-deg", o->flooding_angle_deg, "θf: heel at which unprotected openings immerse");
  cmd->add_option("--wind-area", o->wind_area_m2, "weather criterion: lateral windage area A [m^2]");
  cmd->add_option("--wind-lever", o->wind_lever_m, "weather criterion: lever Z, centre of A to half draft [m]");
  cmd->add_option("--bilge", o->bilge, "sharp (k = 0.7; default for the box) or round (default for offsets)");
  cmd->add_option("--bilge-keel-area", o->bilge_keel_area_m2, "total bilge keel area Ak [m^2] (round bilge)");
  cmd->add_option("--wave-length", o->wave_length_m, "also on a regular wave of this length λ [m]");
  cmd->add_option("--wave-height", o->wave_height_m, "the wave's height H, crest to trough [m]");
  cmd->add_option("--wave-phase-deg", o->wave_phase_deg, "0: crest amidships, 180: trough amidships")
      ->capture_default_str();
  cmd->add_option("--density", o->density_kgpm3, "water density ρ [kg/m^3]")->capture_default_str();
  cmd->add_option("--gravity", o->gravity_mps2, "gravity g [m/s^2]")->capture_default_str();
  cmd->add_option("--figure", o->figure_path, "draw the curve with the criteria (PNG)")->type_name("FILE.png");
  cmd->add_flag("--json", *json, "print one JSON object (full double precision)");
  cmd->callback([&action, o, json] { action = [o, json] { return calc_gz(*o, *json, std::cout, std::cerr); }; });
}

}  // namespace shipauto::cli
