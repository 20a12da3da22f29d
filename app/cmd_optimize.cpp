// swingup optimize: find t_s and eq. (6)'s parameters (Algorithm 1, or the hybrid).
#include <omp.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/io/config.hpp"
#include "swingup/io/params_json.hpp"

namespace swingup::cli {

namespace {
struct OptimizeOptions {
  CommonOptions common;
  std::string out, mode;
  double target = -1;
  int generations = -1;
  int correction_terms = -1;
};

// The config's [optimizer], overridden by the command line.
OptimizerOptions optimizer_options(const OptimizeOptions& o, const Config& cfg) {
  OptimizerOptions opt = cfg.optimizer;
  if (!o.mode.empty()) {
    const auto mode = parse_name(kOptimizerModeNames, o.mode);
    if (!mode)
      throw ConfigError("--mode", "", "= \"" + o.mode + "\" is not a mode; allowed: " +
                                          join_names(names_of(kOptimizerModeNames), ", "));
    opt.mode = *mode;
  }
  if (o.correction_terms >= 0) opt.correction_terms = o.correction_terms;
  if (opt.correction_terms > 0 && opt.mode != OptimizerMode::Hybrid)
    throw ConfigError("--correction-terms", "", "needs the hybrid mode; allowed: 0 with --mode paper");
  if (o.target > 0) opt.ide.target = o.target;
  if (o.generations > 0) opt.ide.gmax = opt.hybrid_generations = o.generations;
  opt.ide.seed = o.common.seed;
  opt.ide.threads = o.common.threads > 0 ? o.common.threads : omp_get_max_threads();
  return opt;
}

nlohmann::json result_json(const OptimizeOptions& o, const Config& cfg, const OptimizerOptions& opt,
                           const OptimizationResult& r) {
  nlohmann::json j;
  j["params"] = params_to_json(r.params);
  j["f"] = r.cost.f;
  j["f_wrapped"] = r.cost.f_wrapped;
  j["f_verified"] = r.verified.f;
  j["f_wrapped_verified"] = r.verified.f_wrapped;
  j["ts"] = r.params.ts;
  j["ts_in_interval"] = r.ts_in_interval;
  if (opt.robust_plants > 0) {
    j["f_robust"] = r.f_robust;
    j["robust_plants"] = opt.robust_plants;
  }
  j["success"] = r.success;
  j["target"] = opt.ide.target;
  j["state_at_ts"] = std::vector<double>(r.verified.x_ts.data(), r.verified.x_ts.data() + 6);
  j["mode"] = to_string(opt.mode);
  // The terminal correction departs from the paper's eq. (6): say so in the record.
  j["terminal_correction"] = {{"terms_allowed", opt.correction_terms},
                              {"used", r.params.correction.terms > 0},
                              {"departs_from_paper", r.params.correction.terms > 0 || opt.n_gauss != kPaperGaussians}};
  j["seed"] = o.common.seed;
  j["threads"] = opt.ide.threads;
  j["generations"] = r.generations;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["restarts"] = r.restarts_used;
  j["history"] = r.history;
  j["log"] = r.log;
  j["config"] = cfg.path;
  return j;
}

void print_result(const OptimizeOptions& o, const Config& cfg, const OptimizerOptions& opt, const OptimizationResult& r) {
  // The headline f is the converged one (the verify tolerance), as evaluate prints it;
  // the search's own working-tolerance f stands beside it.
  std::printf("%s %s%s seed %llu: f = %.6g (verify tolerance; working tolerance %.6g, wrapped %.6g), t_s = %.4f %s, "
              "%d generations, %ld evaluations, %.1f s -> %s\n",
              cfg.name.c_str(), to_string(opt.mode), r.params.correction.terms > 0 ? " + terminal correction" : "",
              o.common.seed, r.verified.f, r.cost.f, r.verified.f_wrapped, r.params.ts,
              r.ts_in_interval ? "(in interval)" : "(OUTSIDE interval)", r.generations, r.evaluations, r.seconds,
              o.out.c_str());
  // Only a verified f that is worse than the working one says the result is an
  // artefact of the coarse tolerance; a better verified f is the coarse one's error.
  if (r.verified.f > 1.1 * r.cost.f && r.verified.f - r.cost.f > 0.1 * opt.ide.target)
    std::printf("warning: f rises from %.3g to %.3g at the verify tolerance: the result holds only "
                "at the coarse tolerance\n", r.cost.f, r.verified.f);
}

int run_optimize(const OptimizeOptions& o) {
  const Config cfg = load_config(o.common.config);
  const OptimizerOptions opt = optimizer_options(o, cfg);
  const bool show = !o.common.quiet && stderr_is_terminal();
  OptimizerMonitor monitor;
  if (show)
    monitor = [](const OptimizerProgress& p) {
      std::fprintf(stderr, "\r%-4s generation %6d  best f %-12.6g  %9ld evaluations  %8.0f eval/s ", p.stage,
                   p.generation, p.best_f, p.evaluations, p.evaluations / std::max(p.seconds, 1e-9));
    };
  const OptimizationResult r = optimise_trajectory(cfg.problem, cfg.integrator, cfg.verify_integrator, opt, monitor);
  if (show) std::fprintf(stderr, "\n");
  write_file_atomically(o.out, result_json(o, cfg, opt, r).dump(2) + "\n");
  if (!o.common.quiet) print_result(o, cfg, opt, r);
  return 0;
}
}  // namespace

Runner register_optimize(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  CLI::App* sub = app.add_subcommand("optimize", "find t_s and the trajectory parameters (IDE, Algorithm 1; or hybrid)");
  add_common_options(*sub, o->common);
  sub->add_option("--out", o->out, "output JSON (params, f, f_verified, history, ...)")->required();
  sub->add_option("--mode", o->mode, join_names(names_of(kOptimizerModeNames)) + " (default: the config's [optimizer].mode)");
  sub->add_option("--target", o->target, "stop at f below this (default: [optimizer].target, 0.001)")
      ->check(positive());
  sub->add_option("--generations", o->generations, "override Gmax (paper) / generations per restart (hybrid)")
      ->check(positive());
  sub->add_option("--correction-terms", o->correction_terms,
                  "terminal correction of q1 with N Chebyshev terms after each hybrid round (beyond the paper; "
                  "default: [optimizer].correction_terms, 0 = off)")
      ->check(in_range(0, kMaxCorrectionTerms));
  return [o] { return run_optimize(*o); };
}

}  // namespace swingup::cli
