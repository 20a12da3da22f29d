#pragma once
// The stabilising controller of paper section 5: LQR about the upright target,
// tau = -K (x - x*), from the linearisation of the nominal model at x*.
#include <Eigen/Core>

#include "swingup/control/controller.hpp"
#include "swingup/numerics/riccati.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/model/model.hpp"

namespace swingup {

struct LqrParams {
  Vec6 Q_diag = (Vec6() << 100, 100, 100, 1, 1, 1).finished();  ///< docs/paper-deviations.md, 'LQR weights'
  double R = 1.0;
  /// Throws InvalidOption naming the field, its value and range (the table's keys).
  void validate() const {
    for (int i = 0; i < 6; ++i) require_option(Q_diag(i) >= 0 && Q_diag(i) < INFINITY, "LqrParams", "Q_diag", Q_diag(i), ">= 0, each");
    require_option(R > 0 && R < INFINITY, "LqrParams", "R", R, "> 0");
  }
};

/// Diagonal state weights of an LQR table ("Q_diag", six numbers >= 0); `def` if absent.
inline Vec6 read_q_diag(TableReader& t, const Vec6& def) {
  if (!t.has("Q_diag")) return def;
  const auto q = t.numbers("Q_diag", 6, Range::non_negative());
  return Eigen::Map<const Vec6>(q.data());
}

/// The registered balance controller.
struct BalanceLqr {
  using Data = NoData;
  using Params = LqrParams;
  static constexpr const char* name = "lqr";
  static constexpr const char* summary = "LQR about the upright target (paper section 5)";
  static constexpr unsigned stages = kBalance;

  Eigen::Matrix<double, 1, 6> K;
  Vec6 x_star;
  CareSolution care;

  static Params read(TableReader& t) {
    Params p;
    p.Q_diag = read_q_diag(t, p.Q_diag);
    p.R = t.number_or("R", p.R, Range::positive());
    return p;
  }
  static BalanceLqr design(const DesignContext& c, const Params& p) {
    return design(coefficients(c.nominal), c.problem.q_target, p);
  }
  Command command(double, const Vec6& x, double) const { return {torque(x), 0.0}; }

  /// Throws RiccatiError if the linearisation is not stabilisable/detectable.
  static BalanceLqr design(const PlantCoefficients& nominal, const Vec3& q_target, const LqrParams& p) {
    p.validate();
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
