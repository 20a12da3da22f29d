#pragma once
// A chain's nominal flown under its TVLQR (docs/plants.md, 'TVLQR'), on the nominal plant
// or on one whose masses, lengths (centres of mass with them) and inertias are each off
// by a seeded draw in [-spread, spread] (relative): the torque held over each sample,
// clipped to the case's limit on the actuated joint, RK4 at the nominal's steps per
// sample; after the nominal's end the goal's LQR balances for `balance` seconds.
// Success as for the balance: every angle within 0.1 rad of the goal (wrapped), every
// velocity within 1 rad/s, at the end.
#include <cstdint>
#include <vector>

#include "swingup/control/chain_tvlqr.hpp"
#include "swingup/model/chain_config.hpp"

namespace swingup {

struct ChainFlightOptions {
  double spread = 0.1;   ///< relative, uniform, on every mass, length and inertia; 0: the nominal plant
  double balance = 2.0;  ///< [s] after the nominal's end
  int steps = 4;         ///< RK4 steps per sample
  double angle_tolerance = 0.1, velocity_tolerance = 1.0;
  std::uint64_t seed = 1;
  /// Throws std::invalid_argument naming the field, its value and range.
  void validate() const;
};

struct ChainFlightResult {
  bool success = false;
  double final_angle_error = 0, final_velocity = 0, max_torque = 0;
};

/// The plant of trial `trial` (trial 0 of spread 0 is the nominal one); validated.
template <int N>
ChainParams<N> perturbed_chain(const ChainParams<N>& p, const ChainFlightOptions& o, std::uint64_t trial);

template <int N>
ChainFlightResult fly_chain_nominal(const ChainModel<N>& plant, int joint, const ChainCase& cs, const Samples<2 * N>& nominal,
                                    const ChainTvlqr<N>& tvlqr, const ChainFlightOptions& o);

/// Trials 0 .. n - 1, each on perturbed_chain(p, o, trial), in parallel over `threads`
/// (the results do not depend on it: each trial's draws are keyed by its number).
template <int N>
std::vector<ChainFlightResult> fly_chain_trials(const ChainParams<N>& p, int joint, const ChainCase& cs,
                                                const Samples<2 * N>& nominal, const ChainTvlqr<N>& tvlqr,
                                                const ChainFlightOptions& o, long n, int threads);

}  // namespace swingup
