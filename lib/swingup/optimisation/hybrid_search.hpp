#pragma once
// The search for t_s and eq. (6)'s parameters. Paper mode: Algorithm 1 once, over the
// box bounds, on f of eq. (11). Hybrid mode: rounds of IDE, then Levenberg-Marquardt on
// the end-state residuals from the round's best distinct candidates, then (optionally)
// the terminal correction, with restarts under derived seeds until the target is met
// or the time budget ends.
#include <chrono>
#include <cmath>
#include <vector>

#include "swingup/optimisation/trajectory_optimizer.hpp"

namespace swingup {

/// What a search is given; the references must outlive it.
struct SearchSetup {
  std::chrono::steady_clock::time_point t0;  ///< the budget and the progress times count from here
  const SwingUpProblem& problem;
  const IntegratorOptions& integ;
  const IntegratorOptions& verify;
  const OptimizerOptions& o;
  const OptimizerMonitor& monitor;
  std::vector<PlantParams> plant_set;  ///< empty: the nominal plant alone
  int threads;
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

/// The best point of a search.
struct SearchBest {
  std::vector<double> x;          ///< eq. (6)'s packed vector
  TerminalCorrection correction;  ///< empty unless the correction stage found the point
  double f = INFINITY;
};

/// Each adds its generations, evaluations, history, log lines (and restarts_used) to res.
SearchBest paper_search(const SearchSetup& s, OptimizationResult& res);
SearchBest hybrid_search(const SearchSetup& s, OptimizationResult& res);

}  // namespace swingup
