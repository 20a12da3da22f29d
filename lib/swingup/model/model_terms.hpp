#pragma once
// The terms of the APP's equations of motion (eq. 1-5; docs/model.md), templated on the
// scalar S and on the coefficients' type C (PlantCoefficients, or one plant per lane:
// model_lanes.hpp). Internal to the model: model.cpp and model_lanes.hpp spell the
// equations once here, so that a trial simulated in a lane rounds exactly as it does alone.
#include <cmath>

#include <Eigen/Core>

#include "swingup/numerics/vector_math.hpp"

namespace swingup::detail {

template <class S>
using V3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using M3 = Eigen::Matrix<S, 3, 3>;

// Every trigonometric value the equations need, from the sines and cosines of the three
// joint angles and angle addition (the right-hand side of eq. 10 is the optimiser's inner
// loop). Templated on the scalar for the extended-precision flights
// (state_derivative_extended) and the lanes.
template <class S>
struct TrigOf {
  S c2, s2, c3, s3, c23, s23;  // of q2, q3, q2 + q3
  V3<S> sth, cth;              // sin(theta_i), cos(theta_i)
};
template <class S>
inline TrigOf<S> trig_from(const S s[3], const S c[3]) {
  TrigOf<S> t;
  const S c1 = c[0], s1 = s[0];
  t.c2 = c[1];
  t.s2 = s[1];
  t.c3 = c[2];
  t.s3 = s[2];
  t.c23 = t.c2 * t.c3 - t.s2 * t.s3;
  t.s23 = t.s2 * t.c3 + t.c2 * t.s3;
  const S cth2 = c1 * t.c2 - s1 * t.s2, sth2 = s1 * t.c2 + c1 * t.s2;
  t.sth = V3<S>(s1, sth2, sth2 * t.c3 + cth2 * t.s3);
  t.cth = V3<S>(c1, cth2, cth2 * t.c3 - sth2 * t.s3);
  return t;
}
template <class S>
inline TrigOf<S> trig(const V3<S>& q) {
  using std::cos;
  using std::sin;
  const S s[3] = {sin(q(0)), sin(q(1)), sin(q(2))}, c[3] = {cos(q(0)), cos(q(1)), cos(q(2))};
  return trig_from(s, c);
}
// The double model's: the same angle addition on sincos3's values (libmvec where it runs).
inline TrigOf<double> trig(const Eigen::Matrix<double, 3, 1>& q) {  // also for Eigen expressions
  const SinCos3 sc = sincos3(q(0), q(1), q(2));
  return trig_from(sc.s, sc.c);
}

// M = T^T D T with T = [[1,0,0],[1,1,0],[1,1,1]] and D the absolute-angle inertia:
// D12 = b12 cos(q2), D13 = b13 cos(q2 + q3), D23 = b23 cos(q3) (cos is even).
template <class C, class S>
inline M3<S> mass_matrix(const C& c, const TrigOf<S>& t) {
  const S D12 = c.b12 * t.c2, D13 = c.b13 * t.c23, D23 = c.b23 * t.c3;
  const S d1 = c.d(0), d2 = c.d(1), d3 = c.d(2);
  M3<S> M;
  M(2, 2) = d3;
  M(1, 2) = d3 + D23;
  M(1, 1) = d2 + d3 + S(2.0) * D23;
  M(0, 2) = d3 + D23 + D13;
  M(0, 1) = d2 + d3 + S(2.0) * D23 + D12 + D13;
  M(0, 0) = d1 + d2 + d3 + S(2.0) * (D12 + D13 + D23);
  M(2, 1) = M(1, 2);
  M(2, 0) = M(0, 2);
  M(1, 0) = M(0, 1);
  return M;
}

// In absolute angles the Lagrangian gives c_i = sum_j b_ij sin(theta_i - theta_j) w_j^2;
// generalised forces map back to joint coordinates by T^T (suffix sums).
template <class C, class S>
inline V3<S> coriolis(const C& c, const TrigOf<S>& t, const V3<S>& dq) {
  const S w1 = dq(0), w2 = w1 + dq(1), w3 = w2 + dq(2);
  const S w1s = w1 * w1, w2s = w2 * w2, w3s = w3 * w3;
  // sin(theta1 - theta2) = -s2, sin(theta1 - theta3) = -s23, sin(theta2 - theta3) = -s3.
  const S c1 = -c.b12 * t.s2 * w2s - c.b13 * t.s23 * w3s;
  const S c2 = c.b12 * t.s2 * w1s - c.b23 * t.s3 * w3s;
  const S c3 = c.b13 * t.s23 * w1s + c.b23 * t.s3 * w2s;
  return V3<S>(c1 + c2 + c3, c2 + c3, c3);
}

// G = T^T dV/dtheta with V = g sum_i a_i cos(theta_i).
template <class C, class S>
inline V3<S> gravity(const C& c, const TrigOf<S>& t) {
  const S g1 = -c.g * c.a(0) * t.sth(0), g2 = -c.g * c.a(1) * t.sth(1), g3 = -c.g * c.a(2) * t.sth(2);
  return V3<S>(g1 + g2 + g3, g2 + g3, g3);
}

// Cofactor (i, j) of a 3x3 matrix.
template <class S>
inline S cofactor(const M3<S>& m, int i, int j) {
  const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
  return m(i1, j1) * m(i2, j2) - m(i1, j2) * m(i2, j1);
}

// M^-1 v by the closed-form inverse (cofactors over the determinant): a third cheaper
// than LDLT here (callgrind), and M is well conditioned (eigenvalues above 1e-3 on any
// q, tested). Spelled out in the order in which Eigen 3.4's inverse() and product round
// on SSE2 (the model's arithmetic before the lanes), so the scalar model's results
// did not move; tests/test_lanes.cpp checks the lanes against it bit for bit.
template <class S>
inline V3<S> solve_mass(const M3<S>& m, const V3<S>& v) {
  const S k0 = cofactor(m, 0, 0), k1 = cofactor(m, 1, 0), k2 = cofactor(m, 2, 0);
  const S inv_det = S(1.0) / ((k0 * m(0, 0) + k1 * m(1, 0)) + k2 * m(2, 0));
  M3<S> r;  // M^-1(i, j) = cofactor(j, i) / det
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = cofactor(m, j, i) * inv_det;
  return V3<S>((r(0, 0) * v(0) + r(0, 1) * v(1)) + r(0, 2) * v(2), (r(1, 0) * v(0) + r(1, 1) * v(1)) + r(1, 2) * v(2),
               r(2, 0) * v(0) + (r(2, 1) * v(1) + r(2, 2) * v(2)));
}

// eq. (4)'s accelerations with joint torques [tau1 + d1, d2, d3].
template <class C, class S>
inline V3<S> accelerations(const C& c, const TrigOf<S>& t, const V3<S>& dq, S tau1, const V3<S>& d) {
  const V3<S> cor = coriolis(c, t, dq), grav = gravity(c, t);
  const V3<S> rhs((tau1 + d(0) - cor(0)) - grav(0), (d(1) - cor(1)) - grav(1), (d(2) - cor(2)) - grav(2));
  return solve_mass(mass_matrix(c, t), rhs);
}

}  // namespace swingup::detail
