#pragma once
// Torque-limited swing-up by direct collocation (beyond the paper): the full state and
// the torque at the knots of [0, t_s], t_s free inside the case's window, the exact
// start and target as boundary conditions, |tau1| <= the actuator limit at every knot
// and collocation point, minimum effort. The transcription is Hermite-Simpson
// (hermite_simpson.hpp), solved by Ipopt. Where eq. (6) with a terminal correction is a
// thin family of torque histories, this searches all of them.
//
// Every solution is verified independently of the collocation: each knot interval is
// re-integrated by ARKODE at a tight tolerance from its knot state under the
// transcription's own torque, and the open-loop run from the start is integrated
// through all of them to the target.
#include <string>
#include <vector>

#include "swingup/model/problem.hpp"
#include "swingup/optimisation/collocation_types.hpp"
#include "swingup/simulation/integrator.hpp"
#include "swingup/trajectory/trajectory.hpp"

namespace swingup {

struct CollocationOptions {
  int intervals = 200;
  double torque_limit = 186.0;  ///< [N m] |tau1| bound; 0: none
  collocation::SolveOptions solver;
  IntegratorOptions verify{1e-12, 1e-12, ErkMethod::Fehlberg78, 10000000};
};

/// Independent check of a transcription (ARKODE at `verify`).
struct CollocationCheck {
  double max_defect = NAN;        ///< max over intervals of |x(t_k+1) - x_k+1|_inf, each from its knot
  int worst_interval = -1;
  double terminal_error_l1 = NAN; ///< |x(t_s) - x*|_1 of the open-loop run from x0 through all intervals
  double max_torque = NAN;        ///< max |tau1| over knots and midpoints
};

struct CollocationResult {
  collocation::SolveReport solve;
  collocation::Knots<6> knots;
  CollocationCheck check;
  double seconds = 0;
};

/// Initial guess: the eq. (6) trajectory `traj` (with its correction, if any), its
/// passive links' eq. (10) prediction and the inverse-dynamics torque, sampled at the
/// knots of [0, traj.ts] (t_s clamped into the case's window).
collocation::Knots<6> guess_from_trajectory(const SwingUpProblem& p, const TrajectoryParams& traj, int intervals);

/// Solves the case's swing-up from `guess` (its knot count sets the mesh).
CollocationResult collocate_swing_up(const SwingUpProblem& p, const collocation::Knots<6>& guess,
                                     const CollocationOptions& o);

/// Re-integrates every interval of `k` on the plant `c` (see CollocationCheck).
CollocationCheck check_knots(const PlantCoefficients& c, const collocation::Knots<6>& k, const Vec6& target,
                             const IntegratorOptions& verify);

}  // namespace swingup
