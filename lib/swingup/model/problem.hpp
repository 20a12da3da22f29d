#pragma once
// One swing-up case: the plant, where it starts, where it must end, and the window
// in which the switch to balance control may happen.
#include "swingup/model/model.hpp"

namespace swingup {

struct SwingUpProblem {
  PlantParams plant;
  Vec6 x0 = (Vec6() << -3.14159265358979323846, 0, 0, 0, 0, 0).finished();  ///< initial state (DIP)
  Vec3 q_target = Vec3::Zero();  ///< upright target, each entry a multiple of 2 pi
  double ts_min = 2.5;           ///< t_s interval [s]
  double ts_max = 3.0;
  /// The target state: q_target at rest.
  Vec6 target() const { return (Vec6() << q_target, Vec3::Zero()).finished(); }
};

}  // namespace swingup
