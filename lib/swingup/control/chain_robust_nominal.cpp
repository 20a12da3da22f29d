#include "swingup/control/chain_robust_nominal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "swingup/invalid_option.hpp"
#include "swingup/optimisation/ensemble_shooting.hpp"
#include "swingup/numerics/rk4.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup {

void ChainRobustOptions::validate() const {
  const char* S = "ChainRobustOptions";
  require_option(members >= 1 && members <= 64, S, "members", members, "[1, 64]");
  require_option(validation >= 0 && validation <= 100000, S, "validation", validation, "[0, 100000]");
  require_option(spread >= 0 && spread <= 0.5, S, "spread", spread, "[0, 0.5] (relative)");
  require_option(rounds >= 1 && rounds <= 20, S, "rounds", rounds, "[1, 20]");
  require_option(weight >= 0 && weight <= 1e6, S, "weight", weight, "[0, 1e6]");
  require_option(terminal_weight >= 0 && terminal_weight <= 1e6, S, "terminal_weight", terminal_weight, "[0, 1e6]");
  require_option(angle_weight >= 0 && angle_weight < 1e12, S, "angle_weight", angle_weight, "[0, 1e12)");
  require_option(velocity_weight >= 0 && velocity_weight < 1e12, S, "velocity_weight", velocity_weight, "[0, 1e12)");
  require_option(tolerance >= 1e-12 && tolerance <= 1e-2, S, "tolerance", tolerance, "[1e-12, 1e-2]");
  require_option(margin >= 0 && margin < 1, S, "margin", margin, "[0, 1)");
  tvlqr.validate();
}

template <class Plant>
std::vector<double> chain_flight_errors(const std::vector<Plant>& plants, int joint, const Samples<2 * Plant::kDof>& s,
                                        const std::vector<Eigen::Matrix<double, 1, 2 * Plant::kDof>>& K, int steps, double limit) {
  constexpr int N = Plant::kDof;
  const double h = s.T / (s.samples() * steps), lim = limit > 0 ? limit : INFINITY;
  std::vector<double> out;
  for (const Plant& plant : plants) {
    const PlantInputModel<Plant> m{&plant, joint};
    Eigen::Matrix<double, 2 * N, 1> y = s.x.front();
    for (int j = 0; j < s.samples() && y.allFinite(); ++j)
      rk4::integrate<2 * N>(m, y, std::clamp(s.u[j] - K[j].dot(y - s.x[j]), -lim, lim), h, steps);
    Eigen::Matrix<double, 2 * N, 1> e = y - s.x.back();
    for (int i = 0; i < N; ++i)
      if (Plant::is_angle(i)) e(i) = wrap_to_upright(e(i));
    out.push_back(y.allFinite() ? e.template lpNorm<1>() : INFINITY);
  }
  return out;
}

namespace {
template <class Plant>
std::vector<Plant> draws(const typename Plant::Params& p, const ChainRobustOptions& ro, int n, std::uint64_t first) {
  std::vector<Plant> out;
  for (int i = 0; i < n; ++i) out.push_back(make_model(perturbed_plant(p, ro.spread, ro.seed, first + static_cast<std::uint64_t>(i))));
  return out;
}

template <class Plant, int N = Plant::kDof>
double median_error(const std::vector<Plant>& plants, int joint, const Samples<2 * N>& s,
                    const std::vector<Eigen::Matrix<double, 1, 2 * N>>& K, int steps, double limit) {
  if (plants.empty()) return NAN;
  std::vector<double> e = chain_flight_errors(plants, joint, s, K, steps, limit);
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}
// T fixed at the start's; the nominal's bound leaves the margin to the feedback (the
// members clip at the full limit in the flights that judge them).
collocation::ShootingSetup ensemble_setup(const ChainCollocationOptions& co, const ChainRobustOptions& ro, double limit, double T) {
  collocation::ShootingSetup setup;
  setup.bounds = {limit > 0 ? (1 - ro.margin) * limit : 0.0, T, T};
  setup.objective = co.objective;
  setup.steps = co.steps, setup.segment = co.segment;
  setup.input_scale = limit > 0 ? limit : 1.0;
  return setup;
}
}  // namespace

namespace {
// What every round of one robust solve shares: the nominal chain, its members and
// held-out chains, the transcription's setup and the solver's options.
template <class Plant, int N = Plant::kDof>
struct Ensemble {
  using Gains = std::vector<Eigen::Matrix<double, 1, 2 * N>>;
  const Plant& c;
  const ChainCollocationOptions& co;
  const ChainRobustOptions& ro;
  int joint;
  double limit;
  std::vector<Plant> members, held_out;
  std::vector<PlantInputModel<Plant>> models;
  collocation::ShootingSetup setup;
  collocation::SolveOptions solver;
  Eigen::Matrix<double, 2 * N, 1> W;

  Ensemble(const Plant& c_, const ChainCase& cs, double T, const ChainCollocationOptions& co_, const ChainRobustOptions& ro_)
      : c(c_), co(co_), ro(ro_), joint(single_actuated_joint(c_)), limit(co_.torque_limit >= 0 ? co_.torque_limit : cs.torque_limit),
        // Members: draws 1 .. M; held out: another range of the same stream, never members.
        members(draws<Plant>(c_.params, ro_, ro_.members, 1)), held_out(draws<Plant>(c_.params, ro_, ro_.validation, 1u << 20)),
        setup(ensemble_setup(co_, ro_, limit, T)), solver(co_.solver) {
    for (const Plant& m : members) models.push_back({&m, joint});
    solver.tolerance = ro.tolerance;
    solver.objective_scaling = 1.0;  // its objective carries the members' deviations; measured unscaled
    solver.fast_step_computation = false;
    W << Eigen::Matrix<double, N, 1>::Constant(ro.angle_weight), Eigen::Matrix<double, N, 1>::Constant(ro.velocity_weight);
  }
  Gains gains_on(const Samples<2 * N>& s) const { return design_chain_tvlqr(c, joint, s, co.steps, ro.tvlqr).K; }
  double judged(const Samples<2 * N>& s, const Gains& K) const { return median_error(held_out, joint, s, K, co.steps, limit); }

  // One solve from `current` under its gains; a solved `next` is judged on the held-out
  // chains under the TVLQR designed on it (every flight of a chain nominal redesigns it:
  // the file carries no gains), which is the next round's feedback.
  RobustRound round(const Samples<2 * N>& current, const Gains& gains, Samples<2 * N>& next, Gains& next_gains) const {
    const auto r0 = std::chrono::steady_clock::now();
    RobustRound rr;
    for (double v : chain_flight_errors(members, joint, current, gains, co.steps, limit)) rr.member_error_before += v / ro.members;
    std::vector<Eigen::Matrix<double, 2 * N, 1>> terminal;
    rr.solve = collocation::solve_ensemble_shooting<2 * N>(PlantInputModel<Plant>{&c, joint}, models, current.x.front(), current.x.back(),
                                                           setup, {gains, W, ro.weight, ro.terminal_weight, ro.hessian}, current, solver, next,
                                                           terminal);
    for (const auto& d : terminal) rr.member_error_after += d.template lpNorm<1>() / terminal.size();
    if (rr.solve.success && !next.x.empty()) {
      next_gains = gains_on(next);
      rr.validation_median = judged(next, next_gains);
    }
    rr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    return rr;
  }
};
}  // namespace

template <class Plant>
ChainRobustResult<Plant::kDof> robust_chain_nominal(const Plant& c, const ChainCase& cs, const Samples<2 * Plant::kDof>& start,
                                                    const ChainCollocationOptions& co, const ChainRobustOptions& ro) {
  constexpr int N = Plant::kDof;
  co.validate();
  ro.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const Ensemble<Plant> e(c, cs, start.T, co, ro);
  ChainRobustResult<N> out;
  out.result.samples = start;
  Samples<2 * N> current = start;
  typename Ensemble<Plant>::Gains gains = e.gains_on(current);
  out.start_validation = e.judged(current, gains);
  double best = out.start_validation;  // a round must beat the start to replace it
  int iterations = 0;
  for (int round = 0; round < ro.rounds; ++round) {
    Samples<2 * N> next;
    typename Ensemble<Plant>::Gains next_gains;
    const RobustRound rr = e.round(current, gains, next, next_gains);
    out.rounds.push_back(rr);
    iterations += rr.solve.iterations;
    if (next_gains.empty()) break;  // not solved: the rounds end; the kept round (or the start) stands
    if (!(rr.validation_median >= best)) {
      best = rr.validation_median;
      out.kept_round = round + 1;
      out.result.samples = next;
      out.result.solve = rr.solve;
    }
    current = std::move(next);
    gains = std::move(next_gains);
  }
  if (out.kept_round == 0) {  // the start stands: verified by the caller, its own report
    out.result.solve = collocation::SolveReport{};
    out.result.solve.success = true;
    out.result.solve.status = "start kept";
  }
  out.result.solve.iterations = iterations;
  out.result.T_free = out.result.samples.T;
  out.result.attempts = 1;
  check_chain_samples(c, e.joint, co.verify, out.result);
  out.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

#define SWINGUP_CHAIN_ROBUST(P)                                                                                            \
  template std::vector<double> chain_flight_errors<P>(const std::vector<P>&, int, const Samples<2 * P::kDof>&,              \
                                                      const std::vector<Eigen::Matrix<double, 1, 2 * P::kDof>>&, int, double); \
  template ChainRobustResult<P::kDof> robust_chain_nominal<P>(const P&, const ChainCase&, const Samples<2 * P::kDof>&,        \
                                                              const ChainCollocationOptions&, const ChainRobustOptions&);
SWINGUP_FOR_EACH_PLANT(SWINGUP_CHAIN_ROBUST)
#undef SWINGUP_CHAIN_ROBUST

}  // namespace swingup
