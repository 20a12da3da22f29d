#include "swingup/model/model.hpp"
#include "swingup/model/model_terms.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace swingup {

PlantCoefficients coefficients(const PlantParams& p) {
  PlantCoefficients c;
  c.d(0) = p.m(0) * p.l(0) * p.l(0) + p.J(0) + (p.m(1) + p.m(2)) * p.L(0) * p.L(0);
  c.d(1) = p.m(1) * p.l(1) * p.l(1) + p.J(1) + p.m(2) * p.L(1) * p.L(1);
  c.d(2) = p.m(2) * p.l(2) * p.l(2) + p.J(2);
  c.b12 = (p.m(1) * p.l(1) + p.m(2) * p.L(1)) * p.L(0);
  c.b13 = p.m(2) * p.l(2) * p.L(0);
  c.b23 = p.m(2) * p.l(2) * p.L(1);
  c.a(0) = p.m(0) * p.l(0) + (p.m(1) + p.m(2)) * p.L(0);
  c.a(1) = p.m(1) * p.l(1) + p.m(2) * p.L(1);
  c.a(2) = p.m(2) * p.l(2);
  c.g = p.g;
  return c;
}

// The equations' terms (trig, M, Coriolis, gravity, the solve) are model_terms.hpp's,
// shared with the trials-in-lanes model (model_lanes.hpp) so both round alike.
using detail::mass_matrix;
using detail::coriolis;
using detail::gravity;
using detail::trig;
using Trig = detail::TrigOf<double>;
template <class S>
using V3 = detail::V3<S>;

Mat3 mass_matrix(const PlantCoefficients& c, const Vec3& q) { return mass_matrix(c, trig(q)); }

Vec3 coriolis(const PlantCoefficients& c, const Vec3& q, const Vec3& dq) { return coriolis(c, trig(q), dq); }

Vec3 gravity(const PlantCoefficients& c, const Vec3& q) { return gravity(c, trig(q)); }

Vec3 bias(const PlantCoefficients& c, const Vec3& q, const Vec3& dq) {
  const Trig t = trig(q);
  return coriolis(c, t, dq) + gravity(c, t);
}



double kinetic_energy(const PlantCoefficients& c, const Vec3& q, const Vec3& dq) {
  return 0.5 * dq.dot(mass_matrix(c, q) * dq);
}

double potential_energy(const PlantCoefficients& c, const Vec3& q) {
  const Vec3 th = absolute_angles(q);
  return c.g * (c.a(0) * std::cos(th(0)) + c.a(1) * std::cos(th(1)) + c.a(2) * std::cos(th(2)));
}

DriftAndInput drift_and_input(const PlantCoefficients& c, const Vec3& q, const Vec3& dq) {
  const Trig t = trig(q);
  const Mat3 Minv = mass_matrix(c, t).inverse();  // 3x3 fixed size: closed-form cofactors
  return {-Minv * (coriolis(c, t, dq) + gravity(c, t)), Minv.col(0)};
}

Vec3 forward_dynamics(const PlantCoefficients& c, const Vec3& q, const Vec3& dq, double tau1,
                      const Vec3& d) {
  return detail::accelerations(c, trig(q), dq, tau1, d);
}

Vec6 state_derivative(const PlantCoefficients& c, const Vec6& x, double tau1, const Vec3& d) {
  Vec6 dx;
  dx.head<3>() = x.tail<3>();
  dx.tail<3>() = forward_dynamics(c, x.head<3>(), x.tail<3>(), tau1, d);
  return dx;
}

Vec6L state_derivative_extended(const PlantCoefficients& c, const Vec6L& x, long double tau1) {
  const V3<long double> q = x.head<3>(), dq = x.tail<3>();
  const detail::TrigOf<long double> t = detail::trig(q);
  const V3<long double> tau(tau1, 0, 0);
  Vec6L dx;
  dx.head<3>() = dq;
  dx.tail<3>() = mass_matrix(c, t).inverse() * (tau - coriolis(c, t, dq) - gravity(c, t));
  return dx;
}

Linearisation linearise_at_equilibrium(const PlantCoefficients& c, const Vec3& q_star) {
  // dG_j/dq_k = -g sum_{i >= max(j,k)} a_i cos(theta_i).
  const Vec3 th = absolute_angles(q_star);
  const Vec3 t = (-c.g * c.a.array() * th.array().cos()).matrix();
  Mat3 dG;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) {
      double s = 0.0;
      for (int i = std::max(j, k); i < 3; ++i) s += t(i);
      dG(j, k) = s;
    }
  const Mat3 Minv = mass_matrix(c, q_star).inverse();
  Linearisation lin;
  lin.A.setZero();
  lin.A.topRightCorner<3, 3>().setIdentity();
  lin.A.bottomLeftCorner<3, 3>() = -Minv * dG;
  lin.B.setZero();
  lin.B.tail<3>() = Minv.col(0);
  return lin;
}

namespace {
// M's pattern in D12, D13, D23 (mass_matrix above) without the constant diagonal.
Mat3 mass_matrix_variation(double dD12, double dD13, double dD23) {
  Mat3 dM;
  dM << 2 * (dD12 + dD13 + dD23), 2 * dD23 + dD12 + dD13, dD23 + dD13,  //
      2 * dD23 + dD12 + dD13, 2 * dD23, dD23,                            //
      dD23 + dD13, dD23, 0;
  return dM;
}
// Suffix sums S^T v (generalised forces from absolute to joint coordinates), applied to
// columns; prefix sums for d(theta or w)/d(q or dq).
const Mat3 kT = (Mat3() << 1, 0, 0, 1, 1, 0, 1, 1, 1).finished();
}  // namespace

Linearisation linearise(const PlantCoefficients& c, const Vec6& x, double tau1) {
  const Trig t = trig(x.head<3>());
  const Vec3 dq = x.tail<3>();
  const double w1 = dq(0), w2 = w1 + dq(1), w3 = w2 + dq(2);
  const Mat3 Minv = mass_matrix(c, t).inverse();
  const Vec3 ddq = Minv * (Vec3(tau1, 0, 0) - coriolis(c, t, dq) - gravity(c, t));
  // Coriolis in absolute rates (coriolis above): dc/dw, then dH/d dq = T^T dc/dw T.
  Mat3 dcdw;
  dcdw << 0, -2 * c.b12 * t.s2 * w2, -2 * c.b13 * t.s23 * w3,  //
      2 * c.b12 * t.s2 * w1, 0, -2 * c.b23 * t.s3 * w3,          //
      2 * c.b13 * t.s23 * w1, 2 * c.b23 * t.s3 * w2, 0;
  // dc/dq: q2 enters through s2, s23; q3 through s3, s23; q1 not at all.
  Mat3 dcdq = Mat3::Zero();
  dcdq.col(1) << -c.b12 * t.c2 * w2 * w2 - c.b13 * t.c23 * w3 * w3, c.b12 * t.c2 * w1 * w1, c.b13 * t.c23 * w1 * w1;
  dcdq.col(2) << -c.b13 * t.c23 * w3 * w3, -c.b23 * t.c3 * w3 * w3, c.b13 * t.c23 * w1 * w1 + c.b23 * t.c3 * w2 * w2;
  // Gravity: dG/dq = T^T diag(-g a_i cos(theta_i)) T.
  const Vec3 dg = (-c.g * c.a.array() * t.cth.array()).matrix();
  Mat3 dHdq = kT.transpose() * (dcdq + dg.asDiagonal() * kT);
  // dM/dq_j ddq: D12 = b12 cos q2, D13 = b13 cos(q2 + q3), D23 = b23 cos q3.
  dHdq.col(1) += mass_matrix_variation(-c.b12 * t.s2, -c.b13 * t.s23, 0) * ddq;
  dHdq.col(2) += mass_matrix_variation(0, -c.b13 * t.s23, -c.b23 * t.s3) * ddq;
  Linearisation lin;
  lin.A.setZero();
  lin.A.topRightCorner<3, 3>().setIdentity();
  lin.A.bottomLeftCorner<3, 3>() = -Minv * dHdq;
  lin.A.bottomRightCorner<3, 3>() = -Minv * (kT.transpose() * dcdw * kT);
  lin.B.setZero();
  lin.B.tail<3>() = Minv.col(0);
  lin.dx << dq, ddq;
  return lin;
}

Eigen::Vector2d passive_accelerations(const PlantCoefficients& c, const Vec3& q, const Vec3& dq,
                                      double ddq1) {
  const Trig t = trig(q);
  const Mat3 M = mass_matrix(c, t);
  const Vec3 H = coriolis(c, t, dq) + gravity(c, t);
  // Rows 2 and 3 of M ddq + H = 0 with ddq1 given: a 2x2 system (eq. 10, Cramer's rule).
  const double r2 = -H(1) - M(1, 0) * ddq1;
  const double r3 = -H(2) - M(2, 0) * ddq1;
  const double inv_det = 1.0 / (M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1));  // one division, not two
  return Eigen::Vector2d((r2 * M(2, 2) - M(1, 2) * r3) * inv_det, (M(1, 1) * r3 - M(2, 1) * r2) * inv_det);
}

}  // namespace swingup
