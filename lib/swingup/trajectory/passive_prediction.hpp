#pragma once
// Predicted motion of the passive links while the active link follows eq. (6)
// exactly: eq. (10) integrated from the initial state to t_s. One PassivePredictor
// is one integrator workspace; keep one per thread and reuse it.
#include "swingup/simulation/integrator.hpp"
#include "swingup/model/problem.hpp"
#include "swingup/trajectory/trajectory.hpp"

namespace swingup {

struct Prediction {
  Vec6 x;            ///< [q1, q2, q3, dq1, dq2, dq3] at the end time
  int flag = 0;      ///< 0, or the integrator's error flag
  long rhs_evals = 0;
  bool ok() const { return flag == 0; }
};

class PassivePredictor {
 public:
  PassivePredictor(const SwingUpProblem& problem, const IntegratorOptions& options);
  PassivePredictor(PassivePredictor&& other) noexcept;
  PassivePredictor(const PassivePredictor&) = delete;

  /// State at t_end (default: params.ts), from rest at the problem's initial state.
  Prediction predict(const TrajectoryParams& params, double t_end = -1.0);

  /// Integrates eq. (10) from (t0, y0) to t1 for the passive sub-state
  /// y = [q2, q3, dq2, dq3] (a multiple-shooting segment). Returns the integrator flag.
  int segment(const TrajectoryParams& params, double t0, const double* y0, double t1, double* y1);

  /// Full predicted state at t given the passive sub-state y = [q2, q3, dq2, dq3].
  Vec6 full_state(double t, const double* y) const;

  const SwingUpProblem& problem() const { return problem_; }
  const PlantCoefficients& coefficients() const { return coef_; }

  /// Right-hand side of eq. (10) on y = [q2, q3, dq2, dq3].
  static int rhs(double t, const double* y, double* dy, void* self);

 private:
  SwingUpProblem problem_;
  PlantCoefficients coef_;
  ActiveTrajectory traj_;
  ErkSolver solver_;
};

}  // namespace swingup
