#include "swingup/control/robust_nominal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "swingup/invalid_option.hpp"
#include "swingup/optimisation/ensemble_shooting.hpp"
#include "swingup/optimisation/objective.hpp"

namespace swingup {

namespace {

// The TVLQR's gain at each sample start of `s`, designed on the nominal plant.
std::vector<Row6> sample_gains(const SwingUpProblem& p, const Samples6& s, TvlqrParams tp) {
  tp.nominal_feedback = false;  // designed afresh on each round's nominal
  const PlantCoefficients c = coefficients(p.plant);
  const Tvlqr t = design_tvlqr(p.plant, p, nominal_from_samples(c, s), tp);
  std::vector<Row6> K;
  for (int j = 0; j < s.samples(); ++j) K.push_back(t.schedule.gain(j * s.T / s.samples()));
  return K;
}

}  // namespace

std::vector<double> flight_errors(const SwingUpProblem& p, const Samples6& s, const std::vector<PlantParams>& plants,
                                  const std::vector<Row6>& K, int steps, double torque_limit) {
  const double h = s.T / (s.samples() * steps);
  std::vector<double> out;
  for (const PlantParams& pl : plants) {
    const PlantCoefficients m = coefficients(pl);
    Vec6 y = s.x.front();
    for (int j = 0; j < s.samples() && y.allFinite(); ++j) {
      double u = s.u[j] - K[j].dot(y - s.x[j]);
      if (torque_limit > 0) u = std::clamp(u, -torque_limit, torque_limit);
      rk4::integrate<6>(PlantModel{&m}, y, u, h, steps);
    }
    out.push_back(y.allFinite() ? (y - p.target()).cwiseAbs().sum() : INFINITY);
  }
  return out;
}

namespace {
// The median error at t_s of the validation plants flying `s` under `K`.
double validation_median(const SwingUpProblem& p, const Samples6& s, const std::vector<PlantParams>& plants,
                         const std::vector<Row6>& K, const CollocationOptions& co) {
  if (plants.empty()) return NAN;
  std::vector<double> e = flight_errors(p, s, plants, K, co.steps, co.torque_limit);
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

}  // namespace

void RobustNominalOptions::validate() const {
  const char* S = "RobustNominalOptions";
  require_option(members >= 1 && members <= 64, S, "members", members, "[1, 64]");
  require_option(validation >= 0 && validation <= 100000, S, "validation", validation, "[0, 100000]");
  require_option(level >= 0 && level <= 0.5, S, "level", level, "[0, 0.5] (relative)");
  require_option(rounds >= 1 && rounds <= 20, S, "rounds", rounds, "[1, 20]");
  require_option(weight >= 0 && weight <= 1e6, S, "weight", weight, "[0, 1e6]");
  require_option(terminal_weight >= 0 && terminal_weight <= 1e6, S, "terminal_weight", terminal_weight, "[0, 1e6]");
  for (int i = 0; i < 6; ++i)
    require_option(deviation_weights(i) >= 0 && deviation_weights(i) < 1e12, S, "deviation_weights", deviation_weights(i), "[0, 1e12)");
  require_option(tolerance >= 1e-12 && tolerance <= 1e-2, S, "tolerance", tolerance, "[1e-12, 1e-2]");
}

RobustNominalResult robust_nominal(const SwingUpProblem& p, const Samples6& start, const CollocationOptions& co,
                                   const RobustNominalOptions& ro) {
  co.validate();
  ro.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const PlantCoefficients c = coefficients(p.plant);
  const std::vector<PlantParams> draws = perturbed_plants(p.plant, ro.members, ro.level, ro.level, ro.seed);
  // Held out: draws from the same distribution, never members (another range of the stream).
  const std::vector<PlantParams> held_out = perturbed_plants(p.plant, ro.validation, ro.level, ro.level, ro.seed, 1u << 20);
  std::vector<PlantCoefficients> members;
  for (const PlantParams& pl : draws) members.push_back(coefficients(pl));
  std::vector<PlantModel> models;
  for (const PlantCoefficients& m : members) models.push_back(PlantModel{&m});
  const collocation::ShootingSetup setup = shooting_setup(co, start.T, start.T);  // t_s stays the start's
  collocation::SolveOptions solver = co.solver;
  solver.tolerance = ro.tolerance;
  solver.objective_scaling = 1.0;  // its objective carries the members' deviations; measured unscaled
  RobustNominalResult out;
  Samples6 current = start;
  std::vector<Row6> gains = sample_gains(p, current, ro.tvlqr);
  out.start_validation = validation_median(p, current, held_out, gains, co);
  double best = INFINITY;
  int iterations = 0;
  for (int round = 0; round < ro.rounds; ++round) {
    const auto r0 = std::chrono::steady_clock::now();
    if (round > 0) gains = sample_gains(p, current, ro.tvlqr);
    collocation::EnsembleSetup<6> e{gains, ro.deviation_weights, ro.weight, ro.terminal_weight, ro.hessian};
    RobustRound rr;
    const std::vector<double> before = flight_errors(p, current, draws, gains, co.steps, co.torque_limit);
    for (double v : before) rr.member_error_before += v / before.size();
    Samples6 next;
    std::vector<Vec6> terminal;
    rr.solve = collocation::solve_ensemble_shooting<6>(PlantModel{&c}, models, p.x0, p.target(), setup, e, current,
                                                        solver, next, terminal);
    for (const Vec6& d : terminal) rr.member_error_after += d.cwiseAbs().sum() / terminal.size();
    iterations += rr.solve.iterations;
    const bool solved = rr.solve.success && !next.x.empty();
    if (solved) {
      next.feedback = gains;  // the feedback it was made robust for, shipped with it
      rr.validation_median = validation_median(p, next, held_out, gains, co);
    }
    rr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    out.rounds.push_back(rr);
    if (!solved) {  // the rounds end; a first round that failed is the result, as Ipopt left it
      if (round == 0) out.result.samples = next.x.empty() ? current : next, out.result.solve = rr.solve;
      break;
    }
    if (!(rr.validation_median >= best)) {  // the best round on the held-out plants is the result
      best = rr.validation_median;
      out.kept_round = round + 1;
      out.result.samples = next;
      out.result.solve = rr.solve;
    }
    current = next;
  }
  out.result.solve.iterations = iterations;
  out.result.ts_free = out.result.samples.T;
  refine_and_check(p, co, out.result);
  out.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace swingup
