// swingup evaluate: the switching cost f (eq. 11) of one trajectory vector.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/io/config.hpp"
#include "swingup/io/params_json.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup::cli {

namespace {
struct EvaluateOptions {
  CommonOptions common;
  std::string params, out;
};

std::string vec_text(const double* v, int n) {
  std::string s = "[";
  char buf[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.6f", i ? ", " : "", v[i]);
    s += buf;
  }
  return s + "]";
}

// A case with a nominal file: its re-integrated defect, open-loop terminal error and
// peak torque at the verify tolerance (docs/collocation.md, 'Verification').
nlohmann::json evaluate_nominal(const Config& cfg, bool quiet) {
  const NominalTrajectory& n = *cfg.nominal;  // its grid states and held torques are the file's samples
  Samples<6> samples;
  samples.T = n.ts, samples.x = n.x, samples.u = n.tau;
  const Vec6 target = cfg.problem.target();
  const NominalCheck c = check_nominal(coefficients(cfg.problem.plant), samples, target, cfg.verify_integrator);
  const TerminalErrorSpread spread = terminal_error_spread(coefficients(cfg.problem.plant), samples, target);
  if (!quiet) {
    std::printf("  nominal    = %s (%d samples of %.6g s, t_s = %.6f s): what the pipelines follow\n",
                cfg.nominal_path.c_str(), samples.samples(), samples.T / samples.samples(), samples.T);
    std::printf("    max |tau1| = %.6g N m; re-integrated (ARKODE %s, rtol %g): max sample defect %.3g (sample %d),\n"
                "    open-loop terminal error %.3g (L1); across seven 8th-order integrations in double %.3g .. %.3g,\n"
                "    in extended precision (8, 16, 32 fixed steps per sample) %.3g .. %.3g\n",
                c.max_torque, to_string(cfg.verify_integrator.method), cfg.verify_integrator.rtol, c.max_defect,
                c.worst_sample, c.terminal_error_l1, spread.in_double.min, spread.in_double.max, spread.extended.min, spread.extended.max);
  }
  return {{"file", cfg.nominal_path}, {"ts", samples.T}, {"samples", samples.samples()},
          {"max_torque", c.max_torque}, {"max_defect", c.max_defect}, {"worst_sample", c.worst_sample},
          {"terminal_error_l1", c.terminal_error_l1}, {"terminal_error_spread_l1", {spread.in_double.min, spread.in_double.max}},
          {"terminal_error_extended_l1", {spread.extended.min, spread.extended.max}}};
}

// f of eq. (11) for `params` at one integrator setting; a failed or non-finite
// integration is an error (exit 1).
SwitchingCost cost_at(const Config& cfg, const TrajectoryParams& params, const IntegratorOptions& integ) {
  PassivePredictor predictor(cfg.problem, integ);
  const SwitchingCost c = evaluate_switching_cost(predictor, params);
  if (c.flag != 0)
    throw std::runtime_error("integration of eq. (10) failed before t_s = " + std::to_string(params.ts) +
                             ": " + integrator_error(c.flag));
  if (!std::isfinite(c.f))
    throw std::runtime_error("f is not finite at t_s = " + std::to_string(params.ts) +
                             " (the state left the range of double)");
  return c;
}

// The headline f is the converged one (the verify tolerance, the figure optimize
// reports as f_verified); the working tolerance's f and the difference stand beside it.
void print_costs(const Config& cfg, const TrajectoryParams& params, const SwitchingCost& v, const SwitchingCost& w) {
  const bool in = params.ts >= cfg.problem.ts_min && params.ts <= cfg.problem.ts_max;
  std::printf("%s (%s)\n", cfg.name.empty() ? "case" : cfg.name.c_str(), cfg.path.c_str());
  std::printf("  t_s        = %.6f s  (%s the interval [%g, %g])\n", params.ts, in ? "inside" : "OUTSIDE",
              cfg.problem.ts_min, cfg.problem.ts_max);
  if (cfg.nominal) std::printf("  [trajectory] below is eq. (6), the start of `collocate`; the pipelines follow the nominal\n");
  if (params.correction.terms > 0)
    std::printf("  trajectory = eq. (6) + terminal correction (%d Chebyshev terms, (t/t_s)^%d): beyond the paper\n",
                params.correction.terms, params.correction.power);
  std::printf("  f          = %.9g  (to the target q* = %s)\n", v.f, vec_text(cfg.problem.q_target.data(), 3).c_str());
  std::printf("  f_wrapped  = %.9g  (to the nearest upright)\n", v.f_wrapped);
  std::printf("  q(t_s)     = %s rad\n", vec_text(v.x_ts.data(), 3).c_str());
  std::printf("  dq(t_s)    = %s rad/s\n", vec_text(v.x_ts.data() + 3, 3).c_str());
  std::printf("  integrator = ARKODE ERK %s, rtol %g, atol %g (the verify tolerance), %ld right-hand sides\n",
              to_string(cfg.verify_integrator.method), cfg.verify_integrator.rtol, cfg.verify_integrator.atol,
              v.rhs_evals);
  std::printf("  working    = f %.9g at %s rtol %g (what the optimiser sees): %+.3g from the converged f\n", w.f,
              to_string(cfg.integrator.method), cfg.integrator.rtol, w.f - v.f);
}

int run_evaluate(const EvaluateOptions& o) {
  const Config cfg = load_config(o.common.config);
  TrajectoryParams params = o.params.empty() ? cfg.trajectory : load_params_file(o.params);
  const SwitchingCost w = cost_at(cfg, params, cfg.integrator), v = cost_at(cfg, params, cfg.verify_integrator);
  if (!o.common.quiet) print_costs(cfg, params, v, w);
  const nlohmann::json nominal = cfg.nominal ? evaluate_nominal(cfg, o.common.quiet) : nlohmann::json();
  if (!o.out.empty()) {
    nlohmann::json j;
    if (cfg.nominal) j["nominal"] = nominal;
    j["f"] = v.f;
    j["f_wrapped"] = v.f_wrapped;
    j["f_working"] = w.f;
    j["f_working_minus_f"] = w.f - v.f;
    j["ts"] = params.ts;
    j["state_at_ts"] = std::vector<double>(v.x_ts.data(), v.x_ts.data() + 6);
    j["params"] = params_to_json(params);
    write_file_atomically(o.out, j.dump(2) + "\n");
  }
  return 0;
}
}  // namespace

Runner register_evaluate(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* sub = app.add_subcommand("evaluate", "switching cost f (eq. 11) of one trajectory vector");
  add_common_options(*sub, o->common);
  sub->add_option("--params", o->params, "JSON file with a \"params\" object (overrides [trajectory])");
  sub->add_option("--out", o->out, "write the result as JSON (atomically)");
  return [o] { return run_evaluate(*o); };
}

}  // namespace swingup::cli
