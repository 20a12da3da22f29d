#pragma once
// Robust chain nominals by the APP's ensemble transcription (optimisation/ensemble_shooting.hpp;
// docs/plants.md, 'Robust nominals'): a verified chain nominal re-solved together with M
// perturbed chains that fly it under the TVLQR designed on it (chain_tvlqr.hpp), their
// deviations in the objective; the TVLQR is held fixed during a solve and redesigned on
// the new nominal for the next round, and the round whose nominal held-out chains fly
// best is the result. T stays the start's (its samples).
#include <cstdint>
#include <vector>

#include "swingup/control/chain_tvlqr.hpp"
#include "swingup/control/robust_nominal.hpp"
#include "swingup/optimisation/chain_collocation.hpp"

namespace swingup {

struct ChainRobustOptions {
  int members = 6;          ///< perturbed chains in the ensemble, the same every round
  int validation = 100;     ///< held-out chains from the same distribution
  double spread = 0.10;     ///< relative, uniform, on every mass, length and inertia (perturbed_plant's)
  std::uint64_t seed = 1;   ///< of the draws
  int rounds = 2;
  double weight = 10.0;     ///< of the members' mean weighted squared deviation
  double terminal_weight = 10.0;
  double angle_weight = 1.0, velocity_weight = 0.01;  ///< W's diagonal [1/rad^2], [s^2/rad^2]
  double tolerance = 1e-6;  ///< Ipopt's tol for the ensemble solves
  collocation::Hessian hessian = collocation::Hessian::LimitedMemory;  ///< ensemble_shooting.hpp
  /// The share of the torque limit left to the feedback: the ensemble's nominal keeps
  /// |u| <= (1 - margin) limit (the transcription does not model the members' saturation;
  /// a nominal at the limit leaves the TVLQR nothing: docs/plants.md, 'Robust nominals').
  double margin = 0.2;
  ChainLqrWeights tvlqr;    ///< the feedback the members fly
  /// Throws InvalidOption naming the field, its value and range.
  void validate() const;
};

template <int N>
struct ChainRobustResult {
  ChainCollocationResult<N> result;  ///< the kept round's (solve.iterations: all rounds'), re-integrated
  std::vector<RobustRound> rounds;
  double start_validation = NAN;     ///< the held-out chains' median error at T on the start
  /// 1-based; 0: the start (no round solved, or none the held-out chains fly better), with
  /// result.solve's status "start kept". Without held-out chains the last solved round.
  int kept_round = 0;
};

/// |x(T) - x_goal|_1 (angles wrapped) of each chain flying `s` under the gains K (one per
/// sample, held), |u| clipped to `limit` if > 0, RK4 at `steps` per sample; +inf if it blows up.
template <class Plant>
std::vector<double> chain_flight_errors(const std::vector<Plant>& plants, int joint, const Samples<2 * Plant::kDof>& s,
                                        const std::vector<Eigen::Matrix<double, 1, 2 * Plant::kDof>>& K, int steps, double limit);

/// Rounds of the ensemble solve from a verified chain nominal `start` of case `cs` on `c`;
/// each solved round is judged on the held-out chains under the TVLQR designed on it.
template <class Plant>
ChainRobustResult<Plant::kDof> robust_chain_nominal(const Plant& c, const ChainCase& cs, const Samples<2 * Plant::kDof>& start,
                                                    const ChainCollocationOptions& co, const ChainRobustOptions& ro);

}  // namespace swingup
