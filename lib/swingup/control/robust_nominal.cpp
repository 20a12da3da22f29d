#include "swingup/control/robust_nominal.hpp"

#include <chrono>

#include "swingup/optimisation/ensemble_shooting.hpp"
#include "swingup/optimisation/objective.hpp"

namespace swingup {

namespace {
Vec6 target_of(const SwingUpProblem& p) { return (Vec6() << p.q_target, Vec3::Zero()).finished(); }

// The TVLQR's gain at each sample start of `s`, designed on the nominal plant.
std::vector<Row6> sample_gains(const SwingUpProblem& p, const Samples6& s, const TvlqrParams& tp) {
  const PlantCoefficients c = coefficients(p.plant);
  const Tvlqr t = design_tvlqr(p.plant, p, nominal_from_samples(c, s), tp);
  std::vector<Row6> K;
  for (int j = 0; j < s.samples(); ++j) K.push_back(t.schedule.gain(j * s.T / s.samples()));
  return K;
}

std::vector<PlantCoefficients> member_coefficients(const SwingUpProblem& p, const RobustNominalOptions& ro) {
  std::vector<PlantCoefficients> c;
  for (const PlantParams& pl : perturbed_plants(p.plant, ro.members, ro.level, ro.level, ro.seed))
    c.push_back(coefficients(pl));
  return c;
}

double member_error(const SwingUpProblem& p, const Samples6& s, const std::vector<PlantCoefficients>& members,
                    const std::vector<Row6>& K, int steps) {
  if (members.empty()) return 0;
  const double h = s.T / (s.samples() * steps);
  double sum = 0;
  for (const PlantCoefficients& m : members) {
    Vec6 y = s.x.front();
    for (int j = 0; j < s.samples() && y.allFinite(); ++j)
      rk4::integrate<6>(PlantModel{&m}, y, s.u[j] - K[j].dot(y - s.x[j]), h, steps);
    sum += y.allFinite() ? (y - target_of(p)).cwiseAbs().sum() : INFINITY;
  }
  return sum / members.size();
}
}  // namespace

double mean_member_error(const SwingUpProblem& p, const Samples6& nominal, const std::vector<PlantParams>& plants,
                         const TvlqrParams& tvlqr, int steps) {
  std::vector<PlantCoefficients> c;
  for (const PlantParams& pl : plants) c.push_back(coefficients(pl));
  return member_error(p, nominal, c, sample_gains(p, nominal, tvlqr), steps);
}

RobustNominalResult robust_nominal(const SwingUpProblem& p, const Samples6& start, const CollocationOptions& co,
                                   const RobustNominalOptions& ro) {
  const auto t0 = std::chrono::steady_clock::now();
  const PlantCoefficients c = coefficients(p.plant);
  const std::vector<PlantCoefficients> members = member_coefficients(p, ro);
  collocation::ShootingSetup setup;
  setup.bounds = {co.torque_limit, start.T, start.T};  // t_s stays on the start's control grid
  setup.objective = co.objective;
  setup.steps = co.steps;
  setup.segment = co.segment;
  setup.input_scale = co.torque_limit > 0 ? co.torque_limit : 100.0;
  RobustNominalResult out;
  Samples6 current = start;
  int iterations = 0;
  for (int round = 0; round < ro.rounds; ++round) {
    const auto r0 = std::chrono::steady_clock::now();
    collocation::EnsembleSetup<6> e;
    e.gains = sample_gains(p, current, ro.tvlqr);
    e.deviation_weights = ro.deviation_weights;
    e.weight = ro.weight;
    e.terminal_weight = ro.terminal_weight;
    RobustRound rr;
    rr.member_error_before = member_error(p, current, members, e.gains, co.steps);
    std::vector<PlantModel> models;
    for (const PlantCoefficients& m : members) models.push_back(PlantModel{&m});
    Samples6 next;
    std::vector<Vec6> terminal;
    rr.solve = collocation::solve_ensemble_shooting<6>(PlantModel{&c}, models, p.x0, target_of(p), setup, e, current,
                                                        co.solver, next, terminal);
    for (const Vec6& d : terminal) rr.member_error_after += d.cwiseAbs().sum() / terminal.size();
    rr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    iterations += rr.solve.iterations;
    out.rounds.push_back(rr);
    if (!rr.solve.success || next.x.empty()) {
      out.result.samples = next.x.empty() ? current : next;
      out.result.solve = rr.solve;
      break;
    }
    current = next;
    out.result.samples = current;
    out.result.solve = rr.solve;
  }
  out.result.solve.iterations = iterations;
  out.result.ts_free = out.result.samples.T;
  if (!out.result.samples.x.empty()) out.result.check = check_nominal(c, out.result.samples, target_of(p), co.verify);
  out.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace swingup
