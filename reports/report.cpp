#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gnuplot.hpp"
#include "sweep_config.hpp"
#include "swingup/io/atomic_file.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "swingup/io/config_reader.hpp"

namespace swingup::report {

namespace {
using nlohmann::json;

json read_json(const std::string& path) {
  try {
    return json::parse(read_file(path));
  } catch (const json::parse_error& e) {
    throw ConfigError(path, "", std::string("cannot parse JSON: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "", std::string(e.what()) + " (is this a finished sweep directory?)");
  }
}

std::vector<json> read_jsonl(const std::string& path) {
  std::vector<json> rows;
  std::istringstream in(read_file(path));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(json::parse(line));
  return rows;
}

std::string fmt(double v, const char* f = "%.3g") {
  if (!std::isfinite(v)) return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
double num(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

struct Html {
  std::ostringstream body, toc;
  void section(const std::string& id, const std::string& title) {
    body << "<h2 id='" << id << "'>" << html_escape(title) << "</h2>\n";
    toc << "<li><a href='#" << id << "'>" << html_escape(title) << "</a></li>\n";
  }
  void figure(const std::string& svg, const std::string& caption) {
    body << "<figure>" << svg << "<figcaption>" << caption << "</figcaption></figure>\n";
  }
};

// Success rate against level, one line per pipeline with its interval band.
void success_section(Html& h, const json& summary) {
  h.section("success", "Success rate against perturbation level");
  h.body << "<p>Success: the state stays within the success tolerance of the target for the last "
            "second. Bands: Wilson 95 % intervals.</p>\n";
  std::map<std::string, std::map<std::string, std::vector<const json*>>> groups;  // case|param|scenario -> pipeline
  for (const json& c : summary["cells"])
    groups[c["case"].get<std::string>() + " | " + c["parameter"].get<std::string>() + " | " +
           c["scenario"].get<std::string>()][c["pipeline"].get<std::string>()]
        .push_back(&c);
  for (const auto& [key, byp] : groups) {
    std::vector<Series> series;
    std::string plot = "plot ";
    int k = 0;
    for (const auto& [pipe, cells] : byp) {
      Series s{pipe, {}};
      for (const json* c : cells)
        s.rows.push_back({num((*c)["level"]), num((*c)["success_rate"]), num((*c)["ci95"][0]), num((*c)["ci95"][1])});
      std::sort(s.rows.begin(), s.rows.end());
      const std::string col = kColors[k % 6];
      plot += std::string(k ? ", " : "") + "$" + std::to_string(k) + " using 1:3:4 with filledcurves lc rgb '" + col +
              "' fs transparent solid 0.15 notitle, $" + std::to_string(k) + " using 1:2 with linespoints lw 2 pt 7 lc rgb '" +
              col + "' title '" + pipe + "'";
      series.push_back(std::move(s));
      ++k;
    }
    h.figure(gnuplot_svg("set xlabel 'perturbation level [%]'\nset ylabel 'success rate'\nset yrange [-0.02:1.02]",
                         plot, series, 640, 300),
             "case | parameter | scenario: " + html_escape(key));
  }
}

// Empirical distribution functions of one metric over all trials, per pipeline.
void distribution_figure(Html& h, const std::vector<json>& rows, const std::string& title, const std::string& label,
                         bool logx, const std::function<double(const json&)>& get) {
  std::map<std::string, std::vector<double>> by_pipe;
  for (const json& r : rows) {
    if (r["metrics"].is_null()) continue;
    const std::string pipe = r["cell"].get<std::string>().substr(0, r["cell"].get<std::string>().find('/'));
    const double v = get(r["metrics"]);
    if (std::isfinite(v) && (!logx || v > 0)) by_pipe[pipe].push_back(v);
  }
  std::vector<Series> series;
  std::string plot = "plot ";
  int k = 0;
  for (auto& [pipe, v] : by_pipe) {
    std::sort(v.begin(), v.end());
    Series s{pipe, {}};
    for (size_t i = 0; i < v.size(); ++i) s.rows.push_back({v[i], (i + 1.0) / v.size()});
    plot += std::string(k ? ", " : "") + "$" + std::to_string(k) + " using 1:2 with steps lw 2 lc rgb '" + kColors[k % 6] +
            "' title '" + pipe + " (n = " + std::to_string(v.size()) + ")'";
    series.push_back(std::move(s));
    ++k;
  }
  if (series.empty()) {
    h.body << "<p>" << html_escape(title) << ": no finite values in any trial.</p>\n";
    return;
  }
  h.figure(gnuplot_svg(std::string(logx ? "set logscale x\n" : "") + "set xlabel '" + label +
                           "'\nset ylabel 'fraction of trials <= x'\nset yrange [0:1]",
                       plot, series, 640, 300),
           html_escape(title) + " (empirical distribution over all trials)");
}

// Nominal runs of each case drawn like the paper's Figs. 4-6, and the disturbance run
// like Fig. 8.
void examples_section(Html& h, const mc::SweepConfig& s) {
  h.section("examples", "Example runs (nominal plant)");
  for (size_t ci = 0; ci < s.cases.size(); ++ci) {
    const Config& cfg = s.cases[ci];
    for (size_t pi = 0; pi < s.pipelines.size(); ++pi) {
      const std::string& law = s.pipelines[pi];
      ClosedLoopOptions o = cfg.closed_loop;
      if (s.rate_hz >= 0) o.rate_hz = s.rate_hz;
      const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, s.pipeline(pi, ci), cfg.problem.x0, o);
      std::vector<Series> q(1), dq(1), tau(1);
      const size_t stride = std::max<size_t>(1, r.trace.size() / 2000);
      for (size_t i = 0; i < r.trace.size(); i += stride) {
        const TraceRow& t = r.trace[i];
        q[0].rows.push_back({t.t, t.x(0), t.x(1), t.x(2), t.q_ref});
        dq[0].rows.push_back({t.t, t.x(3), t.x(4), t.x(5)});
        tau[0].rows.push_back({t.t, t.tau});
      }
      const double ts = r.metrics.switch_time;
      const std::string mark = ts >= 0 ? "set arrow from " + std::to_string(ts) + ", graph 0 to " + std::to_string(ts) +
                                             ", graph 1 nohead dt 2 lc rgb 'black'\nset label 'switch' at " +
                                             std::to_string(ts) + ", graph 0.95 offset 0.5,0\n"
                                       : "";
      const double lim = 1.5 * std::max(1.0, r.metrics.max_torque_tracking);
      const std::string name = html_escape(cfg.name + ", " + law + " + " + s.pipeline(pi, ci).spec.balance + ": " +
                                           (r.metrics.success ? "stabilised" : "failed (" + r.metrics.failure + ")"));
      h.body << "<h3>" << name << "</h3>\n<div class='row'>";
      h.figure(gnuplot_svg(mark + "set xlabel 't [s]'\nset ylabel 'angle [rad]'",
                           "plot $0 u 1:2 w l lw 2 t 'q1', $0 u 1:3 w l lw 2 t 'q2', $0 u 1:4 w l lw 2 t 'q3', $0 u 1:5 w l dt 3 t 'q1 ref'",
                           q, 420, 280),
               "angles");
      h.figure(gnuplot_svg(mark + "set xlabel 't [s]'\nset ylabel 'velocity [rad/s]'",
                           "plot $0 u 1:2 w l lw 2 t 'dq1', $0 u 1:3 w l lw 2 t 'dq2', $0 u 1:4 w l lw 2 t 'dq3'", dq, 420, 280),
               "velocities");
      h.figure(gnuplot_svg(mark + "set xlabel 't [s]'\nset ylabel 'tau1 [N m]'\nset yrange [" + std::to_string(-lim) + ":" +
                               std::to_string(lim) + "]",
                           "plot $0 u 1:2 w l lw 2 t 'tau1'", tau, 420, 280),
               "torque (clipped to 1.5 x the swing-up maximum, " + fmt(r.metrics.max_torque_tracking) + " N m)");
      h.body << "</div>\n";
    }
  }
  // Fig. 8: the first scenario with steps, at its lowest values, on the first case.
  for (const mc::Scenario& sc : s.scenarios) {
    if (sc.steps.empty()) continue;
    const Config& cfg = s.cases[0];
    std::vector<Series> err, sl;
    for (size_t pi = 0; pi < s.pipelines.size(); ++pi) {
      const std::string& law = s.pipelines[pi];
      ClosedLoopOptions o = cfg.closed_loop;
      if (s.rate_hz >= 0) o.rate_hz = s.rate_hz;
      for (const mc::DisturbanceDraw& d : sc.steps)
        o.disturbances.push_back({d.joint, d.amplitude_lo, d.onset_lo, d.onset_lo + d.duration_lo});
      const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, s.pipeline(pi, 0), cfg.problem.x0, o);
      Series e{law, {}}, s2{law, {}};
      for (const TraceRow& t : r.trace)
        if (t.phase == 0) {
          e.rows.push_back({t.t, t.x(0) - t.q_ref});
          s2.rows.push_back({t.t, t.s});
        }
      err.push_back(e);
      sl.push_back(s2);
    }
    std::string pe = "plot ", ps = "plot ";
    for (size_t k = 0; k < err.size(); ++k) {
      pe += std::string(k ? ", " : "") + "$" + std::to_string(k) + " u 1:2 w l lw 2 lc rgb '" + kColors[k] + "' t '" + err[k].title + "'";
      ps += std::string(k ? ", " : "") + "$" + std::to_string(k) + " u 1:2 w l lw 2 lc rgb '" + kColors[k] + "' t '" + sl[k].title + "'";
    }
    h.body << "<h3>" << html_escape(cfg.name + ": disturbance scenario '" + sc.name + "' (like Fig. 8)") << "</h3>\n<div class='row'>";
    h.figure(gnuplot_svg("set xlabel 't [s]'\nset ylabel 'e = q1 - q1 ref [rad]'", pe, err, 420, 280), "(a) tracking error");
    h.figure(gnuplot_svg("set xlabel 't [s]'\nset ylabel 's'", ps, sl, 420, 280), "(b) sliding variable");
    h.body << "</div>\n";
    break;
  }
}

// The LQR's region of attraction (DIR/roa.json from `swingup roa`) against where the
// trials arrived at the switch: it explains the failures.
void roa_section(Html& h, const json& roa, const std::vector<json>& rows) {
  h.section("roa", "The LQR's region of attraction at the switch");
  const double r95 = num(roa["radius_95"]);
  h.body << "<p>Offsets from the target (" << html_escape(roa.value("norm", "")) << ") recovered by the stationary LQR "
         << "alone, on the nominal plant. Recovered with 95 % confidence up to <b>" << fmt(r95) << "</b>.</p>\n<div class='row'>";
  Series s{"roa", {}};
  for (const json& x : roa["radii"])
    s.rows.push_back({num(x["radius"]), num(x["recovered"]) / num(x["samples"]), num(x["ci95"][0]), num(x["ci95"][1])});
  h.figure(gnuplot_svg("set logscale x\nset xlabel '|x(t_s) - x*|_1'\nset ylabel 'fraction recovered'\nset yrange [-0.02:1.02]",
                       "plot $0 u 1:3:4 w filledcurves lc rgb '#1f77b4' fs transparent solid 0.2 notitle, "
                       "$0 u 1:2 w linespoints lw 2 pt 7 lc rgb '#1f77b4' title 'recovered'",
                       {s}, 480, 300),
           "success against the size of the offset, Wilson 95 % band");
  h.body << "<table><tr><th>state</th><th>largest recovered offset (+ / &minus;)</th></tr>";
  for (const json& d : roa["per_direction"])
    h.body << "<tr><td>" << html_escape(d["state"]) << "</td><td>" << fmt(num(d["positive"])) << " / "
           << fmt(num(d["negative"])) << "</td></tr>";
  h.body << "</table></div>\n";
  std::map<std::string, std::pair<long, long>> outside;  // pipeline -> (outside, total)
  for (const json& r : rows) {
    if (r["metrics"].is_null()) continue;
    const double e = num(r["metrics"]["state_error_at_switch_l1"]);
    if (!std::isfinite(e)) continue;
    const std::string pipe = r["cell"].get<std::string>().substr(0, r["cell"].get<std::string>().find('/'));
    auto& c = outside[pipe];
    c.first += e > r95;
    c.second += 1;
  }
  h.body << "<p>Trials that arrived at the switch outside the 95 % region: ";
  for (const auto& [pipe, c] : outside)
    h.body << html_escape(pipe) << " " << c.first << "/" << c.second << " (" << fmt(100.0 * c.first / c.second, "%.1f") << " %); ";
  h.body << "a trial outside it is expected to fail whatever happens after the switch.</p>\n";
}

void comparison_section(Html& h, const json& summary) {
  h.section("smc-vs-nftsmc", "SMC against NFTSMC");
  h.body << "<p>Per cell: success rates and the median fluctuation delta of each joint after the switch; "
            "eta = (delta<sub>SMC</sub> &minus; delta<sub>NFTSMC</sub>) / delta<sub>SMC</sub> (paper, eq. 37: 56.8 %).</p>\n"
            "<table><tr><th>case</th><th>parameter</th><th>level [%]</th><th>scenario</th><th>NFTSMC success</th>"
            "<th>SMC success</th><th>delta NFTSMC (q1, q2, q3)</th><th>delta SMC</th><th>eta (q1, q2, q3)</th></tr>\n";
  std::map<std::string, std::map<std::string, const json*>> pairs;
  for (const json& c : summary["cells"]) {
    const std::string id = c["id"];
    pairs[id.substr(id.find('/') + 1)][c["pipeline"]] = &c;
  }
  for (const auto& [rest, m] : pairs) {
    if (!m.count("nftsmc") || !m.count("smc")) continue;
    const json &n = *m.at("nftsmc"), &s = *m.at("smc");
    std::string dn, ds, eta;
    for (int j = 1; j <= 3; ++j) {
      const double a = num(n["metrics"]["delta_q" + std::to_string(j)]["p50"]);
      const double b = num(s["metrics"]["delta_q" + std::to_string(j)]["p50"]);
      dn += (j > 1 ? ", " : "") + fmt(a);
      ds += (j > 1 ? ", " : "") + fmt(b);
      eta += (j > 1 ? ", " : "") + (std::isfinite(a) && std::isfinite(b) && b > 0 ? fmt(100 * (b - a) / b, "%.1f %%") : "&ndash;");
    }
    h.body << "<tr><td>" << html_escape(n["case"]) << "</td><td>" << html_escape(n["parameter"]) << "</td><td>"
           << fmt(num(n["level"])) << "</td><td>" << html_escape(n["scenario"]) << "</td><td>" << n["successes"] << "/"
           << n["trials"] << "</td><td>" << s["successes"] << "/" << s["trials"] << "</td><td>" << dn << "</td><td>" << ds
           << "</td><td>" << eta << "</td></tr>\n";
  }
  h.body << "</table>\n";
}

void cells_section(Html& h, const json& summary) {
  h.section("cells", "All cells");
  h.body << "<table><tr><th>cell</th><th>success</th><th>95 % interval</th><th>|x - x*|<sub>1</sub> at switch p50</th>"
            "<th>max torque p50 [N m]</th><th>settle time p50 [s]</th><th>failures</th></tr>\n";
  for (const json& c : summary["cells"]) {
    std::string fails;
    for (const auto& [k, v] : c["failures"].items()) fails += html_escape(k) + ": " + std::to_string(v.get<long>()) + "<br>";
    h.body << "<tr><td>" << html_escape(c["id"]) << "</td><td>" << c["successes"] << "/" << c["trials"] << "</td><td>["
           << fmt(num(c["ci95"][0]), "%.2f") << ", " << fmt(num(c["ci95"][1]), "%.2f") << "]</td><td>"
           << fmt(num(c["metrics"]["state_error_at_switch_l1"]["p50"])) << "</td><td>"
           << fmt(num(c["metrics"]["max_torque"]["p50"])) << "</td><td>" << fmt(num(c["metrics"]["settle_time"]["p50"]))
           << "</td><td>" << (fails.empty() ? "&ndash;" : fails) << "</td></tr>\n";
  }
  h.body << "</table>\n";
}

void trend_section(Html& h, const json& now, const json& base, const std::string& base_dir) {
  h.section("trend", "Trend against the previous run");
  const json cmp = compare_with_baseline(now, base);
  long moved = 0;
  for (const json& c : cmp) moved += c["moved"].get<bool>();
  h.body << "<p>Baseline: <code>" << html_escape(base_dir) << "</code> (seed " << base["seed"] << ", revision "
         << html_escape(base.value("git_revision", "?")) << "). " << cmp.size() << " common cells, <b>" << moved
         << " moved beyond their intervals</b> (the two 95 % intervals do not overlap).</p>\n"
            "<table><tr><th>cell</th><th>before</th><th>now</th><th>flag</th></tr>\n";
  for (const json& c : cmp)
    h.body << "<tr" << (c["moved"].get<bool>() ? " class='moved'" : "") << "><td>" << html_escape(c["id"]) << "</td><td>"
           << fmt(num(c["before"]), "%.2f") << " [" << fmt(num(c["before_ci"][0]), "%.2f") << ", "
           << fmt(num(c["before_ci"][1]), "%.2f") << "]</td><td>" << fmt(num(c["now"]), "%.2f") << " ["
           << fmt(num(c["now_ci"][0]), "%.2f") << ", " << fmt(num(c["now_ci"][1]), "%.2f") << "]</td><td>"
           << (c["moved"].get<bool>() ? (num(c["now"]) > num(c["before"]) ? "BETTER" : "WORSE") : "") << "</td></tr>\n";
  h.body << "</table>\n";
}
}  // namespace

json compare_with_baseline(const json& now, const json& baseline) {
  std::map<std::string, const json*> old;
  for (const json& c : baseline["cells"]) old[c["id"]] = &c;
  json out = json::array();
  for (const json& c : now["cells"]) {
    const auto it = old.find(c["id"]);
    if (it == old.end()) continue;
    const json& b = *it->second;
    const bool moved = num(c["ci95"][0]) > num(b["ci95"][1]) || num(c["ci95"][1]) < num(b["ci95"][0]);
    out.push_back({{"id", c["id"]}, {"before", b["success_rate"]}, {"before_ci", b["ci95"]}, {"now", c["success_rate"]},
                   {"now_ci", c["ci95"]}, {"moved", moved}});
  }
  return out;
}

void write_report(const ReportOptions& o) {
  const json summary = read_json(o.sweep_dir + "/summary.json");
  const std::vector<json> rows = read_jsonl(o.sweep_dir + "/trials.jsonl");
  json run = json::object();
  try {
    run = json::parse(read_file(o.sweep_dir + "/run.json"));
  } catch (...) {
  }
  json base;
  if (!o.baseline_dir.empty()) base = read_json(o.baseline_dir + "/summary.json");

  Html h;
  h.section("about", "Run");
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  h.body << "<table><tr><th>sweep</th><td>" << html_escape(summary["config"]["name"]) << " (<code>"
         << html_escape(summary["config"]["path"]) << "</code>)</td></tr>"
         << "<tr><th>seed</th><td>" << summary["seed"] << "</td></tr>"
         << "<tr><th>git revision</th><td>" << html_escape(summary.value("git_revision", "?")) << "</td></tr>"
         << "<tr><th>machine</th><td>" << html_escape(run.value("machine", "?")) << "</td></tr>"
         << "<tr><th>last run</th><td>" << run.value("trials_run", 0L) << " trials in " << fmt(run.value("seconds", NAN))
         << " s on " << run.value("threads", 0) << " threads (" << fmt(run.value("trials_per_second", NAN)) << " trials/s)</td></tr>"
         << "<tr><th>report written</th><td>" << when << "</td></tr>"
         << "<tr><th>interval</th><td>" << html_escape(summary.value("interval", "")) << "</td></tr></table>\n";
  long total = 0, ok = 0;
  for (const json& c : summary["cells"]) {
    total += c["trials"].get<long>();
    ok += c["successes"].get<long>();
  }
  h.body << "<p class='headline'>" << ok << " of " << total << " trials stabilised, in " << summary["cells"].size()
         << " cells.</p>\n";
  if (!o.baseline_dir.empty()) trend_section(h, summary, base, o.baseline_dir);
  success_section(h, summary);
  h.section("distributions", "Distributions");
  distribution_figure(h, rows, "Fluctuation delta of q2 after the switch", "delta q2 [rad]", true,
                      [](const json& m) { return num(m["fluctuation"][1]["delta"]); });
  distribution_figure(h, rows, "Fluctuation delta of q1 after the switch", "delta q1 [rad]", true,
                      [](const json& m) { return num(m["fluctuation"][0]["delta"]); });
  distribution_figure(h, rows, "Max torque", "max |tau1| [N m]", true, [](const json& m) { return num(m["max_torque"]); });
  distribution_figure(h, rows, "State error at the switch", "|x - x*|_1 at the switch", true,
                      [](const json& m) { return num(m["state_error_at_switch_l1"]); });
  distribution_figure(h, rows, "Settle time (successful trials)", "settle time after the switch [s]", false,
                      [](const json& m) { return num(m["settle_time"]); });
  try {
    roa_section(h, json::parse(read_file(o.sweep_dir + "/roa.json")), rows);
  } catch (const std::exception&) {
    h.section("roa", "The LQR's region of attraction at the switch");
    h.body << "<p>No roa.json in the sweep directory (<code>swingup roa --config CASE --out DIR/roa.json</code>; "
              "scripts/nightly.sh writes it).</p>\n";
  }
  comparison_section(h, summary);
  if (o.examples) {
    const std::string path = summary["config"]["path"];
    try {
      examples_section(h, mc::load_sweep_config(path));
    } catch (const std::exception& e) {
      h.body << "<p>Example runs skipped: " << html_escape(e.what()) << "</p>\n";
    }
  }
  cells_section(h, summary);
  h.section("config", "Configuration");
  h.body << "<pre>" << html_escape(summary["config"].dump(2)) << "</pre>\n";

  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>swingup report: "
       << html_escape(summary["config"]["name"]) << "</title>\n<style>"
       << "body{font-family:sans-serif;margin:2em;max-width:1400px;color:#222}h2{border-bottom:1px solid #ccc;margin-top:2em}"
       << "table{border-collapse:collapse;font-size:0.9em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
       << "figure{display:inline-block;margin:0.5em}figcaption{font-size:0.85em;color:#555}.row{display:flex;flex-wrap:wrap}"
       << "tr.moved{background:#fdd}.headline{font-size:1.2em;font-weight:bold}pre{background:#f6f6f6;padding:1em;font-size:0.8em}"
       << "</style></head><body>\n<h1>swingup report: " << html_escape(summary["config"]["name"]) << "</h1>\n<ul>"
       << h.toc.str() << "</ul>\n" << h.body.str() << "</body></html>\n";
  write_file_atomically(o.out, page.str());
}

}  // namespace swingup::report
