#pragma once
// Torque-limited swing-up by direct multiple shooting (beyond the paper): the state at
// every control sample of [0, t_s] and the torque held over each sample, t_s inside
// the case's window, the exact start and target as boundary conditions, |tau1| <= the
// actuator limit on every sample; minimum effort, or minimum peak torque, with an
// optional smoothness term. The transcription is multiple_shooting.hpp, solved by Ipopt
// with the model's analytic linearisation (docs/collocation.md).
//
// Two solves: t_s free, then t_s moved to the nearest whole number of control samples
// inside the window and the grid re-solved with t_s fixed, so that the nominal's torque
// is piecewise constant on the controllers' own sample grid and a zero-order hold
// applies it exactly.
//
// Every solution is then refined so that its open-loop flight arrives, and verified
// independently of the transcription: each sample is re-integrated by ARKODE at a tight
// tolerance from its state under its torque, and the open-loop run from the start is
// integrated through all of them to the target.
#include "swingup/model/problem.hpp"
#include "swingup/optimisation/collocation_types.hpp"
#include "swingup/optimisation/open_loop_refinement.hpp"
#include "swingup/numerics/integrator.hpp"
#include "swingup/trajectory/nominal.hpp"

namespace swingup {

/// One set of defaults (`swingup collocate`'s flags start from them); validate() names the
/// field, its value and the range, and collocate_swing_up calls it.
struct CollocationOptions {
  double rate_hz = 1000.0;      ///< the control grid: one sample is 1 / rate_hz (after the snap); 0: no snap
  int steps = 4;                ///< RK4 steps per sample (the snapped re-solve's: the nominal's)
  /// The free-time solve's RK4 steps per sample; 0: `steps`. Its iterations are a long
  /// descent whose end the snapped re-solve moves anyway, so it can fly a coarser RK4
  /// (docs/collocation.md, 'Solve time').
  int free_steps = 1;
  /// The free-time solve's search directions without iterative refinement (Ipopt's
  /// fast_step_computation), for the same reason; the snapped re-solve refines its own.
  bool free_fast_directions = true;
  int segment = 10;             ///< samples per shooting segment and torque knot interval
  double torque_limit = 186.0;  ///< [N m] |tau1| bound; 0: none
  collocation::ObjectiveOptions objective;
  /// The free-time solve's Hessian and the snapped re-solve's: far from a solution the
  /// limited-memory one is as good and a quarter of the cost per iteration; from the free
  /// solve's point and multipliers the exact one converges in a few Newton steps
  /// (docs/collocation.md, 'Solve time').
  collocation::Hessian hessian = collocation::Hessian::LimitedMemory;
  collocation::Hessian snap_hessian = collocation::Hessian::Exact;
  collocation::SolveOptions solver;
  IntegratorOptions verify{1e-12, 1e-12, ErkMethod::Fehlberg78, 10000000};
  OpenLoopRefinementOptions refine;  ///< after the solve, on the verify integrator
  /// solver.objective_scaling 0 (the default) is resolved by collocation::with_objective_scaling.
  void validate() const;
};

using Samples6 = collocation::Samples<6>;

/// The RK4 steps per sample the free-time solve flies: `free_steps` when a snap follows
/// (rate_hz > 0) to move its solution onto `steps`; otherwise the free solve is the
/// nominal, on `steps`.
inline int free_solve_steps(const CollocationOptions& o) {
  return o.free_steps > 0 && o.rate_hz > 0 ? o.free_steps : o.steps;
}

/// The free-time solve's Ipopt options: `solver`, with the search directions unrefined
/// when `free_fast_directions` asks and a snap follows (rate_hz > 0) to refine its end.
inline collocation::SolveOptions free_solve_options(const CollocationOptions& o) {
  collocation::SolveOptions s = collocation::with_objective_scaling(o.solver, o.objective.kind);
  s.fast_step_computation = s.fast_step_computation || (o.free_fast_directions && o.rate_hz > 0);
  return s;
}

struct CollocationResult {
  collocation::SolveReport solve;  ///< of the last solve (iterations, seconds: of both)
  int free_iterations = 0;         ///< of the free-time solve alone
  double free_seconds = 0;
  Samples6 samples;
  NominalCheck check;
  OpenLoopRefinementReport refinement;
  double seconds = 0;
  double ts_free = NAN;            ///< t_s the free-time solve chose, before the snap
};

/// Initial guess: the eq. (6) trajectory `traj` (with its correction, if any), its
/// passive links' eq. (10) prediction and the inverse-dynamics torque averaged over
/// each of `samples` samples of [0, traj.ts] (t_s clamped into the case's window).
Samples6 guess_from_trajectory(const SwingUpProblem& p, const TrajectoryParams& traj, int samples);

/// Adds sum_m a_m sin(m pi t / t_s), m = 1..8, a_m uniform in [-amplitude, amplitude]
/// from `seed`, to the guess's torque: a deterministic restart that leads Ipopt to
/// another local optimum (the swing-up has many; docs/collocation.md, 'Solve time').
void perturb_guess(Samples6& guess, unsigned long long seed, double amplitude);

/// The transcription's setup from the options, t_s in [T_min, T_max].
collocation::ShootingSetup shooting_setup(const CollocationOptions& o, double T_min, double T_max);

/// The last stage of every solve: a solved nominal's open-loop refinement
/// (open_loop_refinement.hpp; none if o.refine.max_iterations is 0), then its check.
void refine_and_check(const SwingUpProblem& p, const CollocationOptions& o, CollocationResult& r);

/// Solves the case's swing-up from `guess` (see the header comment).
CollocationResult collocate_swing_up(const SwingUpProblem& p, const Samples6& guess, const CollocationOptions& o);

}  // namespace swingup
