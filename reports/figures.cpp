// Success rates against the perturbation level and against the sensors, and the LQR's
// region of attraction.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "gnuplot.hpp"
#include "sections.hpp"

namespace swingup::report {

using nlohmann::json;

namespace {
using PanelCells = std::map<int, std::vector<const CellInfo*>>;  // by pipeline index

// One small panel: success against level, a line per pipeline with its Wilson band.
void success_panel(Html& h, const PanelCells& by_pipe, const std::string& caption) {
  std::vector<Series> series;
  std::string plot = "plot ";
  for (const auto& [p, cells] : by_pipe) {
    Series s{cells.front()->pipeline, {}};
    for (const CellInfo* c : cells) s.rows.push_back({c->level, c->rate, c->lo, c->hi});
    std::sort(s.rows.begin(), s.rows.end());
    const std::string k = "$" + std::to_string(series.size()), col = colour(static_cast<size_t>(p));
    plot += std::string(series.empty() ? "" : ", ") + k + " using 1:3:4 with filledcurves lc rgb '" + col +
            "' fs transparent solid 0.15 notitle, " + k + " using 1:2 with linespoints lw 2 pt 7 ps 0.7 lc rgb '" + col +
            "' title " + gnuplot_quoted(s.title);
    series.push_back(std::move(s));
  }
  h.figure(gnuplot_svg("set xlabel 'level [%]'\nset ylabel 'success'\nset yrange [-0.02:1.02]\nset key off\n"
                       "set lmargin 8\nset rmargin 2\nset tmargin 1",
                       plot, series, 330, 210),
           caption, "data-y='rate'");
}
}  // namespace

// Success against level as small multiples: per parameter group, one grid with a row per
// case and a column per scenario, a line per pipeline in every panel (one legend above).
void success_section(Html& h, const SweepInput& in) {
  h.section("success", "Success rate against perturbation level");
  h.body << (in.chain ? "<p>Success: at the end, every angle within the sweep's angle_tolerance of the goal (wrapped) "
                        "and every velocity within its velocity_tolerance."
                      : "<p>Success: the state stays within the success tolerance of the target for the last second.")
         << " Bands: Wilson 95 % intervals. Rows: cases; columns: scenarios.</p>\n<p class='legend'>";
  for (size_t p = 0; p < in.pipelines.size(); ++p) h.body << legend_item(colour(p), in.pipelines[p]);
  h.body << "</p>\n";
  std::map<std::string, std::map<std::pair<int, int>, PanelCells>> grids;  // parameter -> (case, scenario)
  for (const CellInfo& c : in.cells)
    grids[c.parameter][{in.case_index(c.case_name), in.scenario_index(c.scenario)}][in.pipeline_index(c.pipeline)]
        .push_back(&c);
  for (const auto& [parameter, panels] : grids) {
    if (grids.size() > 1) h.body << "<h3>parameter: " << html_escape(parameter) << "</h3>\n";
    h.body << "<div class='grid' style='grid-template-columns:max-content repeat(" << in.scenarios.size()
           << ",max-content)'><div></div>";
    for (const std::string& sc : in.scenarios) h.body << "<div class='colhead'>" << html_escape(sc) << "</div>";
    for (size_t ci = 0; ci < in.cases.size(); ++ci) {
      h.body << "<div class='rowhead'>" << html_escape(in.cases[ci]) << "</div>";
      for (size_t si = 0; si < in.scenarios.size(); ++si) {
        const auto it = panels.find({static_cast<int>(ci), static_cast<int>(si)});
        if (it == panels.end()) {
          h.body << "<div></div>";
          continue;
        }
        success_panel(h, it->second, html_escape(in.cases[ci] + " | " + parameter + " | " + in.scenarios[si]));
      }
    }
    h.body << "</div>\n";
  }
}

namespace {
// One [[sensing]] entry's cell, placed on the sensing axes.
struct SensedCell {
  EstimatorKind estimator;
  double counts;  // the coarsest joint's counts per revolution; 0: ideal angles
  int delay;
  const CellInfo* cell;
};

double coarsest(const Vec3& counts) {
  double m = 0;
  for (int j = 0; j < 3; ++j)
    if (counts(j) > 0 && (m == 0 || counts(j) < m)) m = counts(j);
  return m;
}

// The most common value (ties: the smallest): the study's reference point, around which
// a one-at-a-time study varies one sensor setting at a time.
template <class T>
T most_common(const std::vector<SensedCell>& v, T SensedCell::*field) {
  std::map<T, int> n;
  for (const SensedCell& c : v) ++n[c.*field];
  return std::max_element(n.begin(), n.end(), [](const auto& a, const auto& b) { return a.second < b.second; })->first;
}

// The resolutions (or delays) the cells take, with how many cells take each.
std::map<double, int> values_of(const std::vector<SensedCell>& cells, bool resolution) {
  std::map<double, int> xs;
  for (const SensedCell& c : cells) ++xs[resolution ? c.counts : c.delay];
  return xs;
}

// Success against one sensor setting (the resolution or the delay of each cell), a line
// per estimator with its Wilson interval as error bars, the true state's rate as a dashed
// line. Estimators are nudged apart on x so that their bars stay readable. Nothing when
// fewer than two values of x.
void sensing_panel(Html& h, const std::vector<SensedCell>& cells, const CellInfo* truth, bool resolution,
                   const std::string& caption) {
  const std::map<double, int> xs = values_of(cells, resolution);
  if (xs.size() < 2) return;
  const double lo = xs.begin()->first, hi = xs.rbegin()->first;
  std::vector<Series> series;
  std::string plot = "plot ";
  for (const auto& [kind, name] : kEstimatorNames) {
    Series s{name, {}};
    const double nudge = (static_cast<int>(kind) - 1.5) * (resolution ? 0.03 : 0.04);
    for (const SensedCell& c : cells)
      if (c.estimator == kind)
        s.rows.push_back({resolution ? c.counts * std::exp2(nudge) : c.delay + nudge, c.cell->rate, c.cell->lo, c.cell->hi});
    if (s.rows.empty()) continue;
    std::sort(s.rows.begin(), s.rows.end());
    plot += std::string(series.empty() ? "" : ", ") + "$" + std::to_string(series.size()) +
            " u 1:2:3:4 w yerrorlines lw 2 pt 7 lc rgb '" + colour(static_cast<size_t>(kind)) + "' t " + gnuplot_quoted(name);
    series.push_back(std::move(s));
  }
  if (truth) {
    const double a = resolution ? lo / 1.5 : lo - 0.4, b = resolution ? hi * 1.5 : hi + 0.4;
    plot += ", $" + std::to_string(series.size()) + " u 1:2 w l lw 1.5 dt 2 lc rgb 'black' t 'true state'";
    series.push_back({"truth", {{a, truth->rate}, {b, truth->rate}}});
  }
  std::string setup = "set ylabel 'success rate'\nset yrange [-0.02:1.02]\nset key bottom right\n";
  if (resolution) {
    setup += "set logscale x 2\nset xlabel 'encoder resolution [counts/rev]'\nset xrange [" + std::to_string(lo / 1.6) +
             ":" + std::to_string(hi * 1.6) + "]\nset xtics (";
    for (auto it = xs.begin(); it != xs.end(); ++it) setup += (it == xs.begin() ? "" : ", ") + fmt(it->first, "%.0f");
    setup += ")";
  } else {
    setup += "set xlabel 'sensor delay [samples]'\nset xtics 1\nset xrange [" + std::to_string(lo - 0.5) + ":" +
             std::to_string(hi + 0.5) + "]";
  }
  h.figure(gnuplot_svg(setup, plot, series, 480, 300), caption, "data-y='rate'");
}
}  // namespace

void sensing_figures(Html& h, const SweepInput& in, const SensingOf& of) {
  // The base case (before '@'), in the order of its first expanded case.
  auto base_of = [](const std::string& name) { return name.substr(0, name.find('@')); };
  std::vector<std::string> bases;
  for (const std::string& n : in.cases)
    if (std::find(bases.begin(), bases.end(), base_of(n)) == bases.end()) bases.push_back(base_of(n));
  using Key = std::tuple<long, int, double, int>;  // base case, pipeline, level, scenario
  std::map<Key, std::vector<SensedCell>> groups;
  std::map<Key, const CellInfo*> truths;
  for (const CellInfo& c : in.cells) {
    const auto it = of.find(c.case_name);
    if (it == of.end()) continue;
    const auto b = std::find(bases.begin(), bases.end(), base_of(c.case_name));
    const Key k{b - bases.begin(), in.pipeline_index(c.pipeline), c.level, in.scenario_index(c.scenario)};
    const SensingParams& p = it->second;
    if (p.active())
      groups[k].push_back({p.estimator, coarsest(p.sensor.counts_per_rev), p.sensor.delay_samples, &c});
    else
      truths[k] = &c;
  }
  bool first = true;
  for (const auto& [k, cells] : groups) {
    const double c0 = most_common(cells, &SensedCell::counts);
    const int d0 = most_common(cells, &SensedCell::delay);
    std::vector<SensedCell> by_counts, by_delay;
    for (const SensedCell& c : cells) {
      if (c.delay == d0 && c.counts > 0) by_counts.push_back(c);
      if (c.counts == c0) by_delay.push_back(c);
    }
    if (values_of(by_counts, true).size() < 2 && values_of(by_delay, false).size() < 2) continue;
    const CellInfo& any = *cells.front().cell;
    const auto t = truths.find(k);
    const CellInfo* truth = t == truths.end() ? nullptr : t->second;
    const std::string name = html_escape(bases[static_cast<size_t>(std::get<0>(k))] + " | " + any.pipeline + " | " + fmt(any.level) +
                                         " % | " + any.scenario);
    if (first) h.body << "<p>Success against each sensor setting with the others at the study's most common values; "
                         "bars: Wilson 95 % intervals; dashed: the same plants on the true state.</p>\n";
    first = false;
    h.body << "<div class='row'>";
    sensing_panel(h, by_counts, truth, true,
                  name + ": against resolution, " + std::to_string(d0) + " sample(s) of delay");
    sensing_panel(h, by_delay, truth, false,
                  name + ": against delay, " + fmt(c0, "%.0f") + " counts/rev");
    h.body << "</div>\n";
  }
}

namespace {
void roa_figure(Html& h, const json& roa) {
  Series s{"roa", {}};
  for (const json& x : roa["radii"])
    s.rows.push_back({num_at(x, "radius"), num_at(x, "recovered") / num_at(x, "samples"),
                      x.contains("ci95") ? num(x["ci95"][0]) : NAN, x.contains("ci95") ? num(x["ci95"][1]) : NAN});
  h.figure(gnuplot_svg("set logscale x\nset xlabel '|x(t_s) - x*|_1'\nset ylabel 'fraction recovered'\n"
                       "set yrange [-0.02:1.02]",
                       "plot $0 u 1:3:4 w filledcurves lc rgb '#1f77b4' fs transparent solid 0.2 notitle, "
                       "$0 u 1:2 w linespoints lw 2 pt 7 lc rgb '#1f77b4' title 'recovered'",
                       {s}, 480, 300),
           "success against the size of the offset, Wilson 95 % band", "data-y='rate'");
}
}  // namespace

// The LQR's region of attraction (DIR/roa.json from `swingup roa`) against where the
// trials arrived at the switch: it explains the failures.
void roa_section(Html& h, const SweepInput& in) {
  h.section("roa", "The LQR's region of attraction at the switch");
  if (in.roa.is_null()) {
    h.body << "<p>No roa.json in the sweep directory (<code>swingup roa --config CASE --out DIR/roa.json</code>; "
              "scripts/nightly.sh writes it).</p>\n";
    return;
  }
  const double r95 = num_at(in.roa, "radius_95");
  h.body << "<p>Offsets from the target (" << html_escape(in.roa.value("norm", "")) << ") recovered by the stationary LQR "
         << "alone, on the nominal plant. Recovered with 95 % confidence up to <b>" << fmt(r95) << "</b>.</p>\n"
         << "<div class='row'>";
  roa_figure(h, in.roa);
  h.body << "<table><tr><th>state</th><th>largest recovered offset (+ / &minus;)</th></tr>";
  for (const json& d : in.roa["per_direction"])
    h.body << "<tr><td>" << html_escape(d.value("state", "?")) << "</td><td>" << fmt(num_at(d, "positive")) << " / "
           << fmt(num_at(d, "negative")) << "</td></tr>";
  h.body << "</table></div>\n";
  std::vector<std::pair<long, long>> outside(in.pipelines.size() + 1);  // by pipeline: (outside, total)
  for (const TrialInfo& t : in.trials) {
    const double e = t.has_metrics ? t.state_error_at_switch_l1 : NAN;
    if (!std::isfinite(e)) continue;
    auto& c = outside[in.pipeline_index(t.cell->pipeline)];
    c.first += e > r95;
    c.second += 1;
  }
  h.body << "<p>Trials that arrived at the switch outside the 95 % region: ";
  for (size_t p = 0; p < in.pipelines.size(); ++p) {
    const auto [o, n] = outside[p];
    h.body << html_escape(in.pipelines[p]) << " " << o << "/" << n << " (" << (n ? fmt(100.0 * o / n, "%.1f") : "&ndash;")
           << " %); ";
  }
  h.body << "a trial outside it is expected to fail whatever happens after the switch.</p>\n";
}

}  // namespace swingup::report
