// swingup simulate: one closed-loop trial (swing-up controller, switch, balance controller).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/io/config.hpp"
#include "swingup/io/closed_loop_io.hpp"
#include "swingup/io/params_json.hpp"

namespace swingup::cli {

namespace {
struct SimulateOptions {
  CommonOptions common;
  std::string params, controller, switch_rule, trace, out;
  double rate = -1;
  double torque_limit = -1;
};

// The stages the config names, overridden by the command line.
PipelineSpec pipeline_spec(const SimulateOptions& o, const Config& cfg) {
  PipelineSpec spec = cfg.pipeline;
  if (!o.controller.empty()) {
    const std::vector<std::string> allowed = controller_names(kSwingUp);
    if (std::find(allowed.begin(), allowed.end(), o.controller) == allowed.end())
      throw ConfigError("--controller", "", "= \"" + o.controller + "\"; allowed: " + join_names(allowed, ", "));
    spec.swing_up = o.controller;
  }
  if (!o.switch_rule.empty()) {
    const auto rule = parse_name(kSwitchRuleNames, o.switch_rule);
    if (!rule)
      throw ConfigError("--switch", "", "= \"" + o.switch_rule + "\"; allowed: " + join_names(names_of(kSwitchRuleNames), ", "));
    spec.rule = *rule;
  }
  return spec;
}

void print_summary(const Config& cfg, const Pipeline& p, const ClosedLoopOptions& cl, const ClosedLoopMetrics& m) {
  std::printf("%s: %s + %s, %s switch, %s: %s%s\n", cfg.name.c_str(), p.spec.swing_up.c_str(), p.spec.balance.c_str(),
              to_string(p.spec.rule), cl.rate_hz > 0 ? (std::to_string(static_cast<long>(cl.rate_hz)) + " Hz").c_str() : "continuous",
              m.success ? "SUCCESS" : "FAILED", m.failure.empty() ? "" : (" (" + m.failure + ")").c_str());
  std::printf("  switch at t = %.4f s, |x - x*|_1 there = %.4g, final |x - x*|_1 = %.4g\n", m.switch_time,
              m.state_error_at_switch_l1, m.final_error_l1);
  std::printf("  max |tau| = %.4g N m (tracking %.4g), peak tracking error %.4g rad, settle %.4g s\n", m.max_torque,
              m.max_torque_tracking, m.peak_tracking_error, m.settle_time);
  std::printf("  applied: max |u| = %.4g N m, at the limit in %.3g %% of the samples\n", m.max_applied_torque,
              100 * m.saturated_fraction);
  std::printf("  fluctuation delta after the switch: %.4g, %.4g, %.4g rad\n", m.fluctuation[0].delta,
              m.fluctuation[1].delta, m.fluctuation[2].delta);
  if (p.estimator.p.active()) {
    const SensingParams& s = p.estimator.p;
    std::printf("  sensing: %s, %.0f/%.0f/%.0f counts/rev, delay %d; estimation error max |q| %.3g rad, |dq| %.3g rad/s "
                "(RMS %.3g, %.3g); at the end |q - q*| <= %.3g rad, |dq| <= %.3g rad/s\n",
                to_string(s.estimator), s.sensor.counts_per_rev(0), s.sensor.counts_per_rev(1), s.sensor.counts_per_rev(2),
                s.sensor.delay_samples, m.estimation_error_max.head<3>().maxCoeff(), m.estimation_error_max.tail<3>().maxCoeff(),
                m.estimation_error_rms.head<3>().maxCoeff(), m.estimation_error_rms.tail<3>().maxCoeff(), m.residual_q, m.residual_dq);
  }
  if (const BalanceLqr* lqr = std::get_if<BalanceLqr>(&p.balance))
    std::printf("  LQR: Riccati residual %.2e, max Re(eig(A - BK)) = %.4g\n", lqr->care.relative_residual,
                lqr->care.closed_loop_eigenvalues.real().maxCoeff());
}

nlohmann::json lqr_json(const LqrParams& params, const BalanceLqr& lqr) {
  nlohmann::json l;
  l["Q"] = json_array(params.Q_diag.data(), 6);
  l["R"] = params.R;
  l["K"] = json_array(lqr.K.data(), 6);
  l["riccati_residual"] = lqr.care.relative_residual;
  nlohmann::json ev = nlohmann::json::array();
  for (int i = 0; i < lqr.care.closed_loop_eigenvalues.size(); ++i)
    ev.push_back({lqr.care.closed_loop_eigenvalues(i).real(), lqr.care.closed_loop_eigenvalues(i).imag()});
  l["closed_loop_eigenvalues"] = ev;
  return l;
}

int run_simulate(const SimulateOptions& o) {
  Config cfg = load_config(o.common.config);
  ClosedLoopOptions& cl = cfg.closed_loop;
  if (o.rate >= 0) cl.rate_hz = o.rate;
  if (o.torque_limit >= 0) cl.actuator.torque_limit = o.torque_limit;
  if (cfg.nominal && !o.params.empty())  // the pipeline would follow the file, not --params
    throw ConfigError(cfg.path, "trajectory.nominal",
                      "the case follows the nominal file " + cfg.nominal_path + "; --params applies to eq. (6) cases only");
  const TrajectoryParams params = o.params.empty() ? cfg.trajectory : load_params_file(o.params);
  check_trial_length(o.rate >= 0 ? "--rate" : cfg.path, o.rate >= 0 ? "" : "simulation.rate_hz", cl.rate_hz, params.ts, cl.t_after);
  const Pipeline pipeline = design_pipeline(cfg, pipeline_spec(o, cfg), params);
  cl.record_trace = !o.trace.empty();  // --trace asks for it
  const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, pipeline, cfg.problem.x0, cl);
  if (!o.common.quiet) print_summary(cfg, pipeline, cl, r.metrics);
  if (!o.trace.empty()) write_file_atomically(o.trace, trace_csv(r.trace));
  if (!o.out.empty()) {
    nlohmann::json j;
    j["config"] = cfg.path;
    j["params"] = params_to_json(params);
    j["controller"] = pipeline.spec.swing_up;
    j["balance"] = pipeline.spec.balance;
    j["switch"] = to_string(pipeline.spec.rule);
    j["rate_hz"] = cl.rate_hz;
    j["integrator"] = plant_integrator_json(cl);
    j["sensing"] = sensing_json(pipeline.estimator.p);
    j["metrics"] = metrics_to_json(r.metrics);
    if (const BalanceLqr* lqr = std::get_if<BalanceLqr>(&pipeline.balance))
      j["lqr"] = lqr_json(cfg.controllers.of<BalanceLqr>(), *lqr);
    write_file_atomically(o.out, j.dump(2) + "\n");
  }
  return 0;
}
}  // namespace

Runner register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "one closed-loop trial: a swing-up controller, the switch, the balance controller");
  add_common_options(*sub, o->common);
  sub->add_option("--params", o->params, "JSON file with a \"params\" object (overrides [trajectory])");
  sub->add_option("--controller", o->controller, "swing-up controller (default: [simulation].controller):" + controller_help(kSwingUp));
  sub->add_option("--switch", o->switch_rule, join_names(names_of(kSwitchRuleNames)) + " (default: [simulation].switch)");
  sub->add_option("--rate", o->rate, "controller rate in Hz, 0 = continuous (default: [simulation].rate_hz)")
      ->check(non_negative());
  sub->add_option("--torque-limit", o->torque_limit, "actuator limit in N m, 0 = none (default: [actuator].torque_limit)")
      ->check(non_negative());
  sub->add_option("--trace", o->trace, "write the trace (t, q, dq, tau, applied, reference, phase, s) as CSV");
  sub->add_option("--out", o->out, "write metrics and the LQR design as JSON");
  return [o] { return run_simulate(*o); };
}

}  // namespace swingup::cli
