// The report's first screen: what changed since the baseline (cells that moved beyond
// their intervals, benchmarks that slowed, worst first), then what the sweep found (the
// success of every case and pipeline at every level, and the most robust of them).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

#include "gnuplot.hpp"
#include "report.hpp"
#include "sections.hpp"

namespace swingup::report {

using nlohmann::json;

namespace {
// A success rate as a shaded table cell, pale red at 0 through pale yellow to pale green
// at 1; its 95 % interval in the title.
std::string rate_cell(const CellInfo* c) {
  if (!c) return "<td class='n'>&ndash;</td>";
  static const double stops[3][3] = {{244, 199, 195}, {252, 232, 178}, {183, 225, 205}};
  const double x = 2 * std::clamp(c->rate, 0.0, 1.0);
  const int seg = x < 1 ? 0 : 1;
  const double u = x - seg;
  char style[48];
  std::snprintf(style, sizeof style, "background:rgb(%d,%d,%d)",
                static_cast<int>(std::lround((1 - u) * stops[seg][0] + u * stops[seg + 1][0])),
                static_cast<int>(std::lround((1 - u) * stops[seg][1] + u * stops[seg + 1][1])),
                static_cast<int>(std::lround((1 - u) * stops[seg][2] + u * stops[seg + 1][2])));
  return "<td class='n' style='" + std::string(style) + "' title='95 % interval " + fmt(100 * c->lo, "%.0f") + "-" +
         fmt(100 * c->hi, "%.0f") + " %'>" + std::to_string(c->successes) + "/" + std::to_string(c->trials) + "</td>";
}

// The cells that moved beyond their intervals since the baseline, largest drop first.
void changed_cells(Html& h, const SweepInput& in, const json& base, const std::string& base_dir) {
  json moved = json::array();
  for (const json& c : compare_with_baseline(in.summary, base))
    if (c["moved"].get<bool>()) moved.push_back(c);
  std::stable_sort(moved.begin(), moved.end(),
                   [](const json& a, const json& b) { return num(a["now"]) - num(a["before"]) < num(b["now"]) - num(b["before"]); });
  h.body << "<p class='headline'>Since <code>" << html_escape(base_dir) << "</code>: " << moved.size()
         << (moved.size() == 1 ? " cell moved beyond its 95 % interval" : " cells moved beyond their 95 % intervals")
         << ".</p>\n";
  if (moved.empty()) return;
  h.body << "<table><tr><th>cell</th><th>before</th><th>now</th><th>change</th></tr>\n";
  for (const json& c : moved) {
    const double d = num(c["now"]) - num(c["before"]);
    h.body << "<tr class='" << (d < 0 ? "moved" : "better") << "'><td>" << html_escape(c["id"].get<std::string>())
           << "</td><td class='n'>" << fmt(100 * num(c["before"]), "%.1f %%") << "</td><td class='n'>"
           << fmt(100 * num(c["now"]), "%.1f %%") << "</td><td class='n'>" << fmt(100 * d, "%+.1f points") << "</td></tr>\n";
  }
  h.body << "</table>\n";
}

// The benchmarks that slowed from the night before to the latest readable night, worst first.
void slowed_benchmarks(Html& h, const std::vector<BenchNight>& nights) {
  std::vector<const BenchNight*> good;
  for (const BenchNight& n : nights)
    if (n.damage.empty()) good.push_back(&n);
  for (const BenchNight& n : nights)
    if (!n.damage.empty()) h.body << "<p class='warning'>No benchmarks from " << html_escape(n.date) << ": its bench.json is damaged (see Benchmarks).</p>\n";
  if (good.size() < 2 || !nights.back().damage.empty()) return;  // no comparison of older nights as tonight's
  std::vector<BenchComparison> slow;
  for (const BenchComparison& r : compare_runs(good[good.size() - 2]->run, good.back()->run, SlowdownCriterion{}))
    if (r.slowdown) slow.push_back(r);
  std::stable_sort(slow.begin(), slow.end(), [](const BenchComparison& a, const BenchComparison& b) { return a.change > b.change; });
  h.body << "<p class='headline'>Benchmarks, " << html_escape(good.back()->date) << " against "
         << html_escape(good[good.size() - 2]->date) << ": " << slow.size() << " slowed.</p>\n";
  if (slow.empty()) return;
  h.body << "<table><tr><th>benchmark</th><th>change (paired median)</th><th>U test p</th></tr>\n";
  for (const BenchComparison& r : slow)
    h.body << "<tr class='moved'><td><code>" << html_escape(r.name) << "</code></td><td class='n'>"
           << fmt(100 * r.change, "%+.1f %%") << "</td><td class='n'>" << fmt(r.p, "%.4f") << "</td></tr>\n";
  h.body << "</table>\n";
}

// The largest level up to which a (case, pipeline) stabilised at least 95 % of its trials at
// every level, or -1; cells by level.
double robust_up_to(const std::map<double, const CellInfo*>& by_level) {
  double upto = -1;
  for (const auto& [level, c] : by_level) {
    if (c->rate < 0.95) break;
    upto = level;
  }
  return upto;
}

// "case2 (186 N m limit)", "cart-pole (10 N limit)", "case2 (no limit)", or the name alone
// when the config was not reloaded.
std::string case_label(const SweepInput& in, const std::string& name, const TorqueLimits& limits) {
  const auto it = limits.find(name);
  if (it == limits.end()) return name;
  return name + (it->second > 0 ? " (" + fmt(it->second, "%g") + " " + in.input_unit(name) + " limit)" : " (no limit)");
}

void findings_table(Html& h, const SweepInput& in, const TorqueLimits& limits) {
  using Key = std::tuple<int, int, std::string, int>;  // case, pipeline, parameter, scenario
  std::map<Key, std::map<double, const CellInfo*>> rows;
  std::vector<double> levels;
  for (const CellInfo& c : in.cells) {
    rows[{in.case_index(c.case_name), in.pipeline_index(c.pipeline), c.parameter, in.scenario_index(c.scenario)}][c.level] = &c;
    if (std::find(levels.begin(), levels.end(), c.level) == levels.end()) levels.push_back(c.level);
  }
  std::sort(levels.begin(), levels.end());
  // The most robust: the highest level up to which every level stabilised 95 %, ties
  // broken by the trials stabilised over all levels (scripts/summarise_main.py ranks so too).
  const Key* best = nullptr;
  std::pair<double, long> best_score{-1, 0};
  for (const auto& [k, by_level] : rows) {
    long ok = 0;
    for (const auto& [level, c] : by_level) ok += c->successes;
    const std::pair<double, long> score{robust_up_to(by_level), ok};
    if (score.first >= 0 && score > best_score) best_score = score, best = &k;
  }
  if (best) {
    const CellInfo& c = *rows.at(*best).begin()->second;
    h.body << "<p class='headline'>Most robust: <b>" << html_escape(c.pipeline) << "</b> on <b>"
           << html_escape(case_label(in, c.case_name, limits)) << "</b>, at least 95 % stabilised at every level up to "
           << fmt(best_score.first) << " % (" << html_escape(c.parameter) << ", " << html_escape(c.scenario) << ").</p>\n";
  } else {
    h.body << "<p class='headline'>No case and pipeline stabilised 95 % of its trials even at its lowest level.</p>\n";
  }
  h.body << "<p>Trials stabilised per case, pipeline and perturbation level (hover a cell for its 95 % interval):</p>\n"
            "<table><tr><th>case</th><th>pipeline</th><th>parameter</th><th>scenario</th>";
  for (double l : levels) h.body << "<th>" << fmt(l) << " %</th>";
  h.body << "</tr>\n";
  for (const auto& [k, by_level] : rows) {
    const CellInfo& any = *by_level.begin()->second;
    h.body << "<tr><td>" << html_escape(case_label(in, any.case_name, limits)) << "</td><td>" << html_escape(any.pipeline) << "</td><td>"
           << html_escape(any.parameter) << "</td><td>" << html_escape(any.scenario) << "</td>";
    for (double l : levels) {
      const auto it = by_level.find(l);
      h.body << rate_cell(it == by_level.end() ? nullptr : it->second);
    }
    h.body << "</tr>\n";
  }
  h.body << "</table>\n";
}
}  // namespace

void glance_section(Html& h, const SweepInput& in, const json* base, const std::string& base_dir,
                    const std::vector<BenchNight>& bench, const TorqueLimits& limits) {
  h.section("glance", "At a glance");
  if (base) changed_cells(h, in, *base, base_dir);
  slowed_benchmarks(h, bench);
  findings_table(h, in, limits);
}

}  // namespace swingup::report
