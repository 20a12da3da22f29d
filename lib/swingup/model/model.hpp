#pragma once
// Dynamic model of the APP manipulator (paper section 2, eq. 1-5), with the
// conventions of docs/model.md, 'Coordinates and angle conventions':
//   q = [q1, q2, q3] relative joint angles, q1 from the upward vertical,
//   counter-clockwise positive, q = 0 upright, [-pi, 0, 0] hanging.
// Absolute link angles theta = T q with T lower-triangular ones.
// Algorithms are free functions over a plain parameter struct (Pinocchio style).
#include <Eigen/Core>

namespace swingup {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// Physical parameters, Table 2 of the paper (SI units).
struct PlantParams {
  Vec3 m{1.258, 5.686, 2.162};     ///< link masses [kg]
  Vec3 L{0.340, 0.290, 0.520};     ///< link lengths [m]
  Vec3 l{0.170, 0.145, 0.260};     ///< joint-to-centre-of-mass distances [m] (paper: L_ci)
  Vec3 J{0.0121, 0.0398, 0.0487};  ///< inertias about the centre of mass [kg m^2]
  double g = 9.8;                  ///< gravity [m/s^2]
};

/// Parameter combinations that the equations use; derived once per plant so the
/// hot paths do not recompute them.
struct PlantCoefficients {
  Vec3 d;       ///< diagonal of the absolute-angle inertia matrix D(theta)
  double b12;   ///< D12 = b12 cos(theta1 - theta2)
  double b13;   ///< D13 = b13 cos(theta1 - theta3)
  double b23;   ///< D23 = b23 cos(theta2 - theta3)
  Vec3 a;       ///< potential energy V = g sum_i a_i cos(theta_i)
  double g;
};
PlantCoefficients coefficients(const PlantParams& p);

/// Absolute link angles theta_i = q1 + ... + qi.
inline Vec3 absolute_angles(const Vec3& q) { return Vec3(q(0), q(0) + q(1), q(0) + q(1) + q(2)); }

/// Inertia matrix M(q) of eq. (1)-(2): symmetric positive definite.
Mat3 mass_matrix(const PlantCoefficients& c, const Vec3& q);
/// Coriolis and centrifugal vector C(q, dq) dq.
Vec3 coriolis(const PlantCoefficients& c, const Vec3& q, const Vec3& dq);
/// Gravity vector G(q) = dV/dq.
Vec3 gravity(const PlantCoefficients& c, const Vec3& q);
/// H(q, dq) = C(q, dq) dq + G(q) of eq. (2).
Vec3 bias(const PlantCoefficients& c, const Vec3& q, const Vec3& dq);

/// Kinetic, potential and total energy.
double kinetic_energy(const PlantCoefficients& c, const Vec3& q, const Vec3& dq);
double potential_energy(const PlantCoefficients& c, const Vec3& q);
inline double total_energy(const PlantCoefficients& c, const Vec3& q, const Vec3& dq) {
  return kinetic_energy(c, q, dq) + potential_energy(c, q);
}

/// F(x) and B(x) of eq. (5): ddq = F(x) + B(x) tau1.
struct DriftAndInput {
  Vec3 F;
  Vec3 B;
};
DriftAndInput drift_and_input(const PlantCoefficients& c, const Vec3& q, const Vec3& dq);

/// Forward dynamics with joint torques [tau1 + d1, d2, d3]: d are external
/// disturbance torques on every joint (zero in the nominal model).
Vec3 forward_dynamics(const PlantCoefficients& c, const Vec3& q, const Vec3& dq, double tau1,
                      const Vec3& d = Vec3::Zero());

/// State derivative dx/dt for x = [q, dq] (eq. 4).
Vec6 state_derivative(const PlantCoefficients& c, const Vec6& x, double tau1,
                      const Vec3& d = Vec3::Zero());

/// eq. (4) in extended precision (long double: a 64-bit mantissa on x86-64, 11 more bits
/// than double), for the open-loop flights of nominals whose motion amplifies rounding
/// errors a million-fold by t_s (trajectory/nominal.hpp, docs/collocation.md, 'Open-loop
/// refinement'). The same equations as state_derivative, undisturbed.
using Vec6L = Eigen::Matrix<long double, 6, 1>;
Vec6L state_derivative_extended(const PlantCoefficients& c, const Vec6L& x, long double tau1);

/// Linearisation dx/dt ~ A (x - x*) + B tau1 about an equilibrium x* = [q*, 0] with
/// tau1 = 0. Exact (analytic) at any equilibrium: at dq = 0 the Coriolis terms are
/// second order and G(q*) = 0 removes the dM^{-1}/dq terms.
struct Linearisation {
  Mat6 A;
  Vec6 B;
  Vec6 dx = Vec6::Zero();  ///< dx/dt at the point (linearise computes it on the way)
};
Linearisation linearise_at_equilibrium(const PlantCoefficients& c, const Vec3& q_star);

/// Linearisation of the state equation (eq. 4) about any (x, tau1):
/// A = d(dx/dt)/dx, B = d(dx/dt)/dtau1. Analytic: with ddq = M^-1 (tau - H),
///   d ddq/d dq = -M^-1 dH/d dq,   d ddq/d q_j = -M^-1 (dM/dq_j ddq + dH/dq_j).
/// The TVLQR's Riccati equation and the shooting transcription's Jacobian use it.
Linearisation linearise(const PlantCoefficients& c, const Vec6& x, double tau1);

/// The plant as numerics/rk4.hpp's model type: eq. (4) and its analytic linearisation
/// (the shooting transcription and the EKF step the RK4 map and its Jacobian with it).
/// Second order: x = [q, dq], so A's top rows are [0 I] and B's top half is zero.
struct PlantModel {
  static constexpr bool kSecondOrder = true;
  const PlantCoefficients* c;
  Vec6 derivative(const Vec6& x, double u) const { return state_derivative(*c, x, u); }
  void linearise(const Vec6& x, double u, Vec6& dx, Mat6& A, Vec6& B) const {
    const Linearisation lin = swingup::linearise(*c, x, u);
    dx = lin.dx, A = lin.A, B = lin.B;
  }
};

/// Passive-link accelerations from the coupling rows (3b)-(3c), i.e. eq. (10):
/// given the active joint's acceleration ddq1, returns [ddq2, ddq3].
Eigen::Vector2d passive_accelerations(const PlantCoefficients& c, const Vec3& q, const Vec3& dq,
                                      double ddq1);

}  // namespace swingup
