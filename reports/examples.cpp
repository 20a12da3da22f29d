// Example runs: the nominal plant of each case under each pipeline, drawn like the
// paper's Figs. 4-6, and the disturbance run like Fig. 8.
#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <stdexcept>

#include "gnuplot.hpp"
#include "plot_data.hpp"
#include "sections.hpp"
#include "sweep_config.hpp"
#include "swingup/io/config.hpp"
#include "swingup/simulation/closed_loop.hpp"

namespace swingup::report {

namespace {
constexpr int kW = 420, kH = 300;
// The key goes below the plot so that the plot area spans about kW - 70 pixels: a
// bucket per two columns, each kept as its min and max, is about a point per column.
constexpr size_t kBuckets = (kW - 70) / 2;
const std::string kKey = "set key outside bottom center horizontal\n";

// The only place that turns a pipeline name into a controller and runs it, so a change
// of the controller interface touches the report here alone.
// The sweep's overrides (rate, torque limit) apply as in its trials.
ClosedLoopResult run_example(const mc::SweepConfig& s, const Config& cfg, const std::string& pipeline,
                             const std::vector<StepDisturbance>& disturbances) {
  ClosedLoopOptions o = cfg.closed_loop;
  if (s.rate_hz >= 0) o.rate_hz = s.rate_hz;
  o.actuator.torque_limit = mc::torque_limit_of(s, cfg);
  o.disturbances = disturbances;
  o.record_trace = true;  // the figures draw it
  PipelineSpec spec = cfg.pipeline;
  spec.swing_up = pipeline;  // a registry name: design_pipeline refuses any other
  return simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg, spec, cfg.trajectory), cfg.problem.x0, o);
}

// Columns of a trace, optionally only up to `t_end`.
std::vector<double> column(const std::vector<TraceRow>& tr, const std::function<double(const TraceRow&)>& f,
                           double t_end = INFINITY) {
  std::vector<double> v;
  for (const TraceRow& r : tr)
    if (r.t <= t_end) v.push_back(f(r));
  return v;
}

Series curve(const std::vector<TraceRow>& tr, const std::function<double(const TraceRow&)>& f, double t_end = INFINITY) {
  return {"", decimate_minmax(column(tr, [](const TraceRow& r) { return r.t; }, t_end), column(tr, f, t_end), kBuckets)};
}

std::string switch_mark(double ts) {
  if (ts < 0) return "";
  const std::string t = std::to_string(ts);
  return "set arrow from " + t + ", graph 0 to " + t + ", graph 1 nohead dt 2 lc rgb 'black'\nset label 'switch' at " + t +
         ", graph 0.95 offset 0.5,0\n";
}

// Angles with q1's reference while it exists (until t_s: past it the terminal
// correction is not defined and grows without bound), then the balance set points.
void angle_figure(Html& h, const ClosedLoopResult& r, const Config& cfg, double ts) {
  const std::vector<TraceRow>& tr = r.trace;
  std::vector<Series> s;
  for (int i = 0; i < 3; ++i) s.push_back(curve(tr, [i](const TraceRow& x) { return x.x(i); }));
  s.push_back(curve(tr, [](const TraceRow& x) { return x.q_ref; }, ts));
  std::string plot = "plot $0 u 1:2 w l lw 2 lc rgb '" + colour(0) + "' t 'q1', $1 u 1:2 w l lw 2 lc rgb '" + colour(1) +
                     "' t 'q2', $2 u 1:2 w l lw 2 lc rgb '" + colour(2) + "' t 'q3', $3 u 1:2 w l lw 1.5 dt 3 lc rgb '" +
                     colour(0) + "' t 'q1 ref (to t_s)'";
  if (ts >= 0 && !tr.empty() && tr.back().t > ts)
    for (int i = 0; i < 3; ++i) {
      const double q = cfg.problem.q_target(i);
      plot += ", $" + std::to_string(s.size()) + " u 1:2 w l lw 1.5 dt 2 lc rgb '" + colour(i) + "' " +
              (i ? "notitle" : "t 'set points'");
      s.push_back({"", {{ts, q}, {tr.back().t, q}}});
    }
  h.figure(gnuplot_svg(kKey + switch_mark(ts) + "set xlabel 't [s]'\nset ylabel 'angle [rad]'", plot, s, kW, kH),
           "angles; q1's reference until the switch, then the set points", "data-y='angle'");
}

// With sensing on, the estimate the controllers saw is drawn over the true velocities.
void velocity_figure(Html& h, const ClosedLoopResult& r, double ts) {
  std::vector<Series> s;
  for (int i = 0; i < 3; ++i) s.push_back(curve(r.trace, [i](const TraceRow& x) { return x.x(3 + i); }));
  std::string plot = "plot ";
  for (int i = 0; i < 3; ++i)
    plot += std::string(i ? ", " : "") + "$" + std::to_string(i) + " u 1:2 w l lw 2 lc rgb '" + colour(i) + "' t 'dq" +
            std::to_string(i + 1) + "'";
  const bool estimated = r.metrics.estimation_error_max.allFinite();
  for (int i = 0; estimated && i < 3; ++i) {
    s.push_back(curve(r.trace, [i](const TraceRow& x) { return x.x_seen(3 + i); }));
    plot += ", $" + std::to_string(3 + i) + " u 1:2 w l lw 1 dt 2 lc rgb '" + colour(i) + "' " + (i ? "notitle" : "t 'estimated'");
  }
  h.figure(gnuplot_svg(kKey + switch_mark(ts) + "set xlabel 't [s]'\nset ylabel 'velocity [rad/s]'", plot, s, kW, kH),
           estimated ? "velocities, true (solid) and as the controllers estimated them (dashed)" : "velocities",
           "data-y='velocity'");
}

// The command and the torque the actuator applied (saturated in the plant: docs/controllers.md,
// 'The actuator'). With an actuator limit the axis shows the limit and a margin (the
// command may run off it); without, 1.5 x the swing-up maximum (the balancing phase's
// first samples may be clipped).
void torque_figure(Html& h, const ClosedLoopResult& r, double limit, double ts) {
  const double range = limit > 0 ? 1.2 * limit : 1.5 * std::max(1.0, r.metrics.max_torque_tracking);
  std::string plot = "plot $0 u 1:2 w l lw 1 lc rgb '" + colour(1) + "' t 'command', $1 u 1:2 w l lw 2 lc rgb '" +
                     colour(0) + "' t 'applied'";
  std::string what = "torque (clipped to 1.5 x the swing-up maximum, " + fmt(r.metrics.max_torque_tracking) + " N m)";
  if (limit > 0) {
    const std::string l = std::to_string(limit);
    plot += ", " + l + " w l lw 1.5 dt 2 lc rgb 'black' t 'limit', -" + l + " w l lw 1.5 dt 2 lc rgb 'black' notitle";
    what = "torque; dashed: the actuator limit &plusmn;" + fmt(limit) + " N m";
  }
  h.figure(gnuplot_svg(kKey + switch_mark(ts) + "set xlabel 't [s]'\nset ylabel 'tau1 [N m]'\nset yrange [" +
                           std::to_string(-range) + ":" + std::to_string(range) + "]",
                       plot,
                       {curve(r.trace, [](const TraceRow& x) { return x.tau; }),
                        curve(r.trace, [](const TraceRow& x) { return x.applied; })},
                       kW, kH),
           what, "data-y='torque'" + (limit > 0 ? " data-limit='" + std::to_string(limit) + "'" : std::string()));
}
}  // namespace

namespace {
void example_panels(Html& h, const mc::SweepConfig& s, const Config& cfg, const std::string& pipeline) {
  const ClosedLoopResult r = run_example(s, cfg, pipeline, {});
  // Never switched: the reference still ends at the planned t_s.
  const double ts = r.metrics.switch_time >= 0 ? r.metrics.switch_time : cfg.trajectory.ts;
  const std::string name = cfg.name + ", " + pipeline + " + LQR: " +
                           (r.metrics.success ? "stabilised" : "failed (" + r.metrics.failure + ")");
  h.body << "<h3>" << html_escape(name) << "</h3>\n<div class='row'>";
  angle_figure(h, r, cfg, ts);
  velocity_figure(h, r, ts);
  torque_figure(h, r, mc::torque_limit_of(s, cfg), ts);
  h.body << "</div>\n";
}

// Fig. 8: the first scenario with steps, at its lowest values, on the first case.
void disturbance_panels(Html& h, const mc::SweepConfig& s, const std::vector<std::string>& pipelines) {
  const auto sc = std::find_if(s.scenarios.begin(), s.scenarios.end(), [](const mc::Scenario& x) { return !x.steps.empty(); });
  if (sc == s.scenarios.end() || s.cases.empty()) return;
  const Config& cfg = s.cases[0];
  std::vector<StepDisturbance> steps;
  for (const mc::DisturbanceDraw& d : sc->steps)
    steps.push_back({d.joint, d.amplitude_lo, d.onset_lo, d.onset_lo + d.duration_lo});
  std::vector<Series> err, sl;
  std::string pe = "plot ", ps = "plot ";
  for (size_t k = 0; k < pipelines.size(); ++k) {
    const ClosedLoopResult r = run_example(s, cfg, pipelines[k], steps);
    std::vector<TraceRow> tracking;
    std::copy_if(r.trace.begin(), r.trace.end(), std::back_inserter(tracking), [](const TraceRow& t) { return t.phase == 0; });
    err.push_back(curve(tracking, [](const TraceRow& t) { return t.x(0) - t.q_ref; }));
    sl.push_back(curve(tracking, [](const TraceRow& t) { return t.s; }));
    const std::string c = std::string(k ? ", " : "") + "$" + std::to_string(k) + " u 1:2 w l lw 2 lc rgb '" + colour(k) +
                          "' t " + gnuplot_quoted(pipelines[k]);
    pe += c;
    ps += c;
  }
  h.body << "<h3>" << html_escape(cfg.name + ": disturbance scenario '" + sc->name + "' (like Fig. 8)")
         << "</h3>\n<div class='row'>";
  h.figure(gnuplot_svg(kKey + "set xlabel 't [s]'\nset ylabel 'e = q1 - q1 ref [rad]'", pe, err, kW, kH),
           "(a) tracking error, until the switch", "data-y='angle'");
  h.figure(gnuplot_svg(kKey + "set xlabel 't [s]'\nset ylabel 's'", ps, sl, kW, kH), "(b) sliding variable, until the switch",
           "data-y='sliding'");
  h.body << "</div>\n";
}
}  // namespace

void examples_section(Html& h, const SweepInput& in, const mc::SweepConfig& sweep) {
  h.section("examples", "Example runs (nominal plant)");
  for (const Config& cfg : sweep.cases)
    for (const std::string& p : in.pipelines) example_panels(h, sweep, cfg, p);
  disturbance_panels(h, sweep, in.pipelines);
}

}  // namespace swingup::report
