#pragma once
// The terminal-correction stage (hybrid mode, beyond the paper): LM on the coefficients
// of trajectory.hpp's terminal correction, t_s and eq. (6) fixed, started from a
// round's best LM end points.
#include <cmath>
#include <vector>

#include "swingup/optimisation/levenberg_marquardt.hpp"
#include "swingup/optimisation/optimizer_options.hpp"
#include "swingup/trajectory/passive_prediction.hpp"

namespace swingup {

/// The terminal-correction stage on one start: LM on p.correction.c (p.correction.terms
/// and .power set by the caller; t_s and eq. 6 fixed) against the end-state residuals
/// of every predictor in `plants` (one plant: the nominal; several: a robust
/// correction, least squares over the set). Writes the solved coefficients into p.
LmResult solve_terminal_correction(std::vector<PassivePredictor>& plants, TrajectoryParams& p, const LmOptions& o);

/// What one run of the stage found.
struct CorrectionOutcome {
  double best_f = INFINITY;  ///< the smallest f over all attempts
  bool picked = false;       ///< false: no attempt was made
  TrajectoryParams params;   ///< the chosen attempt (with its correction) ...
  double f = INFINITY;       ///< ... and its f at the verify tolerance
  long evaluations = 0;      ///< residual evaluations of all attempts
};

/// The stage with its predictors, one set per thread and plant, built once and reused
/// by every round.
class CorrectionStage {
 public:
  /// o must outlive the stage; plant_set empty: the nominal plant alone.
  CorrectionStage(const SwingUpProblem& problem, const std::vector<PlantParams>& plant_set,
                  const IntegratorOptions& integ, const IntegratorOptions& verify, const OptimizerOptions& o,
                  int threads);
  /// One attempt per (candidate, envelope power) from the best o.correction_candidates
  /// of `polished`, each scored at the verify tolerance. All attempts run and the
  /// choice depends on their results only, so it is the same on any thread count.
  CorrectionOutcome run(const std::vector<LmResult>& polished);

 private:
  const OptimizerOptions& o_;
  int threads_;
  std::vector<std::vector<PassivePredictor>> correctors_, verifiers_;  // [thread][plant]
};

}  // namespace swingup
