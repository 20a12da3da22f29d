#pragma once
// The TVLQR that flies a chain's nominal (docs/plants.md, 'TVLQR'): on the nominal's own
// grid, the discrete-time Riccati recursion over the exact Jacobians of each sample's RK4
// map (numerics/rk4.hpp), ending in the discrete LQR at the goal, which then balances.
// Discrete rather than the APP's continuous Riccati ODE: the torque is held over each
// sample, and the sample map is what the plant sees (Drake's DiscreteTimeLqr habit).
#include <vector>

#include "swingup/control/chain_lqr.hpp"
#include "swingup/trajectory/samples.hpp"

namespace swingup {

template <int N>
struct ChainTvlqr {
  std::vector<Eigen::Matrix<double, 1, 2 * N>> K;  ///< per sample: u = u_k - K_k (x - x_k)
  Eigen::Matrix<double, 1, 2 * N> K_goal;         ///< the discrete LQR at the goal, after the nominal
};

/// Q = diag(angle, velocity) h and R = input h per sample of length h (the continuous
/// cost's weights). Throws RiccatiError if the goal's discrete Riccati iteration does not
/// converge (not stabilisable from the actuated joint).
template <class Plant>
ChainTvlqr<Plant::kDof> design_chain_tvlqr(const Plant& model, int joint, const Samples<2 * Plant::kDof>& nominal, int steps,
                                           const ChainLqrWeights& w);

}  // namespace swingup
