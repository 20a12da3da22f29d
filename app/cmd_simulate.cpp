// swingup simulate: one closed-loop trial (tracking controller, switch, LQR).
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "swingup/atomic_file.hpp"
#include "swingup/config.hpp"
#include "swingup/params_json.hpp"

namespace swingup::cli {

namespace {
struct SimulateOptions {
  CommonOptions common;
  std::string params, controller, switch_rule, trace, out;
  double rate = -1;
};

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json vec(const double* v, int n) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < n; ++i) a.push_back(num(v[i]));
  return a;
}

nlohmann::json metrics_json(const ClosedLoopMetrics& m) {
  nlohmann::json j;
  j["success"] = m.success;
  j["failure"] = m.failure;
  j["switch_time"] = m.switch_time >= 0 ? nlohmann::json(m.switch_time) : nlohmann::json(nullptr);
  j["max_torque"] = num(m.max_torque);
  j["max_torque_tracking"] = num(m.max_torque_tracking);
  j["state_error_at_switch"] = vec(m.state_error_at_switch.data(), 6);
  j["state_error_at_switch_l1"] = num(m.state_error_at_switch_l1);
  j["final_error_l1"] = num(m.final_error_l1);
  j["settle_time"] = num(m.settle_time);
  nlohmann::json fl = nlohmann::json::array();
  for (const JointFluctuation& f : m.fluctuation)
    fl.push_back({{"max_peak", num(f.max_peak)}, {"min_trough", num(f.min_trough)}, {"delta", num(f.delta)}});
  j["fluctuation"] = fl;
  j["peak_tracking_error"] = num(m.peak_tracking_error);
  j["peak_tracking_error_undisturbed"] = num(m.peak_tracking_error_undisturbed);
  j["peak_disturbed_error"] = num(m.peak_disturbed_error);
  j["recovery_time"] = num(m.recovery_time);
  j["peak_sliding_disturbed"] = num(m.peak_sliding_disturbed);
  j["samples"] = m.samples;
  return j;
}

std::string trace_csv(const std::vector<TraceRow>& tr) {
  std::ostringstream os;
  os.precision(10);
  os << "t,q1,q2,q3,dq1,dq2,dq3,tau,q1_ref,dq1_ref,phase,s\n";
  for (const TraceRow& r : tr) {
    os << r.t;
    for (int i = 0; i < 6; ++i) os << ',' << r.x(i);
    os << ',' << r.tau << ',' << r.q_ref << ',' << r.dq_ref << ',' << (r.phase ? "balance" : "track") << ',' << r.s
       << '\n';
  }
  return os.str();
}

int run_simulate(const SimulateOptions& o) {
  Config cfg = load_config(o.common.config);
  ClosedLoopOptions& cl = cfg.closed_loop;
  if (!o.controller.empty() && !parse_tracking_law(o.controller, cl.law))
    throw ConfigError("--controller", "", "= \"" + o.controller + "\"; allowed: nftsmc, smc");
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
    j["metrics"] = metrics_json(m);
    nlohmann::json l;
    l["Q"] = vec(cl.lqr.Q_diag.data(), 6);
    l["R"] = cl.lqr.R;
    l["K"] = vec(r.lqr.K.data(), 6);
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
  sub->add_option("--controller", o->controller, "nftsmc | smc (default: [simulation].controller)");
  sub->add_option("--switch", o->switch_rule, "time | state (default: [simulation].switch)");
  sub->add_option("--rate", o->rate, "controller rate in Hz, 0 = continuous (default: [simulation].rate_hz)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--trace", o->trace, "write the trace (t, q, dq, tau, reference, phase, s) as CSV");
  sub->add_option("--out", o->out, "write metrics and the LQR design as JSON");
  return [o] { return run_simulate(*o); };
}

}  // namespace swingup::cli
