#include "services/cli/plan_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "common/core/angles.hpp"
#include "services/cli/gnuplot.hpp"

namespace shipauto::cli {

namespace {

std::string num10(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// gnuplot single-quoted string (no enhanced text processing is used).
std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// The sample nearest to time t.
const planner::TraceSample& at_time(const std::vector<planner::TraceSample>& tr, double t) {
  std::size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const double d = std::fabs(tr[i].t_s - t);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return tr[best];
}

// Segment of the straight track covering the along-track extent of the points, +10 %.
void track_segment(const planner::Track& track, const std::vector<std::pair<double, double>>& pts, std::ostream& out) {
  const double ux = std::sin(track.course_rad);
  const double uy = std::cos(track.course_rad);
  double lo = 0.0;
  double hi = 0.0;
  for (const auto& p : pts) {
    const double s = (p.first - track.x_m) * ux + (p.second - track.y_m) * uy;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  const double pad = 0.1 * (hi - lo) + 100.0;
  lo -= pad;
  hi += pad;
  out << num10(track.x_m + lo * ux) << "," << num10(track.y_m + lo * uy) << "\n"
      << num10(track.x_m + hi * ux) << "," << num10(track.y_m + hi * uy) << "\n";
}

const char* const kTargetColours[] = {"#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2"};

}  // namespace

Result<PlanFigureFiles> write_plan_figure(const std::string& out_dir, const Scenario& sc, const std::string& stem) {
  const planner::Plan plan = plan_scenario(sc);
  if (!plan.ok) return Error{"no plan to draw for " + sc.file + ": " + plan.reason};
  const auto trace = planner::trace_plan(sc.own, sc.track, sc.target_states(), sc.settings, plan);
  if (trace.empty()) return Error{"no trace for " + sc.file};
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Error{"cannot create " + out_dir + ": " + ec.message()};
  PlanFigureFiles files;
  const std::filesystem::path dir(out_dir);
  files.csv = (dir / (stem + ".csv")).string();
  files.script = (dir / (stem + ".gp")).string();
  files.png = (dir / (stem + ".png")).string();
  const std::string bad = write_trace_csv(files.csv, sc, trace);
  if (!bad.empty()) return Error{bad};

  std::vector<std::pair<double, double>> pts;
  for (const auto& s : trace) {
    pts.emplace_back(s.x_m, s.y_m);
    for (const auto& t : s.targets) pts.emplace_back(t.x_m, t.y_m);
  }

  // Equal scales on a box shaped like the plot area (about 1.3 : 1), so that a long narrow
  // picture (tracks along one axis) still fills the figure.
  double x_lo = pts.front().first, x_hi = x_lo, y_lo = pts.front().second, y_hi = y_lo;
  for (const auto& p : pts) {
    x_lo = std::min(x_lo, p.first);
    x_hi = std::max(x_hi, p.first);
    y_lo = std::min(y_lo, p.second);
    y_hi = std::max(y_hi, p.second);
  }
  {
    constexpr double kAspect = 1.3;
    const double w = std::max({x_hi - x_lo, (y_hi - y_lo) * kAspect, 200.0}) * 1.08;
    const double h = w / kAspect;
    const double cx = 0.5 * (x_lo + x_hi);
    const double cy = 0.5 * (y_lo + y_hi);
    x_lo = cx - 0.5 * w;
    x_hi = cx + 0.5 * w;
    y_lo = cy - 0.5 * h;
    y_hi = cy + 0.5 * h;
  }

  std::ostringstream gp;
  const std::string csv_file = stem + ".csv";
  const std::string png_file = stem + ".png";
  std::string title = sc.name + " - plan: type " + std::to_string(plan.trajectory_type);
  if (plan.trajectory_type == 3) {
    title += " (hold " + num10(plan.t_bn_s) + " s, " + std::to_string(plan.iterations) + " iterations)";
  }
  title += ", K_b = " + num10(std::round(rad_to_deg(plan.return_course_rad) * 10) / 10) + " deg, min L = " +
           (std::isfinite(plan.min_distance_m) ? num10(std::round(plan.min_distance_m)) + " m" : std::string("-")) +
           " (L_d = " + num10(plan.safe_distance_m) + " m)";
  if (plan.situation_details.classified) {
    title += ", Table 1: " + plan.situation + " " + plan.paired_maneuver;
  }
  gp << "# shipauto calc plan --figure: " << sc.file << "\n"
     << "set terminal pngcairo size 1000,800 noenhanced font 'Sans,10'\n"
     << "set output " << gp_quote(png_file) << "\n"
     << "set datafile separator ','\n"
     << "set title " << gp_quote(title) << "\n"
     << "set xlabel 'x, m east'\n"
     << "set ylabel 'y, m north'\n"
     << "set size ratio -1\n"
     << "set clip two\n"  // the track segments may start and end outside the view
     << "set xrange [" << num10(x_lo) << ":" << num10(x_hi) << "]\n"
     << "set yrange [" << num10(y_lo) << ":" << num10(y_hi) << "]\n"
     << "set grid\n"
     << "set key outside below\n";
  gp << "$track << EOD\n";
  track_segment(sc.track, pts, gp);
  gp << "EOD\n";
  for (std::size_t i = 0; i < sc.targets.size(); ++i) {
    if (!sc.targets[i].track) continue;
    gp << "$ttrack" << i << " << EOD\n";
    track_segment(*sc.targets[i].track, pts, gp);
    gp << "EOD\n";
  }
  // Own ship at the plan's times (nearest samples; the CSV step is time_step_s).
  gp << "$events << EOD\n";
  const std::pair<const char*, double> events[] = {
      {"t_bn", plan.t_bn_s}, {"t_bk", plan.t_bk_s}, {"t_kn", plan.t_kn_s}, {"t_kk", plan.t_kk_s}};
  for (const auto& e : events) {
    const auto& s = at_time(trace, e.second);
    gp << num10(s.x_m) << "," << num10(s.y_m) << "," << e.first << "=" << num10(std::round(e.second)) << " s\n";
  }
  gp << "EOD\n";
  // Closest approach: own ship and the nearest target at min L.
  bool has_min = std::isfinite(plan.min_distance_time_s) && !sc.targets.empty();
  if (has_min) {
    const auto& s = at_time(trace, plan.min_distance_time_s);
    std::size_t k = 0;
    double kd = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < s.targets.size(); ++i) {
      const double d = std::hypot(s.targets[i].x_m - s.x_m, s.targets[i].y_m - s.y_m);
      if (d < kd) {
        kd = d;
        k = i;
      }
    }
    gp << "$minl << EOD\n"
       << num10(s.x_m) << "," << num10(s.y_m) << "\n"
       << num10(s.targets[k].x_m) << "," << num10(s.targets[k].y_m) << "\n"
       << "EOD\n";
  }
  gp << "$start << EOD\n" << num10(sc.own.x_m) << "," << num10(sc.own.y_m) << "\n";
  for (const auto& t : sc.targets) gp << num10(t.state.x_m) << "," << num10(t.state.y_m) << "\n";
  gp << "EOD\n";
  // Ships first, the programmed tracks drawn over them (a target may run along one).
  gp << "plot " << gp_quote(csv_file)
     << " skip 1 using 2:3 with lines lw 2 lc rgb '#1f77b4' title 'own ship (simulated)'";
  for (std::size_t i = 0; i < sc.targets.size(); ++i) {
    gp << ", \\\n     " << gp_quote(csv_file) << " skip 1 using " << 8 + 3 * i << ":" << 9 + 3 * i
       << " with lines lw 1.5 lc rgb '" << kTargetColours[i % 6] << "' title "
       << gp_quote("target " + sc.targets[i].id);
  }
  gp << ", \\\n     $track using 1:2 with lines dt 2 lw 1.5 lc rgb 'gray20' title "
     << gp_quote("programmed track, K0 = " + num10(std::round(wrap_360(rad_to_deg(sc.track.course_rad)) * 10) / 10) +
                 " deg");
  for (std::size_t i = 0; i < sc.targets.size(); ++i) {
    if (!sc.targets[i].track) continue;
    gp << ", \\\n     $ttrack" << i << " using 1:2 with lines dt 3 lw 1 lc rgb '" << kTargetColours[i % 6] << "' title "
       << gp_quote("programmed track of " + sc.targets[i].id);
  }
  gp << ", \\\n     $start using 1:2 with points pt 7 ps 1.2 lc rgb 'black' title 'positions at t = 0'";
  gp << ", \\\n     $events using 1:2 with points pt 6 ps 1.5 lc rgb '#1f77b4' notitle"
     << ", \\\n     $events using 1:2:3 with labels left offset 1,0.6 notitle";
  if (has_min) {
    gp << ", \\\n     $minl using 1:2 with linespoints dt 4 pt 2 lc rgb 'black' title "
       << gp_quote("closest approach " + num10(std::round(plan.min_distance_m)) +
                   " m at t = " + num10(std::round(plan.min_distance_time_s)) + " s");
  }
  gp << "\n";
  // Every datablock and the CSV are read with the ',' separator set above.
  const std::string script = gp.str();
  const auto r = run_gnuplot(files.script, script);
  if (!r.ok()) return Error{r.error()};
  return files;
}

Result<PlanFigureFiles> write_plan_figure_from_file(const std::string& out_dir, const std::string& scenario_file,
                                                    const std::string& stem) {
  return write_plan_figure(out_dir, load_scenario(scenario_file), stem);
}

}  // namespace shipauto::cli
