#pragma once
// Robust nominals by an ensemble transcription (beyond the paper; docs/collocation.md,
// 'Robust nominals: an ensemble transcription'): the nominal is re-solved together
// with M perturbed plants that fly it under the TVLQR designed on it, with their
// deviations in the objective (optimisation/ensemble_shooting.hpp). The TVLQR is held
// fixed during a solve and redesigned on the new nominal for the next round; t_s stays
// on the control grid of the starting nominal.
#include <cmath>
#include <cstdint>
#include <vector>

#include "swingup/control/tvlqr.hpp"
#include "swingup/optimisation/collocation.hpp"

namespace swingup {

struct RobustNominalOptions {
  int members = 6;            ///< perturbed plants in the ensemble, the same every round
  /// Held-out plants from the same distribution: after each round they fly the new
  /// nominal, and the round with the least median error at t_s is the result.
  int validation = 100;
  double level = 0.10;        ///< the draws' mass and inertia spread (relative, uniform per link)
  std::uint64_t seed = 1;     ///< of the draws (perturbed_plants)
  int rounds = 2;             ///< solve, redesign the TVLQR, solve again ...
  double weight = 10.0;       ///< of the members' mean weighted squared deviation
  double terminal_weight = 10.0;
  Vec6 deviation_weights = (Vec6() << 1, 1, 1, 0.01, 0.01, 0.01).finished();  ///< [1/rad^2], [s^2/rad^2]
  double tolerance = 1e-6;    ///< Ipopt's tol for the ensemble solves (the defects keep the plain solve's)
  /// The ensemble solves' Hessian (optimisation/ensemble_shooting.hpp).
  collocation::Hessian hessian = collocation::Hessian::LimitedMemory;
  TvlqrParams tvlqr;          ///< the feedback the members fly (the case's [tvlqr])
  /// Throws InvalidOption naming the field, its value and range; robust_nominal calls it
  /// (the ranges of `swingup collocate --robust-*`).
  void validate() const;
};

struct RobustRound {
  collocation::SolveReport solve;
  double seconds = 0;
  double member_error_before = 0;  ///< mean over members of |x_i(t_s) - x*|_1 flown on the round's start
  double member_error_after = 0;   ///< the same at the round's solution (the transcription's)
  double validation_median = NAN;  ///< median |x(t_s) - x*|_1 of the held-out plants on the solution
};

struct RobustNominalResult {
  CollocationResult result;        ///< the last round's (solve: its report; iterations: all rounds')
  std::vector<RobustRound> rounds;
  double start_validation = NAN;  ///< the held-out plants' median error on the start, its TVLQR designed
  int kept_round = 0;             ///< 1-based; 0: no round solved
};

/// |x(t_s) - x*|_1 of each plant flying `nominal` under the gains K (one per sample,
/// a zero-order hold on the nominal's own grid, |u| clamped to `torque_limit` if > 0),
/// by plain forward RK4 integration; +inf for a flight that blows up.
std::vector<double> flight_errors(const SwingUpProblem& p, const Samples6& nominal, const std::vector<PlantParams>& plants,
                                  const std::vector<Row6>& K, int steps, double torque_limit);

/// Rounds of the ensemble solve from a verified nominal `start` (see the header comment).
/// The result is the round whose nominal the held-out plants fly best (rounds can make
/// it worse: docs/collocation.md). A round that Ipopt does not solve ends the rounds; if
/// it is the first, its iterate is the result, unsolved.
RobustNominalResult robust_nominal(const SwingUpProblem& p, const Samples6& start, const CollocationOptions& co,
                                   const RobustNominalOptions& ro);

}  // namespace swingup
