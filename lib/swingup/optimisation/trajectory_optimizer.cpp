#include "swingup/optimisation/trajectory_optimizer.hpp"

#include <algorithm>
#include <chrono>

#include "swingup/optimisation/hybrid_search.hpp"
#include "swingup/optimisation/objective.hpp"

namespace swingup {

OptimizationResult optimise_trajectory(const SwingUpProblem& problem, const IntegratorOptions& integ,
                                       const IntegratorOptions& verify, const OptimizerOptions& o,
                                       const OptimizerMonitor& monitor) {
  o.validate();
  integ.validate();
  verify.validate();
  const SearchSetup s{std::chrono::steady_clock::now(),
                      problem,
                      integ,
                      verify,
                      o,
                      monitor,
                      o.robust_plants > 0 ? robust_plant_set(problem.plant, o) : std::vector<PlantParams>{},
                      std::max(1, o.ide.threads)};
  OptimizationResult res;
  const SearchBest best = o.mode == OptimizerMode::Paper ? paper_search(s, res) : hybrid_search(s, res);
  res.params = unpack(best.x.data(), o.n_gauss);
  res.params.correction = best.correction;
  PassivePredictor p(problem, integ), pv(problem, verify);
  res.cost = evaluate_switching_cost(p, res.params);
  res.verified = evaluate_switching_cost(pv, res.params);
  if (o.robust_plants > 0) {  // with the terminal correction, which the packed vector lacks
    std::vector<PassivePredictor> ws = plant_workers(problem, s.plant_set, integ);
    Eigen::VectorXd r;
    res.f_robust = stacked_end_residual(ws, res.params, r) ? mean_l1(r) : INFINITY;
  }
  res.ts_in_interval = res.params.ts >= problem.ts_min && res.params.ts <= problem.ts_max;
  res.success = res.verified.f < o.ide.target && res.ts_in_interval;
  res.seconds = s.seconds();
  return res;
}

}  // namespace swingup
