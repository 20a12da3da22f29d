// Success rates against the perturbation level, and the LQR's region of attraction.
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "gnuplot.hpp"
#include "sections.hpp"

namespace swingup::report {

using nlohmann::json;

// One figure per case | parameter | scenario, a line per pipeline with its band.
void success_section(Html& h, const SweepInput& in) {
  h.section("success", "Success rate against perturbation level");
  h.body << "<p>Success: the state stays within the success tolerance of the target for the last "
            "second. Bands: Wilson 95 % intervals.</p>\n";
  using Key = std::tuple<int, std::string, int>;  // case, parameter, scenario
  std::map<Key, std::map<int, std::vector<const CellInfo*>>> groups;
  for (const CellInfo& c : in.cells)
    groups[{in.case_index(c.case_name), c.parameter, in.scenario_index(c.scenario)}][in.pipeline_index(c.pipeline)]
        .push_back(&c);
  for (const auto& [key, by_pipe] : groups) {
    std::vector<Series> series;
    std::string plot = "plot ", name;
    for (const auto& [p, cells] : by_pipe) {
      const CellInfo& first = *cells.front();
      name = first.case_name + " | " + first.parameter + " | " + first.scenario;
      Series s{first.pipeline, {}};
      for (const CellInfo* c : cells) s.rows.push_back({c->level, c->rate, c->lo, c->hi});
      std::sort(s.rows.begin(), s.rows.end());
      const std::string k = "$" + std::to_string(series.size()), col = colour(p);
      plot += std::string(series.empty() ? "" : ", ") + k + " using 1:3:4 with filledcurves lc rgb '" + col +
              "' fs transparent solid 0.15 notitle, " + k + " using 1:2 with linespoints lw 2 pt 7 lc rgb '" + col +
              "' title '" + first.pipeline + "'";
      series.push_back(std::move(s));
    }
    h.figure(gnuplot_svg("set xlabel 'perturbation level [%]'\nset ylabel 'success rate'\nset yrange [-0.02:1.02]",
                         plot, series, 640, 300),
             "case | parameter | scenario: " + html_escape(name), "data-y='rate'");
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
    const double e = t.metrics ? num_at(*t.metrics, "state_error_at_switch_l1") : NAN;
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
