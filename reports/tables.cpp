// The report's tables: the run, the pipelines, the trend, the per-condition comparison
// and every cell.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <tuple>

#include "gnuplot.hpp"
#include "report.hpp"
#include "chain_sweep.hpp"
#include "sections.hpp"
#include "swingup/control/registry.hpp"

namespace swingup::report {

using nlohmann::json;

namespace {
std::string td(const std::string& s, bool numeric = false) {
  return std::string(numeric ? "<td class='n'>" : "<td>") + s + "</td>";
}
std::string ratio(long a, long b) { return std::to_string(a) + "/" + std::to_string(b); }

double pct(const CellInfo& c, const std::string& metric, const char* p) {
  const json& m = (*c.json)["metrics"];
  return m.is_object() && m.contains(metric) ? num_at(m[metric], p) : NAN;
}

std::vector<const CellInfo*> sorted_cells(const SweepInput& in) {
  std::vector<const CellInfo*> v;
  for (const CellInfo& c : in.cells) v.push_back(&c);
  std::stable_sort(v.begin(), v.end(), [&](const CellInfo* a, const CellInfo* b) { return in.before(*a, *b); });
  return v;
}

std::string deltas(const CellInfo* c) {
  if (!c) return "&ndash;";
  std::string s;
  for (int j = 1; j <= 3; ++j) s += (j > 1 ? ", " : "") + fmt(pct(*c, "delta_q" + std::to_string(j), "p50"));
  return s;
}

// eta of eq. (37) per joint: the relative reduction of the fluctuation by NFTSMC. Only
// where both stabilised every trial: the cells' deltas are medians over all their trials,
// and the swing of an arm that fell is not the fluctuation eq. (37) compares.
std::string eta(const CellInfo* n, const CellInfo* s) {
  if (!n || !s) return "&ndash;";
  if (n->successes < n->trials || s->successes < s->trials) return "&ndash; (not every trial stabilised)";
  std::string out;
  for (int j = 1; j <= 3; ++j) {
    const double a = pct(*n, "delta_q" + std::to_string(j), "p50"), b = pct(*s, "delta_q" + std::to_string(j), "p50");
    out += (j > 1 ? ", " : "") + (std::isfinite(a) && std::isfinite(b) && b > 0 ? fmt(100 * (b - a) / b, "%.1f %%")
                                                                                  : std::string("&ndash;"));
  }
  return out;
}
}  // namespace

void about_section(Html& h, const SweepInput& in) {
  const json& s = in.summary;
  const json run = in.run.is_object() ? in.run : json::object();
  h.section("about", "Run");
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  h.body << "<table><tr><th>sweep</th><td>" << html_escape(s["config"]["name"].get<std::string>()) << " (<code>"
         << html_escape(s["config"].value("path", "?")) << "</code>)</td></tr>"
         << "<tr><th>seed</th><td>" << s["seed"] << "</td></tr>"
         << "<tr><th>git revision</th><td>" << html_escape(s.value("git_revision", "?")) << "</td></tr>"
         << "<tr><th>machine</th><td>" << html_escape(run.value("machine", "?")) << "</td></tr>"
         << "<tr><th>last run</th><td>" << run.value("trials_run", 0L) << " trials in " << fmt(run.value("seconds", NAN))
         << " s on " << run.value("threads", 0) << " threads (" << fmt(run.value("trials_per_second", NAN))
         << " trials/s)</td></tr>"
         << "<tr><th>report written</th><td>" << when << "</td></tr>"
         << "<tr><th>interval</th><td>" << html_escape(s.value("interval", "")) << "</td></tr></table>\n";
  long total = 0, ok = 0;
  for (const CellInfo& c : in.cells) {
    total += c.trials;
    ok += c.successes;
  }
  h.body << "<p class='headline'>" << ok << " of " << total << " trials stabilised, in " << in.cells.size()
         << " cells.</p>\n";
  pipelines_table(h, in);
}

// The legend of every pipeline name: the swing-up controller's summary from the registry.
static std::string controller_summary(const std::string& name) {
  for (const ControllerInfo& c : registered_controllers())
    if (c.name == name) return c.summary;
  return "(not a controller of this build)";
}

void pipelines_table(Html& h, const SweepInput& in) {
  h.body << "<table><tr><th>pipeline</th><th>swing-up controller</th><th>trials</th><th>stabilised</th>"
            "<th>success rate</th></tr>\n";
  for (const std::string& p : in.pipelines) {
    long n = 0, ok = 0;
    for (const CellInfo& c : in.cells)
      if (c.pipeline == p) n += c.trials, ok += c.successes;
    h.body << "<tr>" << td(html_escape(p) + " + LQR") << td(html_escape(in.chain ? mc::chain_pipeline_summary(p) : controller_summary(p)))
           << td(std::to_string(n), true) << td(std::to_string(ok), true)
           << td(n ? fmt(100.0 * ok / n, "%.1f %%") : "&ndash;", true) << "</tr>\n";
  }
  h.body << "</table>\n";
}

void trend_section(Html& h, const SweepInput& in, const json& base, const std::string& base_dir) {
  h.section("trend", "Trend against the previous run");
  const json cmp = compare_with_baseline(in.summary, base);
  long moved = 0;
  for (const json& c : cmp) moved += c["moved"].get<bool>();
  h.body << "<p>Baseline: <code>" << html_escape(base_dir) << "</code> (seed " << base["seed"] << ", revision "
         << html_escape(base.value("git_revision", "?")) << "). " << cmp.size() << " common cells, <b>" << moved
         << " moved beyond their intervals</b> (the two 95 % intervals do not overlap).</p>\n"
            "<table><tr><th>cell</th><th>before</th><th>now</th><th>flag</th></tr>\n";
  auto band = [](const json& v, const json& ci) {
    return fmt(num(v), "%.2f") + " [" + fmt(num(ci[0]), "%.2f") + ", " + fmt(num(ci[1]), "%.2f") + "]";
  };
  for (const json& c : cmp) {
    const bool m = c["moved"].get<bool>();
    h.body << "<tr" << (m ? " class='moved'" : "") << ">" << td(html_escape(c["id"].get<std::string>()))
           << td(band(c["before"], c["before_ci"])) << td(band(c["now"], c["now_ci"]))
           << td(m ? (num(c["now"]) > num(c["before"]) ? "BETTER" : "WORSE") : "") << "</tr>\n";
  }
  h.body << "</table>\n";
}

// A chain sweep has no fluctuation deltas (the APP paper's eq. 37 metric): success alone.
void comparison_section(Html& h, const SweepInput& in) {
  const bool deltas_too = !in.chain;
  if (deltas_too) {
    h.section("smc-vs-nftsmc", "Pipelines side by side; SMC against NFTSMC");
    h.body << "<p>Per condition: the success of every pipeline and the median fluctuation delta of each joint after "
              "the switch (q1, q2, q3); eta = (delta<sub>SMC</sub> &minus; delta<sub>NFTSMC</sub>) / delta<sub>SMC</sub> "
              "(paper, eq. 37: 56.8 %), shown where both stabilised every trial of the condition.</p>\n";
  } else {
    h.section("pipelines-side-by-side", "Pipelines side by side");
    h.body << "<p>Per condition: the trials every pipeline stabilised.</p>\n";
  }
  h.body << "<table><tr><th>case</th><th>parameter</th><th>level [%]</th><th>scenario</th>";
  for (const std::string& p : in.pipelines) h.body << "<th>" << html_escape(p) << " success</th>";
  if (deltas_too) {
    for (const std::string& p : in.pipelines) h.body << "<th>delta " << html_escape(p) << "</th>";
    h.body << "<th>eta SMC vs NFTSMC</th>";
  }
  h.body << "</tr>\n";
  std::vector<std::vector<const CellInfo*>> rows;  // one per condition, by pipeline index
  const CellInfo* prev = nullptr;
  for (const CellInfo* c : sorted_cells(in)) {
    if (!prev || std::tie(prev->case_name, prev->parameter, prev->level, prev->scenario) !=
                     std::tie(c->case_name, c->parameter, c->level, c->scenario))
      rows.emplace_back(in.pipelines.size(), nullptr);
    const size_t p = in.pipeline_index(c->pipeline);
    if (p < in.pipelines.size()) rows.back()[p] = c;
    prev = c;
  }
  // eta is eq. (37)'s comparison of the paper's pair, whatever else the sweep flies.
  const size_t n = in.pipeline_index(NftsmcController::name), s = in.pipeline_index(SmcController::name);
  auto at = [&](const std::vector<const CellInfo*>& r, size_t i) { return i < r.size() ? r[i] : nullptr; };
  for (const auto& r : rows) {
    const CellInfo* any = *std::find_if(r.begin(), r.end(), [](const CellInfo* c) { return c; });
    h.body << "<tr>" << td(html_escape(any->case_name)) << td(html_escape(any->parameter)) << td(fmt(any->level), true)
           << td(html_escape(any->scenario));
    for (const CellInfo* c : r) h.body << td(c ? ratio(c->successes, c->trials) : "&ndash;", true);
    if (deltas_too) {
      for (const CellInfo* c : r) h.body << td(deltas(c));
      h.body << td(eta(at(r, n), at(r, s)));
    }
    h.body << "</tr>\n";
  }
  h.body << "</table>\n";
}

// Cells whose trials ran on sensors and an estimator (docs/sensing.md): success beside
// what the estimate and the balanced arm did; a sweep's [[sensing]] entries appear as the
// part of the case name after '@'.
void sensing_section(Html& h, const SweepInput& in, const SensingOf& of) {
  std::vector<const CellInfo*> cells;
  for (const CellInfo* c : sorted_cells(in))
    if (std::isfinite(pct(*c, "estimation_error_rms_dq", "p50"))) cells.push_back(c);
  if (cells.empty()) return;
  h.section("sensing", "Sensing: encoders, delay and estimators");
  h.body << "<p>The controllers act on an estimate of the state from quantised, possibly delayed angles "
            "(docs/sensing.md). Estimation error: the worst joint's velocity error over the run, RMS and peak; "
            "at the end: the largest |q - q*| and |dq| over the success window (the limit cycle the encoders leave).</p>\n";
  if (!of.empty()) sensing_figures(h, in, of);
  h.body << "<table><tr><th>case</th><th>sensing</th><th>pipeline</th><th>level [%]</th><th>scenario</th><th>success</th>"
            "<th>95 % interval</th><th>dq error RMS p50 [rad/s]</th><th>dq error peak p50 [rad/s]</th>"
            "<th>|q - q*| at the end p50 [rad]</th><th>|dq| at the end p50 [rad/s]</th></tr>\n";
  for (const CellInfo* c : cells) {
    const size_t at = c->case_name.find('@');
    const std::string base = c->case_name.substr(0, at), entry = at == std::string::npos ? "(case's own)" : c->case_name.substr(at + 1);
    h.body << "<tr>" << td(html_escape(base)) << td(html_escape(entry)) << td(html_escape(c->pipeline))
           << td(fmt(c->level), true) << td(html_escape(c->scenario)) << td(ratio(c->successes, c->trials), true)
           << td("[" + fmt(c->lo, "%.2f") + ", " + fmt(c->hi, "%.2f") + "]")
           << td(fmt(pct(*c, "estimation_error_rms_dq", "p50")), true) << td(fmt(pct(*c, "estimation_error_max_dq", "p50")), true)
           << td(fmt(pct(*c, "residual_q", "p50")), true) << td(fmt(pct(*c, "residual_dq", "p50")), true) << "</tr>\n";
  }
  h.body << "</table>\n";
}

void cells_section(Html& h, const SweepInput& in) {
  h.section("cells", "All cells");
  h.body << "<table><tr><th>cell</th><th>success</th><th>95 % interval</th><th>|x - x*|<sub>1</sub> at switch p50</th>"
         << "<th>max torque p50 [" << html_escape(in.input_unit()) << "]</th><th>applied p50 [" << html_escape(in.input_unit())
         << "]</th><th>saturated p50</th><th>settle time p50 [s]</th><th>failures</th></tr>\n";
  std::vector<const CellInfo*> cells = sorted_cells(in);
  std::stable_sort(cells.begin(), cells.end(), [&](const CellInfo* a, const CellInfo* b) {
    return in.pipeline_index(a->pipeline) < in.pipeline_index(b->pipeline);
  });
  for (const CellInfo* c : cells) {
    std::string fails;
    for (const auto& [k, v] : (*c->json)["failures"].items())
      fails += html_escape(k) + ": " + (v.is_number() ? std::to_string(v.get<long>()) : "?") + "<br>";
    h.body << "<tr>" << td(html_escape(c->id)) << td(ratio(c->successes, c->trials), true)
           << td("[" + fmt(c->lo, "%.2f") + ", " + fmt(c->hi, "%.2f") + "]")
           << td(fmt(pct(*c, "state_error_at_switch_l1", "p50")), true) << td(fmt(pct(*c, "max_torque", "p50")), true)
           << td(fmt(pct(*c, "max_applied_torque", "p50")), true) << td(fmt(pct(*c, "saturated_fraction", "p50")), true)
           << td(fmt(pct(*c, "settle_time", "p50")), true) << td(fails.empty() ? "&ndash;" : fails) << "</tr>\n";
  }
  h.body << "</table>\n";
}

}  // namespace swingup::report
