#pragma once
// Finding t_s and eq. (6)'s parameters so that all links arrive upright at rest
// (f < target). Two modes:
//   paper  — Algorithm 1 exactly (IDE over the box bounds, objective f of eq. 11);
//   hybrid — IDE for the global search, then Levenberg-Marquardt on the 6 end-state
//            residuals from the best distinct candidates, with restarts of the whole
//            search under derived seeds until the target is met or the budget ends;
//            optionally (correction_terms > 0, beyond the paper) a terminal-correction
//            stage after each round: LM on the coefficients of trajectory.hpp's
//            terminal correction, t_s and eq. (6) fixed, from the round's best.
// Every result is re-verified at the tighter verify tolerance. The stages live in
// objective.hpp, hybrid_search.hpp and terminal_correction.hpp.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "swingup/optimisation/optimizer_options.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup {

struct OptimizationResult {
  TrajectoryParams params;
  SwitchingCost cost;          ///< at the working tolerance
  SwitchingCost verified;      ///< at the verify tolerance
  double f_robust = NAN;       ///< the mean f over the robust plant set (robust_plants > 0)
  bool ts_in_interval = false;
  bool success = false;        ///< verified f < target and t_s in the interval
  int generations = 0;
  long evaluations = 0;
  double seconds = 0.0;
  int restarts_used = 0;
  std::vector<double> history; ///< best f per generation (hybrid: across restarts, LM as extra points)
  std::vector<std::string> log;  ///< one line per stage, for the record
};

struct OptimizerProgress {
  int generation;
  double best_f;
  long evaluations;
  double seconds;
  const char* stage;
};
using OptimizerMonitor = std::function<void(const OptimizerProgress&)>;

OptimizationResult optimise_trajectory(const SwingUpProblem& problem, const IntegratorOptions& integ,
                                       const IntegratorOptions& verify, const OptimizerOptions& o,
                                       const OptimizerMonitor& monitor = {});

}  // namespace swingup
