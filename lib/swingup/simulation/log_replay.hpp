#pragma once
// The plant against the real machine's logs (docs/realaigym.md, 'The real machine'): from
// many start points of a log, the plant flown open loop from the measured state under the
// measured torques on both joints (held from one time stamp to the next, RK4 at steps of
// at most max_step), and its angles compared with the measured ones a horizon later.
#include <Eigen/Core>
#include <vector>

#include "swingup/model/chain.hpp"

namespace swingup {

struct HardwareLog {
  std::vector<double> t;
  std::vector<Eigen::Vector4d> x;    ///< measured [q, dq]
  std::vector<Eigen::Vector2d> tau;  ///< measured torques, both joints (the passive motor's friction compensation too)
};

struct ReplayOptions {
  std::vector<double> horizons{0.05, 0.1, 0.25, 0.5};  ///< [s]
  double start_every = 0.05;  ///< [s] between start points
  double max_step = 1e-3;     ///< [s] RK4 step bound
};

/// Per horizon, per start point: its time and the larger of the two joints' |q - q_meas|
/// at the first time stamp at or after start + horizon.
struct ReplayHorizon {
  double horizon = 0;
  std::vector<double> t_start, angle_error;
};

std::vector<ReplayHorizon> replay_log(const ChainModel<2>& plant, const HardwareLog& log, const ReplayOptions& o);

}  // namespace swingup
