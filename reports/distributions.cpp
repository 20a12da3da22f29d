// Distributions of per-trial metrics as small multiples: a panel per case (rows) and
// perturbation level (columns), a curve per pipeline (colour) and scenario (dashes).
// Pooling them would hide which condition a tail comes from.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "gnuplot.hpp"
#include "plot_data.hpp"
#include "sections.hpp"

namespace swingup::report {

using nlohmann::json;

namespace {
struct Metric {
  std::string title, label;
  bool logx, success_only, torque;
  std::function<double(const TrialInfo&)> get;
};

struct Collected {
  std::map<std::pair<int, double>, std::map<std::pair<int, int>, std::vector<double>>> panels;  // (case, level) -> (pipeline, scenario)
  std::vector<double> all;
  long left_out = 0;              // failed trials not drawn (success_only)
  double left_out_max = -INFINITY;  // their largest value
};

constexpr int kPanelW = 190, kPanelH = 140, kGridPoints = 70;
const char* const kDash[] = {"", "6,3", "2,3", "8,3,2,3"};

Collected collect(const SweepInput& in, const Metric& m) {
  Collected c;
  for (const TrialInfo& t : in.trials) {
    if (!t.has_metrics) continue;
    const double v = m.get(t);
    // Beyond 1e300 a value is as good as infinite, and its range would overflow.
    if (!std::isfinite(v) || std::abs(v) > kMaxPlotted || (m.logx && v <= 0)) continue;
    if (m.success_only && !t.success) {
      ++c.left_out;
      c.left_out_max = std::max(c.left_out_max, v);
      continue;
    }
    const CellInfo& cell = *t.cell;
    c.panels[{in.case_index(cell.case_name), cell.level}][{in.pipeline_index(cell.pipeline), in.scenario_index(cell.scenario)}]
        .push_back(v);
    c.all.push_back(v);
  }
  return c;
}

std::pair<double, double> x_range(const std::vector<double>& v, bool logx) {
  auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  double a = *lo, b = *hi;
  // The extreme trials stay off the frame.
  if (logx) a /= 1.05, b *= 1.05;
  else a -= 0.03 * (b - a), b += 0.03 * (b - a);
  if (b <= a) {
    a = logx ? a / 2 : a - std::max(0.5, std::abs(a) * 0.1);
    b = logx ? b * 2 : b + std::max(0.5, std::abs(b) * 0.1);
  }
  return {a, b};
}

// gnuplot's xtics command for a log axis over [lo, hi] (log_axis_ticks).
std::string log_tics(double lo, double hi) {
  const std::vector<double> t = log_axis_ticks(lo, hi);
  if (t.empty()) return "";
  std::string s = "set xtics (";
  for (size_t i = 0; i < t.size(); ++i) s += (i ? ", " : "") + fmt(t[i], "%g");
  return s + ")\n";
}

// One panel's gnuplot commands; appends its curves to `series`.
std::string panel(const std::string& title, const std::map<std::pair<int, int>, std::vector<double>>* curves,
                  std::pair<double, double> range, const Metric& m, double limit, bool bottom, bool left,
                  std::vector<Series>& series) {
  std::string g = "set title " + gnuplot_quoted(title) + "\n" + (bottom ? "set xlabel '" + m.label + "'\n" : "unset xlabel\n") +
                  (left ? "set format y '%g'\nset ylabel 'fraction <= x'\n" : "set format y ''\nunset ylabel\n");
  g += limit > 0 ? "set arrow 1 from " + std::to_string(limit) + ", graph 0 to " + std::to_string(limit) +
                       ", graph 1 nohead lw 1.5 dt 2 lc rgb '#000000'\n"
                 : "unset arrow 1\n";
  std::string plot;
  if (curves)
    for (const auto& [key, v] : *curves) {
      plot += std::string(plot.empty() ? "plot " : ", ") + "$" + std::to_string(series.size()) +
              " u 1:2 w steps lw 1.5 dt " + std::to_string(key.second % 4 + 1) + " lc rgb '" + colour(key.first) +
              "' notitle";
      series.push_back({"", ecdf_on_grid(v, range.first, range.second, m.logx, kGridPoints)});
    }
  return g + (plot.empty() ? "set label 9 '" + std::string(m.success_only ? "no successful trials" : "no trials") + "' at graph 0.5, 0.5 center\nplot -1 notitle\nunset label 9\n" : plot + "\n");
}

std::string caption(const SweepInput& in, const Metric& m, const Collected& c, bool any_limit) {
  std::string s = "<b>" + html_escape(m.title) + "</b>: fraction of " +
                  (m.success_only ? "the successful trials" : "all trials") +
                  " with a value &le; x, per case (rows) and perturbation level (columns, scenarios as dashes).";
  if (m.success_only && c.left_out)
    s += " Left out: " + std::to_string(c.left_out) + " failed trials (values up to " + fmt(c.left_out_max) + ").";
  if (m.torque && any_limit) s += " Dashed black line: the case's actuator limit.";
  s += "<br><span class='legend'>";
  for (size_t p = 0; p < in.pipelines.size(); ++p) s += legend_item(colour(p), in.pipelines[p]);
  for (size_t k = 0; k < in.scenarios.size(); ++k) s += legend_item("#444444", "scenario " + in.scenarios[k], kDash[k % 4]);
  return s + "</span>";
}
}  // namespace

namespace {
void distribution_figure(Html& h, const SweepInput& in, Metric m, const TorqueLimits& limits) {
  const Collected c = collect(in, m);
  if (c.all.empty()) {  // a figure of the successful trials with none is not a figure of no values
    h.body << "<p>" << html_escape(m.title) << ": "
           << (m.success_only && c.left_out > 0
                   ? "drawn over the successful trials, and no trial succeeded (" + std::to_string(c.left_out) + " failed trials left out)"
                   : std::string("no finite values in any trial"))
           << ".</p>\n";
    return;
  }
  // Values within a factor of a few of each other read better on a linear axis.
  const auto [lo, hi] = std::minmax_element(c.all.begin(), c.all.end());
  if (m.logx && *hi < 5 * *lo) m.logx = false;
  std::set<double> levels;
  std::set<int> cases;
  for (const CellInfo& cell : in.cells) levels.insert(cell.level), cases.insert(in.case_index(cell.case_name));
  std::vector<double> span = c.all;  // the actuator limits stay in view
  for (int ci : cases)
    if (m.torque && ci < static_cast<int>(in.cases.size()) && limits.count(in.cases[ci]) && limits.at(in.cases[ci]) > 0)
      span.push_back(limits.at(in.cases[ci]) / 1.05), span.push_back(limits.at(in.cases[ci]) * 1.05);
  const auto range = x_range(span, m.logx);
  std::string script;
  std::vector<Series> series;
  bool any_limit = false;
  for (int ci : cases) {
    const std::string& name = ci < static_cast<int>(in.cases.size()) ? in.cases[ci] : "?";
    const double limit = m.torque && limits.count(name) ? limits.at(name) : 0;
    any_limit |= limit > 0;
    for (double lv : levels) {
      const auto it = c.panels.find({ci, lv});
      script += panel(name + ", " + fmt(lv) + " %", it == c.panels.end() ? nullptr : &it->second, range, m, limit,
                      ci == *cases.rbegin(), lv == *levels.begin(), series);
    }
  }
  const int cols = static_cast<int>(levels.size()), rows = static_cast<int>(cases.size());
  const int w = kPanelW * cols + 80, hgt = kPanelH * rows + 70;
  // Margins and gaps in pixels (tick labels, titles, axis labels), as fractions.
  auto fx = [w](double px) { return std::to_string(px / w); };
  auto fy = [hgt](double px) { return std::to_string(px / hgt); };
  const std::string layout = "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " margins " +
                             fx(60) + "," + std::to_string(1 - 10.0 / w) + "," + fy(45) + "," +
                             std::to_string(1 - 30.0 / hgt) + " spacing " + fx(22) + "," + fy(56) + "\n";
  const std::string setup = std::string(m.logx ? "set logscale x\n" : "") + "set xrange [" + fmt(range.first, "%.10g") +
                            ":" + fmt(range.second, "%.10g") + "]\nset yrange [0:1]\nset ytics 0.5\nset xtics font ',8'\n"
                            "set ytics font ',8'\nset title font ',9'\nunset key\nunset grid\nset grid ytics\n" +
                            (m.logx ? log_tics(range.first, range.second) : "") + layout;
  h.figure(gnuplot_svg(setup, script + "unset multiplot", series, w, hgt),
           caption(in, m, c, any_limit), m.torque ? "data-x='torque'" : "data-x='metric'");
}
}  // namespace

void distributions_section(Html& h, const SweepInput& in, const TorqueLimits& limits) {
  h.section("distributions", "Distributions");
  auto fluct = [](int j) { return [j](const TrialInfo& t) { return t.fluctuation_delta[static_cast<size_t>(j)]; }; };
  // A chain's torque is its actuated joint's; it has no fluctuation deltas (eq. 37 is the APP's).
  const std::string tau = in.chain ? "tau" : "tau1";  // a chain's: its actuated joint's (the axis has no room to say so)
  std::vector<Metric> metrics;
  if (!in.chain) {
    metrics.push_back({"Fluctuation delta of q2 after the switch", "delta q2 [rad]", true, true, false, fluct(1)});
    metrics.push_back({"Fluctuation delta of q1 after the switch", "delta q1 [rad]", true, true, false, fluct(0)});
  }
  const std::vector<Metric> rest = {
      {"Max commanded torque", "max |" + tau + "| commanded [" + in.input_unit() + "]", true, true, true,
       [](const TrialInfo& t) { return t.max_torque; }},
      {"Max applied torque (after the actuator's saturation)", "max |" + tau + "| applied [" + in.input_unit() + "]", true, true, true,
       [](const TrialInfo& t) { return t.max_applied_torque; }},
      {"State error at the switch", "|x - x*|_1 at t_s", true, false, false,
       [](const TrialInfo& t) { return t.state_error_at_switch_l1; }},
      {"Settle time", "settle time after t_s [s]", false, true, false,
       [](const TrialInfo& t) { return t.settle_time; }},
  };
  metrics.insert(metrics.end(), rest.begin(), rest.end());
  for (const Metric& m : metrics) distribution_figure(h, in, m, limits);
}

}  // namespace swingup::report
