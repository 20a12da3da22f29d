#pragma once
// The stabilising controller of paper section 5: LQR about the upright target,
// tau = -K (x - x*), from the linearisation of the nominal model at x*.
#include <Eigen/Core>

#include "swingup/control/lqr.hpp"
#include "swingup/model/model.hpp"

namespace swingup {

struct LqrParams {
  Vec6 Q_diag = (Vec6() << 100, 100, 100, 1, 1, 1).finished();  ///< the notes' weights
  double R = 1.0;
};

struct BalanceLqr {
  Eigen::Matrix<double, 1, 6> K;
  Vec6 x_star;
  CareSolution care;

  /// Throws RiccatiError if the linearisation is not stabilisable/detectable.
  static BalanceLqr design(const PlantCoefficients& nominal, const Vec3& q_target, const LqrParams& p) {
    const Linearisation lin = linearise_at_equilibrium(nominal, q_target);
    BalanceLqr c;
    c.care = solve_care(lin.A, lin.B, p.Q_diag.asDiagonal().toDenseMatrix(), Eigen::MatrixXd::Constant(1, 1, p.R));
    c.K = c.care.K;
    c.x_star << q_target, Vec3::Zero();
    return c;
  }
  double torque(const Vec6& x) const { return -K.dot(x - x_star); }
};

}  // namespace swingup
