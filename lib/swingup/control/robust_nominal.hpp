#pragma once
// Robust nominals by an ensemble transcription (beyond the paper; docs/collocation.md,
// 'Robust nominals: an ensemble transcription'): the nominal is re-solved together
// with M perturbed plants that fly it under the TVLQR designed on it, with their
// deviations in the objective (optimisation/ensemble_shooting.hpp). The TVLQR is held
// fixed during a solve and redesigned on the new nominal for the next round; t_s stays
// on the control grid of the starting nominal.
#include <cstdint>
#include <vector>

#include "swingup/control/tvlqr.hpp"
#include "swingup/optimisation/collocation.hpp"

namespace swingup {

struct RobustNominalOptions {
  int members = 4;            ///< perturbed plants in the ensemble
  double level = 0.10;        ///< their mass and inertia spread (relative, uniform per link)
  std::uint64_t seed = 1;     ///< of the draws (perturbed_plants)
  int rounds = 2;             ///< solve, redesign the TVLQR, solve again ...
  double weight = 1.0;        ///< of the members' mean weighted squared deviation
  double terminal_weight = 10.0;
  Vec6 deviation_weights = (Vec6() << 1, 1, 1, 0.01, 0.01, 0.01).finished();  ///< [1/rad^2], [s^2/rad^2]
  TvlqrParams tvlqr;          ///< the feedback the members fly (the case's [tvlqr])
};

struct RobustRound {
  collocation::SolveReport solve;
  double seconds = 0;
  double member_error_before = 0;  ///< mean over members of |x_i(t_s) - x*|_1 flown on the round's start
  double member_error_after = 0;   ///< the same at the round's solution (the transcription's)
};

struct RobustNominalResult {
  CollocationResult result;        ///< the last round's (solve: its report; iterations: all rounds')
  std::vector<RobustRound> rounds;
};

/// Mean over `plants` of |x(t_s) - x*|_1 when each flies `nominal` under the TVLQR
/// designed on it (a zero-order hold on the nominal's own grid, no saturation): what
/// the ensemble's objective pulls down, computed by plain forward integration.
double mean_member_error(const SwingUpProblem& p, const Samples6& nominal, const std::vector<PlantParams>& plants,
                         const TvlqrParams& tvlqr, int steps);

/// Rounds of the ensemble solve from a verified nominal `start` (see the header comment).
RobustNominalResult robust_nominal(const SwingUpProblem& p, const Samples6& start, const CollocationOptions& co,
                                   const RobustNominalOptions& ro);

}  // namespace swingup
