#pragma once
// A port of DFKI's TVLQR for the double pendulum (docs/realaigym.md, 'Their TVLQR'), to fly
// their RealAIGym protocol run for run: their controller/tvlqr/tvlqr_controller.py on a
// stored trajectory, their controller/lqr and the combined controller's hand-over.
//   gains: on the trajectory's own grid (dt_traj), A_d = I + dt_traj A(x_i, u_i),
//     B_d = dt_traj B, P_(N-1) = Qf, K_i = (R + B_d' P B_d)^-1 B_d' P A_d,
//     P_i = Q + A_d' P (A_d - B_d K_i), K_(N-1) = 0 (kept, and fitted);
//   the reference and each gain: cut into `segments` pieces (numpy's array_split), each a
//     least-squares cubic in t; a series of zeros stays zero; evaluated on the first piece
//     whose last time is at or after t, t held at the trajectory's end beyond it;
//   u = U(t) - K(t) wrap(x - X(t)), angles of the difference wrapped to [-pi, pi];
//   the LQR from the step its switch set holds the measurement (latched): its continuous
//     Riccati gain at the goal, u = -K y with y the goal error (q1 on [0, 2 pi), q2 on
//     [-pi, pi)), u = 0 when y' S y exceeds the cost-to-go cut; each joint clipped.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "swingup/model/chain.hpp"

namespace swingup {

/// A stored trajectory: time, [q, dq], the two joints' torques (their CSV's first columns).
struct DfkiTrajectory {
  std::vector<double> t;
  std::vector<Eigen::Vector4d> x;
  std::vector<Eigen::Vector2d> u;
};

struct DfkiTvlqrParams {
  Eigen::Vector4d Q{0.64, 0.56, 0.13, 0.037};  ///< diagonal
  double R = 0.82;                             ///< R = r I
  bool Qf_from_lqr = false;                    ///< Qf = the LQR's S (their pendubot), else Qf_scale Q (their acrobot)
  double Qf_scale = 100;
  Eigen::Vector4d lqr_Q{0.97, 0.93, 0.39, 0.26};  ///< diagonal
  double lqr_R = 0.11;
  Eigen::Vector4d switch_eps{0.1, 0.1, 0.5, 0.5};  ///< the hand-over's set about the goal
  double cost_cut = 1000;                          ///< y' S y beyond it: u = 0
  int segments = 40;                               ///< cubic pieces per series
  Eigen::Vector2d torque_limit{0, 6};
  /// Throws InvalidOption naming the field, its value and range.
  void validate() const;
};

/// A least-squares cubic per piece of a series.
struct PiecewiseCubic {
  std::vector<double> t_last;                     ///< each piece's last time
  std::vector<double> t0;                         ///< each piece's first time
  std::vector<Eigen::Vector4d> c;                 ///< a + b s + c s^2 + d s^3, s = t - t0 (the same cubic, better conditioned)
  /// The first piece whose last time is at or after t (the last one beyond it).
  size_t piece(double t) const;
  double at(size_t k, double t) const;
  double operator()(double t) const { return at(piece(t), t); }
};
PiecewiseCubic fit_piecewise_cubic(const std::vector<double>& t, const std::vector<double>& y, int segments);

/// Their wrap_angles_top: q1 to [0, 2 pi), q2 to [-pi, pi), velocities as they are.
inline Eigen::Vector4d wrap_angles_top(const Eigen::Vector4d& x) {
  const double two_pi = 2 * M_PI;
  Eigen::Vector4d y = x;
  y(0) = x(0) - two_pi * std::floor(x(0) / two_pi);
  y(1) = x(1) + M_PI - two_pi * std::floor((x(1) + M_PI) / two_pi) - M_PI;
  return y;
}

/// Every series is fitted on the same pieces (the trajectory's time stamps, `segments`
/// of them), so one piece index serves them all.
struct DfkiTvlqr {
  std::array<PiecewiseCubic, 4> X;
  std::array<PiecewiseCubic, 2> U;
  std::array<PiecewiseCubic, 8> K;  ///< row-major, K(j, i) at 4 j + i
  double t_max = 0;
  Eigen::Matrix<double, 2, 4> lqr_K;
  Eigen::Matrix4d lqr_S;
  Eigen::Vector4d goal{M_PI, 0, 0, 0};
  DfkiTvlqrParams p;
};

/// Throws InvalidOption for bad parameters, RiccatiError if the goal's LQR fails.
DfkiTvlqr design_dfki_tvlqr(const ChainModel<2>& model, const DfkiTrajectory& traj, const DfkiTvlqrParams& p);

/// One run's state: the hand-over is latched.
struct DfkiTvlqrController {
  const DfkiTvlqr* d;
  bool lqr = false;
  /// Both joints' torques, clipped to the limits.
  Eigen::Vector2d command(double t, const Eigen::Vector4d& x);
};

}  // namespace swingup
