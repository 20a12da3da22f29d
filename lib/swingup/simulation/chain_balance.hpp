#pragma once
// The balance of a chain at its goal under its LQR (docs/plants.md): released at rest
// with each joint angle off the goal by a seeded draw in [-offset, offset], flown by RK4
// with the torque held over each step (2 ms, as DFKI's simulator), clipped to the case's
// limit on each actuated joint, on the full plant (friction included).
#include <cstdint>
#include <vector>

#include "swingup/control/chain_lqr.hpp"
#include "swingup/model/chain_config.hpp"

namespace swingup {

struct ChainBalanceOptions {
  double duration = 5.0;      ///< [s]
  double step = 0.002;        ///< [s]
  double offset = 0.05;       ///< [rad]: largest initial error of each joint angle
  double angle_tolerance = 0.1, velocity_tolerance = 1.0;  ///< success at the end (DFKI's epsilon)
  std::uint64_t seed = 1;
  /// Throws std::invalid_argument naming the field, its value and range: duration
  /// (0, 600] s, step (0, 0.1] s with at most 1e7 steps, offset [0, pi], tolerances > 0.
  void validate() const;
};

struct ChainBalanceResult {
  bool success = false;                ///< final |angle error| and |velocity| within the tolerances
  std::vector<double> start, final_state;
  double final_angle_error = 0;        ///< max over joints, wrapped to [-pi, pi)
  double final_velocity = 0;           ///< max |dq|
  double max_torque = 0;               ///< max |tau| applied (after the clip)
  long steps = 0;
};

ChainBalanceResult fly_chain_balance(const AnyPlantModel& model, const ChainCase& cs, const ChainLqr& lqr,
                                     const ChainBalanceOptions& o);
/// The same from a given start state [q, dq] (2N values; `o.offset` and `o.seed` unused):
/// the region of attraction's flights (montecarlo/roa.hpp).
ChainBalanceResult fly_chain_balance_from(const AnyPlantModel& model, const ChainCase& cs, const ChainLqr& lqr,
                                          const ChainBalanceOptions& o, const std::vector<double>& start);

}  // namespace swingup
