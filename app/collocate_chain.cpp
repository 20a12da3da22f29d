#include "collocate_chain.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/optimisation/chain_collocation.hpp"

namespace swingup::cli {

namespace {

ChainCollocationOptions options_of(const ChainCollocateRequest& q) {
  ChainCollocationOptions o;
  o.rate_hz = q.rate_hz > 0 ? q.rate_hz : o.rate_hz;
  o.steps = q.steps, o.free_steps = q.free_steps, o.segment = q.segment;
  if (q.coarse >= 0) o.coarse = q.coarse;
  o.torque_limit = q.torque_limit;
  o.seed = q.seed, o.max_defect = q.max_defect;
  if (q.guess_noise >= 0) o.guess_noise = q.guess_noise;
  o.objective.kind = *parse_name(collocation::kObjectiveNames, q.objective);
  o.objective.smoothness = q.smoothness;
  o.solver.max_seconds = q.max_seconds;
  o.solver.max_iterations = 1500;  // per attempt: converged solves took 250-1400 (docs/plants.md, 'Swing-up')
  o.solver.print_level = q.print_level;
  o.solver.fast_step_computation = q.fast_free_directions;
  if (q.objective_scaling > 0) o.solver.objective_scaling = q.objective_scaling;  // else the library's, as for the APP
  if (!q.quiet && stderr_is_terminal())
    o.solver.progress = [](int iteration, double violation) {
      std::fprintf(stderr, "\r\033[K  Ipopt: iteration %d, constraint violation %.2e", iteration, violation);
    };
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError("command line", "", e.what());
  }
  return o;
}

template <int N>
nlohmann::json nominal_json(const ChainPlantConfig& cfg, const ChainCollocateRequest& q, const ChainCollocationOptions& o,
                            const ChainCollocationResult<N>& r, bool with_samples) {
  namespace fs = std::filesystem;
  const fs::path out_dir = fs::absolute(q.out).parent_path();
  nlohmann::json x = nlohmann::json::array();
  if (with_samples)
    for (const auto& s : r.samples.x) x.push_back(std::vector<double>(s.data(), s.data() + 2 * N));
  nlohmann::json j = {
      {"kind", "chain-nominal"},
      {"plant", cfg.name},
      {"plant_file", fs::absolute(q.config).lexically_relative(out_dir).generic_string()},
      {"links", N},
      {"rate_hz", o.rate_hz},
      {"torque_limit", o.torque_limit >= 0 ? o.torque_limit : cfg.chain_case.torque_limit},
      {"T", r.samples.T},
      {"seed", o.seed},
      {"guess_noise", o.guess_noise},
      {"integration", {{"method", "rk4"}, {"steps_per_sample", o.steps}, {"free_solve_steps_per_sample", o.free_steps}, {"free_solve_coarse", o.coarse}}},
      {"solver", {{"status", r.solve.status}, {"iterations", r.solve.iterations}, {"seconds", r.solve.seconds},
                  {"effort", r.solve.effort}, {"T_free", r.T_free}, {"objective", q.objective},
                  {"objective_scaling", collocation::with_objective_scaling(o.solver, o.objective.kind).objective_scaling}, {"attempts", r.attempts}}},
      {"check", {{"max_defect", r.max_defect}, {"worst_sample", r.worst_sample}, {"peak_torque", r.peak_torque},
                 {"verify", "ARKODE Fehlberg 7(8), rtol = atol = 1e-12, per sample"}}}};
  if (with_samples) j["samples"] = {{"x", x}, {"u", r.samples.u}};
  return j;
}

template <int N>
int finish(const ChainPlantConfig& cfg, const ChainCollocateRequest& q, const ChainCollocationOptions& o,
           const ChainCollocationResult<N>& r, const nlohmann::json& robust) {
  if (!q.quiet && stderr_is_terminal()) std::fprintf(stderr, "\r\033[K");
  const bool verified = r.solve.success && r.max_defect <= o.max_defect;
  if (!q.quiet)
    std::printf("%s: Ipopt %s after %d iterations (%d attempt%s and the snap), %.1f s; T = %.3f s (free: %.4f), %d samples, "
                "max |tau| %.4g N m\n  re-integrated: max sample defect %.3g (sample %d)\n",
                cfg.name.c_str(), r.solve.status.c_str(), r.solve.iterations, r.attempts, r.attempts > 1 ? "s" : "", r.seconds,
                r.samples.T, r.T_free,
                r.samples.samples(), r.peak_torque, r.max_defect, r.worst_sample);
  const auto json = [&](bool samples) {
    nlohmann::json j = nominal_json<N>(cfg, q, o, r, samples);
    if (!robust.is_null()) j["robust"] = robust;
    return j;
  };
  if (!q.summary.empty()) write_file_atomically(q.summary, json(false).dump(2) + "\n");
  if (verified || q.keep_failed) write_file_atomically(q.out, json(true).dump(1) + "\n");
  const std::string kept = q.keep_failed ? "" : "; no nominal written";
  if (!r.solve.success) throw std::runtime_error("collocation failed: Ipopt " + r.solve.status + kept);
  if (!verified)
    throw std::runtime_error("the nominal's re-integrated sample defect " + std::to_string(r.max_defect) +
                             " exceeds --max-defect" + kept);
  return 0;
}

template <int N>
struct RobustOutcome {
  ChainCollocationResult<N> result;
  nlohmann::json summary;  ///< the nominal's "robust" entry
};

// The ensemble rounds from the verified plain nominal r (docs/plants.md, 'Robust nominals'):
// the kept round's nominal (the plain one if none solved) and the rounds' figures.
template <class Plant, int N = Plant::kDof>
RobustOutcome<N> robust(const Plant& c, const ChainPlantConfig& cfg, const ChainCollocateRequest& q,
                        const ChainCollocationOptions& o, const ChainCollocationResult<N>& r) {
  ChainCollocationOptions eo = o;
  eo.solver.progress = nullptr;
  if (!q.quiet) std::printf("%s: plain nominal verified (%.1f s); ensemble of %d chains, %d rounds ...\n", cfg.name.c_str(), r.seconds,
                            q.robust.members, q.robust.rounds);
  const ChainRobustResult<N> rr = robust_chain_nominal(c, cfg.chain_case, r.samples, eo, q.robust);
  nlohmann::json summary = {{"members", q.robust.members}, {"validation", q.robust.validation}, {"spread", q.robust.spread},
                         {"seed", q.robust.seed}, {"margin", q.robust.margin}, {"weight", q.robust.weight}, {"terminal_weight", q.robust.terminal_weight},
                         {"hessian", name_of(collocation::kHessianNames, q.robust.hessian)},
                         {"plain_seconds", r.seconds}, {"plain_effort", r.solve.effort},
                         {"start_validation_median", rr.start_validation}, {"kept_round", rr.kept_round}};
  nlohmann::json rounds = nlohmann::json::array();
  for (const RobustRound& x : rr.rounds)
    rounds.push_back({{"status", x.solve.status}, {"iterations", x.solve.iterations}, {"seconds", x.seconds},
                      {"member_error_before", x.member_error_before}, {"member_error_after", x.member_error_after},
                      {"validation_median", std::isfinite(x.validation_median) ? nlohmann::json(x.validation_median) : nlohmann::json()}});
  summary["rounds"] = rounds;
  if (!q.quiet)
    std::printf("  held-out median |x(T) - x*|_1: %.3g on the plain nominal, round %d kept\n", rr.start_validation, rr.kept_round);
  RobustOutcome<N> out{rr.result, summary};
  out.result.seconds += r.seconds;
  if (rr.kept_round == 0) out.result.solve = r.solve;  // no round solved: the plain nominal stands, as solved
  return out;
}

}  // namespace

int run_collocate_chain(const ChainCollocateRequest& q) {
  const ChainPlantConfig cfg = load_chain_config(q.config);
  const ChainCollocationOptions o = options_of(q);
  const AnyPlantModel model = make_any_plant_model(cfg.params);
  return std::visit(
      [&](const auto& c) {
        constexpr int N = std::decay_t<decltype(c)>::kDof;
        ChainCollocationResult<N> r;
        try {
          r = collocate_chain(c, cfg.chain_case, o);
        } catch (const std::invalid_argument& e) {  // a plant the transcription cannot take, or too many samples
          throw ConfigError(q.config, "", e.what());
        }
        if (q.robust.members == 0 || !r.solve.success || !(r.max_defect <= o.max_defect)) return finish<N>(cfg, q, o, r, nullptr);
        const RobustOutcome<N> e = robust(c, cfg, q, o, r);
        return finish<N>(cfg, q, o, e.result, e.summary);
      },
      model);
}

}  // namespace swingup::cli
