#pragma once
// Time-varying LQR along the whole swing-up (beyond the paper; Drake's finite-horizon
// LQR is the model). The nominal is the active-link reference (eq. 6) with the passive
// links' predicted motion (eq. 10) and the inverse-dynamics torque that realises it.
// The Riccati differential equation
//   -dP/dt = A(t)^T P + P A(t) - P B(t) R^-1 B(t)^T P + Q,   P(t_s) = P_f
// is integrated backwards from t_s with SUNDIALS (ARKODE), P_f being the stationary
// LQR's solution at the target, one grid interval at a time: a nominal file's torque is
// held per sample, so A(t) jumps at every grid point, and the integrator restarts there
// with the new interval's A and B. The gains K(t) = R^-1 B^T P are stored on the grid and
// interpolated linearly. Control: tau = tau_nom(t) - K(t) (x - x_nom(t)) until t_s.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "swingup/control/controller.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/numerics/integrator.hpp"
#include "swingup/model/model.hpp"
#include "swingup/model/problem.hpp"
#include "swingup/trajectory/nominal.hpp"

namespace swingup {

struct TvlqrParams {
  Vec6 Q_diag = (Vec6() << 100, 100, 100, 1, 1, 1).finished();  ///< docs/config-reference.md, '[tvlqr]'
  double R = 0.1;
  double grid_step = 1e-3;  ///< [s] nominal and gain samples
  /// Fly a robust nominal's own feedback (the gains its ensemble was solved with) when
  /// the nominal file has them; false: design the gains on it (docs/collocation.md).
  bool nominal_feedback = true;
  IntegratorOptions integrator{1e-8, 1e-8, ErkMethod::DormandPrince45, 2000000};
  /// Throws InvalidOption naming the field, its value and range (the table's keys).
  void validate() const {
    for (int i = 0; i < 6; ++i) require_option(Q_diag(i) >= 0 && Q_diag(i) < INFINITY, "TvlqrParams", "Q_diag", Q_diag(i), ">= 0, each");
    require_option(R > 0 && R < INFINITY, "TvlqrParams", "R", R, "> 0");
    require_option(grid_step >= 1e-5 && grid_step <= 0.1, "TvlqrParams", "grid_step", grid_step, "[1e-5, 0.1] s");
    integrator.validate();
  }
};

using Row6 = Eigen::Matrix<double, 1, 6>;

/// Gains on a grid of [t0, t0 + dt (n - 1)], linearly interpolated (constant outside).
struct GainSchedule {
  double t0 = 0, dt = 1e-3;
  std::vector<Row6> K;
  std::vector<Mat6> P;
  Row6 gain(double t) const;
};

/// A(t), B(t) on grid interval i = [t_i, t_i+1] of the schedule's grid: smooth on it,
/// and at its ends the limits from inside it (a held torque jumps at the grid points).
using IntervalLinearisation = std::function<void(double t, size_t i, Mat6& A, Vec6& B)>;

/// Backward Riccati integration over [0, tf] for dx = A(t) x + B(t) u on a grid of
/// ceil(tf / dt) intervals, one interval at a time (the integrator restarts at each grid
/// point, where A and B may jump); `ab` fills A, B at t on interval i. Throws
/// std::runtime_error on an integrator failure.
GainSchedule solve_riccati_backward(const IntervalLinearisation& ab, const Mat6& Q, double R, const Mat6& Pf, double tf,
                                    double dt, const IntegratorOptions& integ);
/// The same for A(t), B(t) continuous in t (`ab` fills them at t).
GainSchedule solve_riccati_backward(const std::function<void(double, Mat6&, Vec6&)>& ab, const Mat6& Q, double R,
                                    const Mat6& Pf, double tf, double dt, const IntegratorOptions& integ);

struct Tvlqr;
/// Designs the TVLQR for a case and a trajectory on the nominal model.
Tvlqr design_tvlqr(const PlantParams& nominal, const SwingUpProblem& problem, const TrajectoryParams& traj,
                   const TvlqrParams& p);
/// Designs the TVLQR along a given nominal (its own grid).
Tvlqr design_tvlqr(const PlantParams& nominal, const SwingUpProblem& problem, NominalTrajectory n,
                   const TvlqrParams& p);

/// The registered controller: nominal, schedule, and the torque law.
struct Tvlqr {
  using Data = NoData;
  using Params = TvlqrParams;
  static constexpr const char* name = "tvlqr";
  static constexpr const char* summary = "time-varying LQR on the full state along the nominal (beyond the paper)";
  static constexpr unsigned stages = kSwingUp;

  NominalTrajectory nominal;
  GainSchedule schedule;

  static Params read(TableReader& t);
  static Tvlqr design(const DesignContext& c, const Params& p) {
    return design_tvlqr(c.nominal, c.problem, nominal_of(c, p.integrator, p.grid_step), p);
  }
  double torque(double t, const Vec6& x) const { return nominal.torque(t) - schedule.gain(t).dot(x - nominal.state(t)); }
  /// The feedforward is the nominal torque's mean over the sample the command is held
  /// for: holding the value at the sample's start instead lags a fast-changing torque by
  /// half a sample, and the error grows along the swing-up (docs/controllers.md, 'The
  /// feedforward over a held sample').
  Command command(double t, const Vec6& x, double hold) const {
    return {nominal.mean_torque(t, t + hold) - schedule.gain(t).dot(x - nominal.state(t)), 0.0};
  }
};

}  // namespace swingup
