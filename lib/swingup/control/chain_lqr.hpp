#pragma once
// The LQR that balances a chain at its goal (docs/plants.md): the linearisation of
// model/chain.hpp at the target, without Coulomb friction (its smoothed slope at rest is
// not a damping the plant has), and the continuous Riccati equation (numerics/riccati.hpp).
#include <Eigen/Core>

#include "swingup/model/plant_kinds.hpp"

namespace swingup {

struct ChainLqrWeights {
  double angle = 1.0;     ///< Q entry of each joint angle
  double velocity = 1.0;  ///< Q entry of each joint velocity
  double input = 1.0;     ///< R entry of each actuated joint
  /// Throws std::invalid_argument naming the field, its value and range (all > 0).
  void validate() const;
};

struct ChainLqr {
  Eigen::MatrixXd K;                         ///< u = -K (x - x*), one row per actuated joint
  Eigen::VectorXcd open_loop_eigenvalues;    ///< of A at the goal
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< of A - B K
  double riccati_relative_residual = 0;
};

/// Throws RiccatiError when the goal is not stabilisable from the actuated joints.
template <class Plant>
ChainLqr design_chain_lqr(const Plant& model, const Eigen::Matrix<double, 2 * Plant::kDof, 1>& goal, const ChainLqrWeights& w);

}  // namespace swingup
