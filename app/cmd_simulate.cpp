// swingup simulate: one closed-loop trial (tracking controller, switch, LQR).
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "swingup/io/atomic_file.hpp"
#include "swingup/io/config.hpp"
#include "swingup/io/closed_loop_io.hpp"
#include "swingup/io/params_json.hpp"

namespace swingup::cli {

namespace {
struct SimulateOptions {
  CommonOptions common;
  std::string params, controller, switch_rule, trace, out;
  double rate = -1;
};

int run_simulate(const SimulateOptions& o) {
  Config cfg = load_config(o.common.config);
  ClosedLoopOptions& cl = cfg.closed_loop;
  if (!o.controller.empty() && !parse_tracking_law(o.controller, cl.law))
    throw ConfigError("--controller", "", "= \"" + o.controller + "\"; allowed: nftsmc, smc, tvlqr");
  if (!o.switch_rule.empty() && !parse_switch_rule(o.switch_rule, cl.rule))
    throw ConfigError("--switch", "", "= \"" + o.switch_rule + "\"; allowed: time, state");
  if (o.rate >= 0) cl.rate_hz = o.rate;
  const TrajectoryParams params = o.params.empty() ? cfg.trajectory : load_params_file(o.params);
  const ClosedLoopResult r =
      simulate_closed_loop(cfg.problem.plant, cfg.problem.plant, cfg.problem, cfg.problem.x0, params, cl);
  const ClosedLoopMetrics& m = r.metrics;
  if (!o.common.quiet) {
    std::printf("%s: %s + LQR, %s switch, %s: %s%s\n", cfg.name.c_str(), to_string(cl.law), to_string(cl.rule),
                cl.rate_hz > 0 ? (std::to_string(static_cast<long>(cl.rate_hz)) + " Hz").c_str() : "continuous",
                m.success ? "SUCCESS" : "FAILED", m.failure.empty() ? "" : (" (" + m.failure + ")").c_str());
    std::printf("  switch at t = %.4f s, |x - x*|_1 there = %.4g, final |x - x*|_1 = %.4g\n", m.switch_time,
                m.state_error_at_switch_l1, m.final_error_l1);
    std::printf("  max |tau| = %.4g N m (tracking %.4g), peak tracking error %.4g rad, settle %.4g s\n",
                m.max_torque, m.max_torque_tracking, m.peak_tracking_error, m.settle_time);
    std::printf("  fluctuation delta after the switch: %.4g, %.4g, %.4g rad\n", m.fluctuation[0].delta,
                m.fluctuation[1].delta, m.fluctuation[2].delta);
    std::printf("  LQR: Riccati residual %.2e, max Re(eig(A - BK)) = %.4g\n", r.lqr.care.relative_residual,
                r.lqr.care.closed_loop_eigenvalues.real().maxCoeff());
  }
  if (!o.trace.empty()) write_file_atomically(o.trace, trace_csv(r.trace));
  if (!o.out.empty()) {
    nlohmann::json j;
    j["config"] = cfg.path;
    j["params"] = params_to_json(params);
    j["controller"] = to_string(cl.law);
    j["switch"] = to_string(cl.rule);
    j["rate_hz"] = cl.rate_hz;
    j["metrics"] = metrics_to_json(m);
    nlohmann::json l;
    l["Q"] = json_array(cl.lqr.Q_diag.data(), 6);
    l["R"] = cl.lqr.R;
    l["K"] = json_array(r.lqr.K.data(), 6);
    l["riccati_residual"] = r.lqr.care.relative_residual;
    nlohmann::json ev = nlohmann::json::array();
    for (int i = 0; i < r.lqr.care.closed_loop_eigenvalues.size(); ++i)
      ev.push_back({r.lqr.care.closed_loop_eigenvalues(i).real(), r.lqr.care.closed_loop_eigenvalues(i).imag()});
    l["closed_loop_eigenvalues"] = ev;
    j["lqr"] = l;
    write_file_atomically(o.out, j.dump(2) + "\n");
  }
  return 0;
}
}  // namespace

Runner register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "one closed-loop trial: NFTSMC or SMC tracking, switch, LQR balance");
  add_common_options(*sub, o->common);
  sub->add_option("--params", o->params, "JSON file with a \"params\" object (overrides [trajectory])");
  sub->add_option("--controller", o->controller, "nftsmc | smc | tvlqr (default: [simulation].controller)");
  sub->add_option("--switch", o->switch_rule, "time | state (default: [simulation].switch)");
  sub->add_option("--rate", o->rate, "controller rate in Hz, 0 = continuous (default: [simulation].rate_hz)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--trace", o->trace, "write the trace (t, q, dq, tau, reference, phase, s) as CSV");
  sub->add_option("--out", o->out, "write metrics and the LQR design as JSON");
  return [o] { return run_simulate(*o); };
}

}  // namespace swingup::cli
