// swingup collocate: a torque-limited swing-up by direct multiple shooting (beyond the
// paper), verified by re-integration, written as a nominal file (docs/collocation.md).
#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "collocate_chain.hpp"
#include "commands.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/io/config.hpp"
#include "swingup/io/nominal_file.hpp"
#include "swingup/io/params_json.hpp"
#include "swingup/model/chain_config.hpp"
#include "swingup/control/robust_nominal.hpp"
#include "swingup/optimisation/collocation.hpp"

namespace swingup::cli {

namespace {
struct CollocateOptions {
  CommonOptions common;
  std::string out, params, summary, from;
  double torque_limit = -1;  ///< -1: the case's [actuator] torque_limit
  double rate_hz = -1;       ///< -1: the case's [simulation] rate_hz
  // The library's defaults (CollocationOptions), so that the flags and a library call agree.
  int steps = CollocationOptions{}.steps;
  int free_steps = CollocationOptions{}.free_steps;  ///< the free-time solve's; 0: steps (docs/collocation.md, 'Solve time')
  std::string free_step_computation = CollocationOptions{}.free_fast_directions ? "fast" : "refined";
  int segment = CollocationOptions{}.segment;
  int coarse = -1;  ///< a plant file's free solve on a grid this many times coarser; -1: the library's (ChainCollocationOptions)
  std::string objective = "effort";
  std::string hessian = "limited-memory", snap_hessian = "exact";
  std::string robust_hessian = name_of(collocation::kHessianNames, RobustNominalOptions{}.hessian);
  double smoothness = 0;
  double guess_noise = 0;
  bool guess_noise_set = false;  ///< a plant file's default differs (ChainCollocationOptions)
  double max_defect = 1e-6;
  double max_seconds = CollocationOptions{}.solver.max_seconds;
  double objective_scaling = -1;  ///< -1: the library's (collocation::with_objective_scaling)
  bool keep_failed = false;
  bool refine_only = false;
  int refine_iterations = OpenLoopRefinementOptions{}.max_iterations;
  std::string refine_precision = "extended";
  int print_level = 0;
  RobustNominalOptions robust = [] {  // members 0: no ensemble unless asked
    RobustNominalOptions r;
    r.members = 0;
    return r;
  }();
};

nlohmann::json check_json(const Config& cfg, const CollocationOptions& co, const CollocationResult& r) {
  const Vec6 target = cfg.problem.target();
  const TerminalErrorSpread spread =
      r.samples.x.empty() ? TerminalErrorSpread{} : terminal_error_spread(coefficients(cfg.problem.plant), r.samples, target);
  return {{"integrator", std::string("ARKODE ") + to_string(co.verify.method) + " rtol 1e-12"},
          {"max_defect", r.check.max_defect}, {"worst_sample", r.check.worst_sample},
          {"terminal_error_l1", r.check.terminal_error_l1}, {"terminal_error_spread_l1", {spread.in_double.min, spread.in_double.max}},
          {"terminal_error_extended_l1", {spread.extended.min, spread.extended.max}}, {"max_torque", r.check.max_torque}};
}

nlohmann::json refinement_json(const CollocationOptions& co, const OpenLoopRefinementReport& f) {
  return {{"scheme", "Newton on the torques until the open-loop flight arrives (docs/collocation.md, 'Open-loop refinement')"},
          {"converged", f.converged}, {"applied", f.applied}, {"stalled", f.stalled}, {"iterations", f.iterations},
          {"stall_ratio", co.refine.stall_ratio},
          {"tolerance", co.refine.tolerance}, {"acceptance", co.refine.acceptance},
          {"flight", "Fehlberg 7(8), " + std::to_string(co.refine.flight_steps) + " fixed steps per sample, " +
                         (co.refine.flight_precision == Precision::Extended ? "long double" : "double")},
          {"terminal_error_before", f.error_before}, {"terminal_error_after", f.error_after},
          {"max_torque_change", f.max_torque_change}, {"max_state_change", f.max_state_change},
          {"terminal_error_history", f.history}, {"seconds", f.seconds}};
}

// Clears the progress line of solver_options (on a terminal) before a summary is printed.
void end_progress(bool quiet) {
  if (!quiet && stderr_is_terminal()) std::fprintf(stderr, "\r\033[K");
}

// `path` as seen from the directory of `file`: a nominal file names its config and its
// starting nominal so (as the configs name their nominals), never by a machine's absolute path.
std::string relative_to_file(const std::string& path, const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path base = fs::absolute(fs::path(file)).parent_path().lexically_normal();
  const fs::path rel = fs::absolute(fs::path(path)).lexically_normal().lexically_relative(base);
  return rel.empty() ? path : rel.generic_string();
}

// A record's start copied from the nominal file `from` into one written at `out`: a
// relative starting-nominal path is rebased, as it was relative to `from`.
nlohmann::json rebased_start(nlohmann::json start, const std::string& from, const std::string& out) {
  if (start.is_object() && start.contains("nominal") && start["nominal"].is_string()) {
    const std::filesystem::path p = start["nominal"].get<std::string>();
    if (p.is_relative() && std::filesystem::exists(std::filesystem::path(from).parent_path() / p))
      start["nominal"] = relative_to_file((std::filesystem::path(from).parent_path() / p).string(), out);
  }
  return start;
}

nlohmann::json meta_json(const Config& cfg, const TrajectoryParams& start, const std::string& from, double guess_noise,
                         unsigned long long seed, const CollocationOptions& co, const CollocationResult& r,
                         const std::string& out) {
  nlohmann::json j;
  j["case"] = cfg.name;
  j["config"] = relative_to_file(cfg.path, out);  // relative to the nominal file
  j["start"] = {{"params", params_to_json(start)}, {"guess_noise", guess_noise}, {"seed", seed}};
  if (!from.empty()) j["start"] = {{"nominal", relative_to_file(from, out)}, {"guess_noise", guess_noise}, {"seed", seed}};
  j["scheme"] = "multiple shooting on the control grid";
  j["hessian"] = {{"free", name_of(collocation::kHessianNames, co.hessian)},
                  {"snapped", name_of(collocation::kHessianNames, co.snap_hessian)}};
  j["integration"] = {{"method", "rk4"}, {"steps_per_sample", co.steps}, {"samples_per_segment", co.segment},
                      {"free_solve_steps_per_sample", free_solve_steps(co)}};
  j["search_direction"] = {{"free", free_solve_options(co).fast_step_computation ? "fast" : "refined"},
                           {"snapped", co.rate_hz <= 0 ? "none" : co.solver.fast_step_computation ? "fast" : "refined"}};
  j["interpolation"] = "torque: tau[k] held on [k h, (k+1) h); state: cubic Hermite through the sample states "
                       "with the derivatives of the sample's own torque at both ends";
  j["torque_limit"] = co.torque_limit;
  j["objective"] = {{"kind", name_of(collocation::kObjectiveNames, co.objective.kind)}, {"smoothness", co.objective.smoothness},
                    {"effort", r.solve.effort}, {"peak", r.solve.peak}};
  j["solver"] = {{"name", "ipopt"}, {"status", r.solve.status}, {"success", r.solve.success},
                 {"iterations", r.solve.iterations}, {"seconds", r.seconds}, {"ipopt_seconds", r.solve.seconds},
                 {"free_solve", {{"iterations", r.free_iterations}, {"seconds", r.free_seconds}}},
                 {"ts_free", r.ts_free}, {"max_transcription_defect", r.solve.max_defect},
                 {"objective_scaling", collocation::with_objective_scaling(co.solver, co.objective.kind).objective_scaling}};
  j["check"] = check_json(cfg, co, r);
  j["refinement"] = refinement_json(co, r.refinement);
  return j;
}

nlohmann::json robust_json(const RobustNominalOptions& ro, const RobustNominalResult& rn) {
  nlohmann::json j = {{"scheme", "ensemble: members fly the nominal under its TVLQR (docs/collocation.md)"},
                      {"members", ro.members}, {"validation", ro.validation}, {"level", ro.level}, {"seed", ro.seed}, {"weight", ro.weight}, {"tolerance", ro.tolerance},
                      {"hessian", name_of(collocation::kHessianNames, ro.hessian)},
                      {"terminal_weight", ro.terminal_weight}, {"rounds", nlohmann::json::array()},
                      {"start_validation_median", rn.start_validation}, {"kept_round", rn.kept_round}};
  for (const RobustRound& r : rn.rounds)
    j["rounds"].push_back({{"status", r.solve.status}, {"iterations", r.solve.iterations}, {"seconds", r.seconds},
                           {"validation_median", r.validation_median},
                           {"member_error_before", r.member_error_before}, {"member_error_after", r.member_error_after},
                           {"effort", r.solve.effort}, {"peak", r.solve.peak}});
  return j;
}

// The ensemble rounds from `guess`: a verified nominal (`is_nominal`), or first the
// plain solve from an eq. (6) guess.
CollocationResult robust_from(const Config& cfg, const Samples6& guess, bool is_nominal, const CollocationOptions& co,
                              const RobustNominalOptions& ro, RobustNominalResult& rn, bool quiet) {
  Samples6 start = guess;
  if (!is_nominal) {
    CollocationOptions plain = co;  // an intermediate: the ensemble's result is the one refined
    plain.refine.max_iterations = 0;
    const CollocationResult first = collocate_swing_up(cfg.problem, guess, plain);
    if (!first.solve.success) return first;
    start = first.samples;
  }
  rn = robust_nominal(cfg.problem, start, co, ro);
  end_progress(quiet);
  const std::vector<RobustRound>& rounds = rn.rounds;
  for (size_t i = 0; i < rounds.size() && !quiet; ++i)
    std::printf("ensemble round %zu: Ipopt %s after %d iterations, %.1f s; error at t_s (L1): members' mean %.4g -> %.4g, "
                "held-out median %.4g (start: %.4g); max |tau1| %.4g N m\n",
                i + 1, rounds[i].solve.status.c_str(), rounds[i].solve.iterations, rounds[i].seconds,
                rounds[i].member_error_before, rounds[i].member_error_after, rounds[i].validation_median,
                rn.start_validation, rounds[i].solve.peak);
  if (!quiet) std::printf("ensemble: kept round %d (the least held-out median)\n", rn.kept_round);
  return rn.result;
}

CollocationOptions solver_options(const Config& cfg, const CollocateOptions& o) {
  CollocationOptions co;
  co.torque_limit = o.torque_limit >= 0 ? o.torque_limit : cfg.closed_loop.actuator.torque_limit;
  co.rate_hz = o.rate_hz >= 0 ? o.rate_hz : cfg.closed_loop.rate_hz;
  co.steps = o.steps;
  co.free_steps = o.free_steps;
  co.free_fast_directions = o.free_step_computation == "fast";
  co.segment = o.segment;
  co.objective.kind = *parse_name(collocation::kObjectiveNames, o.objective);
  co.objective.smoothness = o.smoothness;
  co.hessian = *parse_name(collocation::kHessianNames, o.hessian);
  co.snap_hessian = *parse_name(collocation::kHessianNames, o.snap_hessian);
  co.solver.max_seconds = o.max_seconds;
  if (o.objective_scaling > 0) co.solver.objective_scaling = o.objective_scaling;
  co.solver.print_level = o.print_level;
  co.refine.max_iterations = o.refine_iterations;
  co.refine.flight_precision = o.refine_precision == "double" ? Precision::Double : Precision::Extended;
  if (!o.common.quiet && stderr_is_terminal()) {  // one line, rewritten in place; cleared before the summary
    co.solver.progress = [](int iteration, double violation) {
      std::fprintf(stderr, "\r\033[K  Ipopt: iteration %d, constraint violation %.2e", iteration, violation);
    };
    co.refine.progress = [max = o.refine_iterations](int iteration, double error) {
      std::fprintf(stderr, "\r\033[K  open-loop refinement: Newton step %d of at most %d, terminal error %.2e (L1)",
                   iteration, max, error);
    };
  }
  return co;
}


// Why a nominal is refused: its defect and the bound, in a format that shows 1e-9.
std::string defect_refused(double defect, double bound) {
  char b[160];
  std::snprintf(b, sizeof b, "the re-integrated defect %.3g exceeds --max-defect %.3g", defect, bound);
  return b;
}

// --refine-only: the nominal `from` refined and checked again; its record kept.
// A nominal about to be written must fly its case, as the case's reader will check it
// (check_nominal_fits): a solve whose result it would refuse writes nothing (exit 1).
void refuse_unfit(const Config& cfg, const nlohmann::json& meta, const Samples6& s, const std::string& out) {
  try {
    check_nominal_fits(s, meta, nominal_case(cfg), out);
  } catch (const ConfigError& e) {
    throw std::runtime_error(std::string("the nominal does not fit the case, so it is not written: ") + e.what());
  }
}

// The nominal, written when verified (and fit for its case) or when --keep-failed asks.
void write_nominal(const Config& cfg, const CollocateOptions& o, const nlohmann::json& meta, const Samples6& s, bool verified) {
  if (verified) refuse_unfit(cfg, meta, s, o.out);
  if (verified || o.keep_failed) write_file_atomically(o.out, nominal_json(meta, s).dump(1) + "\n");
}

int refine_only(const Config& cfg, const CollocateOptions& o, const CollocationOptions& co, const NominalFile& from) {
  check_nominal_fits(from.samples, from.meta, nominal_case(cfg), from.path);  // another case's nominal is refused
  CollocationResult r;
  r.samples = from.samples;  // a verified nominal: no solve to gate the refinement on
  const PlantCoefficients c = coefficients(cfg.problem.plant);
  const Vec6 target = cfg.problem.target();
  if (co.refine.max_iterations > 0) r.refinement = refine_open_loop(c, r.samples, target, co.torque_limit, co.refine);
  r.check = check_nominal(c, r.samples, target, co.verify);
  nlohmann::json meta = from.meta;
  meta["config"] = relative_to_file(cfg.path, o.out);
  if (meta.contains("start")) meta["start"] = rebased_start(meta["start"], o.from, o.out);
  meta["check"] = check_json(cfg, co, r);
  meta["refinement"] = refinement_json(co, r.refinement);
  end_progress(o.common.quiet);
  if (!o.common.quiet)
    std::printf("%s: open-loop refinement %s after %d Newton steps: terminal error (L1) %.3g -> %.3g, torques moved by "
                "at most %.3g N m\n  re-integrated: max sample defect %.3g, open-loop terminal error %.3g (L1)\n",
                cfg.name.c_str(), r.refinement.converged ? "converged" : r.refinement.applied ? "accepted" : "not applied", r.refinement.iterations,
                r.refinement.error_before, r.refinement.error_after, r.refinement.max_torque_change,
                r.check.max_defect, r.check.terminal_error_l1);
  if (!o.summary.empty()) write_file_atomically(o.summary, meta.dump(2) + "\n");
  const bool verified = r.check.max_defect <= o.max_defect;
  write_nominal(cfg, o, meta, r.samples, verified);
  if (!verified)
    throw std::runtime_error(defect_refused(r.check.max_defect, o.max_defect) + (o.keep_failed ? "" : "; no nominal written"));
  return 0;
}

// A plant file (docs/plants.md): the chain's swing-up. What only the APP's nominals
// have (eq. 6 starts, continuations, the open-loop refinement, ensembles) is refused.
int run_plant_file(const CollocateOptions& o) {
  const struct {
    bool set;
    const char* flag;
  } app_only[] = {{!o.from.empty(), "--from"}, {!o.params.empty(), "--params"}, {o.refine_only, "--refine-only"},
                  {o.hessian != "limited-memory", "--hessian"},
                  {o.snap_hessian != "exact", "--snap-hessian"}};
  // (and --coarse is a plant file's: run_collocate refuses it for a case config)
  for (const auto& f : app_only)
    if (f.set)
      throw ConfigError(o.common.config, f.flag, "is for the APP's case configs; a plant file's swing-up (docs/plants.md) does not take it");
  ChainCollocateRequest q;
  q.config = o.common.config, q.out = o.out, q.summary = o.summary;
  q.torque_limit = o.torque_limit, q.rate_hz = o.rate_hz;
  q.steps = o.steps, q.free_steps = o.free_steps > 0 ? o.free_steps : o.steps, q.segment = o.segment, q.coarse = o.coarse;
  q.print_level = o.print_level, q.objective = o.objective, q.smoothness = o.smoothness;
  q.guess_noise = o.guess_noise_set ? o.guess_noise : -1, q.max_defect = o.max_defect, q.max_seconds = o.max_seconds;
  q.objective_scaling = o.objective_scaling, q.fast_free_directions = o.free_step_computation == "fast";
  q.keep_failed = o.keep_failed, q.quiet = o.common.quiet, q.seed = o.common.seed;
  // The ensemble: the APP's --robust-* flags, --robust-level as the spread on every mass,
  // length and inertia (docs/plants.md, 'Robust nominals').
  q.robust.members = o.robust.members, q.robust.validation = o.robust.validation, q.robust.spread = o.robust.level;
  q.robust.rounds = o.robust.rounds, q.robust.weight = o.robust.weight, q.robust.terminal_weight = o.robust.terminal_weight;
  q.robust.tolerance = o.robust.tolerance, q.robust.seed = o.common.seed;
  q.robust.hessian = *parse_name(collocation::kHessianNames, o.robust_hessian);
  return run_collocate_chain(q);
}

// The ensemble's options: the --robust-* flags, the seed, and the feedback the case flies.
RobustNominalOptions robust_options(const Config& cfg, const CollocateOptions& o) {
  RobustNominalOptions ro = o.robust;
  ro.seed = o.common.seed;
  ro.hessian = *parse_name(collocation::kHessianNames, o.robust_hessian);
  ro.tvlqr = cfg.controllers.of<Tvlqr>();
  return ro;
}

int run_collocate(const CollocateOptions& o) {
  if (o.common.threads > 0) omp_set_num_threads(o.common.threads);  // the ensemble's own OpenMP regions
  const Config cfg = load_config(o.common.config);
  const TrajectoryParams start = o.params.empty() ? cfg.trajectory : load_params_file(o.params);
  const CollocationOptions co = solver_options(cfg, o);
  const double rate = co.rate_hz > 0 ? co.rate_hz : 1000.0;
  const int samples = std::max(4, static_cast<int>(std::lround(std::clamp(start.ts, cfg.problem.ts_min,
                                                                           cfg.problem.ts_max) * rate)));
  const NominalFile from = o.from.empty() ? NominalFile{} : read_nominal_file(o.from);
  if (o.refine_only) {
    if (o.from.empty()) throw ConfigError("--refine-only", "--from", "is missing; --refine-only refines a nominal file");
    return refine_only(cfg, o, co, from);
  }
  Samples6 guess = o.from.empty() ? guess_from_trajectory(cfg.problem, start, samples) : from.samples;
  if (o.guess_noise > 0) perturb_guess(guess, o.common.seed, o.guess_noise);
  const RobustNominalOptions ro = robust_options(cfg, o);
  RobustNominalResult rn;
  const CollocationResult r = ro.members > 0 ? robust_from(cfg, guess, !o.from.empty(), co, ro, rn, o.common.quiet)
                                             : collocate_swing_up(cfg.problem, guess, co);
  const bool verified = r.solve.success && r.check.max_defect <= o.max_defect;
  nlohmann::json meta = meta_json(cfg, start, o.from, o.guess_noise, o.common.seed, co, r, o.out);
  if (ro.members > 0) {
    meta["robust"] = robust_json(ro, rn);
    // More rounds on an ensemble nominal with the same ensemble continue its record.
    const nlohmann::json& before = from.meta.contains("robust") ? from.meta["robust"] : nlohmann::json();
    if (before.is_object() && before.value("members", -1) == ro.members && before.value("seed", 0ULL) == ro.seed &&
        before.value("level", -1.0) == ro.level && before.contains("rounds")) {
      nlohmann::json all = before["rounds"];
      for (const auto& r : meta["robust"]["rounds"]) all.push_back(r);
      meta["robust"]["rounds"] = all;
      if (from.meta.contains("start")) meta["start"] = rebased_start(from.meta["start"], o.from, o.out);
    }
  }
  end_progress(o.common.quiet);
  if (!o.common.quiet)
    std::printf("%s: Ipopt %s after %d iterations (both solves), %.1f s (Ipopt %.1f s); t_s = %.4f s (free: %.4f), %d samples, effort %.6g N^2 m^2 s, "
                "max |tau1| %.4g N m\n  re-integrated: max sample defect %.3g (sample %d), open-loop terminal error "
                "%.3g (L1)\n",
                cfg.name.c_str(), r.solve.status.c_str(), r.solve.iterations, r.seconds, r.solve.seconds, r.samples.T, r.ts_free,
                r.samples.samples(), r.solve.effort, r.check.max_torque, r.check.max_defect, r.check.worst_sample,
                r.check.terminal_error_l1);
  if (!o.common.quiet && r.refinement.iterations > 0)
    std::printf("  open-loop refinement: %d Newton steps, %.1f s, terminal error (L1) %.3g -> %.3g%s\n",
                r.refinement.iterations, r.refinement.seconds, r.refinement.error_before, r.refinement.error_after,
                r.refinement.converged ? ""
                : r.refinement.stalled ? " (stalled above its tolerance, within its acceptance: kept)"
                : r.refinement.applied ? " (above its tolerance, within its acceptance: kept)"
                                       : " (not within its acceptance: not kept)");
  if (!o.summary.empty()) write_file_atomically(o.summary, meta.dump(2) + "\n");
  write_nominal(cfg, o, meta, r.samples, verified);
  const std::string kept = o.keep_failed ? "" : "; no nominal written";
  if (!r.solve.success)
    throw std::runtime_error("collocation failed: Ipopt " + r.solve.status + ", constraint violation at its last iterate " +
                             std::to_string(r.solve.max_defect) + kept);
  if (!verified)
    throw std::runtime_error(defect_refused(r.check.max_defect, o.max_defect) + kept);
  return 0;
}

// The ensemble (robust) solve's options (docs/collocation.md, 'Robust nominals: an
// ensemble transcription').
void add_robust_options(CLI::App& sub, CollocateOptions& o) {
  sub.add_option("--robust-members", o.robust.members,
                 "ensemble: this many perturbed plants fly the nominal under its TVLQR while it is re-solved; 0: off")
      ->check(in_range(0, 64))->capture_default_str();
  sub.add_option("--robust-validation", o.robust.validation,
                 "held-out plants: the round whose nominal they fly best is kept")
      ->check(in_range(1, 100000))->capture_default_str();
  sub.add_option("--robust-level", o.robust.level, "the members' mass and inertia spread (relative, uniform)")
      ->check(in_range(0.0, 0.5))->capture_default_str();
  sub.add_option("--robust-rounds", o.robust.rounds, "ensemble solves, the TVLQR redesigned between them")
      ->check(in_range(1, 20))->capture_default_str();
  sub.add_option("--robust-weight", o.robust.weight, "weight of the members' mean squared deviation")
      ->check(in_range(0.0, 1e6))->capture_default_str();
  sub.add_option("--robust-terminal-weight", o.robust.terminal_weight, "the deviation at t_s counts this many times")
      ->check(in_range(0.0, 1e6))->capture_default_str();
  sub.add_option("--robust-tolerance", o.robust.tolerance, "Ipopt's tol in the ensemble solves")
      ->check(in_range(1e-12, 1e-2))->capture_default_str();
  sub.add_option("--robust-hessian", o.robust_hessian,
                 "the ensemble solves' Hessian: limited-memory (Ipopt's L-BFGS over all variables) | exact (the members' "
                 "segments differenced from their analytic Jacobians; slower on the APP: docs/collocation.md)")
      ->check(CLI::IsMember(names_of(collocation::kHessianNames)))->capture_default_str();
}

void add_options(CLI::App& sub, CollocateOptions& o) {
  sub.add_option("--out", o.out, "nominal file (JSON) to write")->required();
  sub.add_option("--summary", o.summary, "also write the solve's figures (JSON, no samples)");
  sub.add_option("--from", o.from, "start from this nominal file (a continuation: e.g. a lower --torque-limit)")
      ->check(CLI::ExistingFile);
  sub.add_option("--params", o.params, "start from this eq. (6) vector (JSON \"params\") instead of [trajectory]");
  sub.add_option("--torque-limit", o.torque_limit, "|tau1| bound [N m] on every sample; 0: none (default: [actuator])")
      ->check(in_range(0.0, 1e5));
  sub.add_option("--rate", o.rate_hz, "control rate [Hz]: the sample grid (default: [simulation] rate_hz)")
      ->check(in_range(10.0, 1e5));
  sub.add_option("--steps", o.steps, "RK4 steps per sample (the nominal's, and the snapped re-solve's)")
      ->check(in_range(1, 64))->capture_default_str();
  sub.add_option("--free-steps", o.free_steps,
                 "RK4 steps per sample of the free-time solve, whose end the snapped re-solve on --steps moves; 0: --steps")
      ->check(in_range(0, 64))->capture_default_str();
  sub.add_option("--free-step-computation", o.free_step_computation,
                 "the free-time solve's search directions: fast (one KKT solve, no iterative refinement; Ipopt's "
                 "fast_step_computation) | refined (Ipopt's default); the snapped re-solve refines its own")
      ->check(CLI::IsMember({"fast", "refined"}))->capture_default_str();
  sub.add_option("--coarse", o.coarse,
                 "plant files: the free-time solve on a grid this many times coarser, the snapped re-solve at --rate "
                 "from it (default 4; 1: one grid)")
      ->check(in_range(1, 16));
  sub.add_option("--segment", o.segment, "samples per shooting segment (the torque is linear between segment ends)")
      ->check(in_range(1, 1000))->capture_default_str();
  sub.add_option("--objective", o.objective, "effort (integral of tau1^2) | peak (max |tau1|)")
      ->check(CLI::IsMember(names_of(collocation::kObjectiveNames)))->capture_default_str();
  sub.add_option("--hessian", o.hessian,
                 "the free-time solve's Hessian: limited-memory (Ipopt's L-BFGS) | exact (segments differenced from "
                 "their analytic Jacobians)")
      ->check(CLI::IsMember(names_of(collocation::kHessianNames)))->capture_default_str();
  sub.add_option("--snap-hessian", o.snap_hessian, "the snapped re-solve's Hessian (the same choices)")
      ->check(CLI::IsMember(names_of(collocation::kHessianNames)))->capture_default_str();
  sub.add_option("--smoothness", o.smoothness, "weight [s^2] of the integral of (dtau1/dt)^2")
      ->check(in_range(0.0, 1e3))->capture_default_str();
  sub.add_option("--guess-noise", o.guess_noise,
                 "amplitude [N m] of a seeded smooth perturbation of the initial torque guess (a restart)")
      ->check(in_range(0.0, 1e4))->capture_default_str()
      ->each([&o](const std::string&) { o.guess_noise_set = true; });
  sub.add_option("--max-defect", o.max_defect, "refuse a nominal whose re-integrated sample defect exceeds this")
      ->check(positive())->capture_default_str();
  sub.add_option("--max-seconds", o.max_seconds, "Ipopt's time limit per solve [s]")
      ->check(positive())->capture_default_str();
  sub.add_option("--objective-scaling", o.objective_scaling,
                 "Ipopt's obj_scaling_factor for the free and snapped solves (default: 100 for effort, 1 for peak)")
      ->check(in_range(1e-6, 1e6));
  sub.add_option("--print-level", o.print_level, "Ipopt's own output (0 to 12)")->check(in_range(0, 12));
  add_robust_options(sub, o);
  sub.add_option("--refine-iterations", o.refine_iterations,
                 "Newton steps on the torques so the open-loop flight arrives (0: no refinement)")
      ->check(in_range(0, 100))->capture_default_str();
  sub.add_option("--refine-precision", o.refine_precision,
                 "the refined flight's arithmetic: extended (long double) or double")
      ->check(CLI::IsMember({"extended", "double"}))->capture_default_str();
  sub.add_flag("--refine-only", o.refine_only, "no solve: refine and check the --from nominal, keeping its record");
  sub.add_flag("--keep-failed", o.keep_failed, "write the nominal even when the solve or the check fails");
}
}  // namespace

Runner register_collocate(CLI::App& app) {
  auto o = std::make_shared<CollocateOptions>();
  CLI::App* sub = app.add_subcommand(
      "collocate", "torque-limited swing-up by direct multiple shooting (RK4, Ipopt), written as a nominal file");
  add_common_options(*sub, o->common);
  add_options(*sub, *o);
  sub->footer("Starts from the config's [trajectory] (eq. 6 with its correction), t_s free in [case] ts_interval,\n"
              "then t_s snapped to whole control samples and re-solved. Exit 1 with Ipopt's status when the\n"
              "problem is infeasible or the re-integration check fails; no file then. docs/collocation.md.");
  return [o] {
    if (is_chain_plant_file(o->common.config)) return run_plant_file(*o);
    if (o->coarse >= 0)
      throw ConfigError(o->common.config, "--coarse", "is for a plant file's swing-up (docs/plants.md, 'Swing-up'); a case config's does not take it");
    return run_collocate(*o);
  };
}

}  // namespace swingup::cli
