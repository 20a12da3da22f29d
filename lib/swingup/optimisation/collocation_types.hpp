#pragma once
// The value types of a transcription: bounds, objective, solver options and
// report (multiple_shooting.hpp transcribes and solves; this header needs no Ipopt).
#include <Eigen/Core>
#include <cmath>
#include <functional>

#include "swingup/invalid_option.hpp"
#include <string>
#include <vector>

#include "swingup/enum_names.hpp"
#include "swingup/trajectory/samples.hpp"

namespace swingup::collocation {

/// Samples a collocation may ask for over its t_s window (rate x the window's end): the
/// APP's and the chains' alike, checked before the solve.
inline constexpr double kMaxSamples = 20000;

struct Bounds {
  double u_limit = 0.0;       ///< |u| <= u_limit on every sample; 0: none
  double T_min = 1, T_max = 1;
};

using swingup::Samples;  // the trajectory type (trajectory/samples.hpp) the transcription solves for


/// What the solver minimises. Effort is the integral of u^2 (exact for the held input);
/// Peak minimises max |u| (an epigraph variable s with -s <= u_k <= s) plus
/// `peak_effort_weight` times the scaled effort, which picks one of the many inputs
/// with the least peak. `smoothness` [s^2] adds that weight times the integral of
/// (du/dt)^2, as the sum of (u_k+1 - u_k)^2 / h.
enum class Objective { Effort, Peak };
inline constexpr Named<Objective> kObjectiveNames[] = {{Objective::Effort, "effort"}, {Objective::Peak, "peak"}};
struct ObjectiveOptions {
  Objective kind = Objective::Effort;
  double smoothness = 0.0;           ///< [s^2]
  double peak_effort_weight = 1e-3;  ///< relative weight of the effort under Peak
};

/// The Hessian of the Lagrangian Ipopt works with. LimitedMemory: Ipopt's own L-BFGS
/// over all variables. Exact: the objective's exact Hessian plus, per shooting segment,
/// the second derivatives of its defects over its parameters (start state, two torque
/// knots, T), by forward differences of the analytic segment Jacobian: about P = 9
/// Jacobians per evaluation, for Newton's convergence near a solution
/// (docs/collocation.md, 'Solve time'). The ensemble's Exact adds each member segment's
/// block the same way (ensemble_shooting.hpp).
enum class Hessian { LimitedMemory, Exact };
inline constexpr Named<Hessian> kHessianNames[] = {{Hessian::LimitedMemory, "limited-memory"},
                                                   {Hessian::Exact, "exact"}};

/// The sizes and weights a transcription needs besides the model.
struct ShootingSetup {
  Bounds bounds;
  ObjectiveOptions objective;
  int steps = 4;             ///< RK4 steps per sample
  int segment = 10;          ///< samples per shooting segment (and per torque knot interval)
  double input_scale = 1.0;  ///< typical |u|: the objective is scaled by it
  Hessian hessian = Hessian::LimitedMemory;
};

/// What a solve leaves to warm-start a neighbouring problem (the same start and
/// target on another grid or t_s): its grid, its torque knots (held values do not
/// determine them), and Ipopt's multipliers, one per constraint and one per variable
/// for each of its bounds.
struct WarmStart {
  int samples = 0, segments = 0;
  std::vector<double> knots, constraints, lower, upper;
  bool empty() const { return constraints.empty(); }
};

struct SolveOptions {
  int max_iterations = 3000;
  double tolerance = 1e-8;             ///< Ipopt's tol (scaled NLP error)
  double constraint_tolerance = 1e-9;  ///< Ipopt's constr_viol_tol on the defects
  double max_seconds = 600;
  int print_level = 0;                 ///< Ipopt's own output, 0 to 12
  /// Start from the given iterate and multipliers with a small barrier parameter
  /// (a re-solve of a solved neighbour; Ipopt's warm_start_init_point).
  bool warm_start = false;
  double warm_mu = 1e-8;               ///< the barrier parameter a warm start begins at
  /// Ipopt's obj_scaling_factor: the objective as Ipopt sees it is this times ours. Ipopt
  /// scales gradients down (above 100), never up, so a small objective is left small.
  /// 0: the solve's default, with_objective_scaling below (a bare solve: 1).
  double objective_scaling = 0.0;
  /// Ipopt's fast_step_computation: the search direction from one solve of the KKT
  /// system, without its residual or iterative refinement (docs/collocation.md, 'Solve
  /// time'). For a solve whose end another solve moves, not for the last one.
  bool fast_step_computation = false;
  /// Called after every Ipopt iteration with its number and the constraint violation
  /// (a terminal's progress line); none by default. Not part of the solve's result.
  std::function<void(int iteration, double constraint_violation)> progress;
  /// Throws InvalidOption naming the field ("solver.max_iterations", ...), value and range.
  void validate() const;
};

/// `o` with its objective scaling resolved for a swing-up under `kind`: as set, or where it
/// is 0, 100 for the effort objective and 1 for the peak. The scaled effort of a swing-up is
/// about 1 % of that of its bound held throughout, and Ipopt then all but ignores the
/// objective while it restores feasibility; 100 brings it to order one (docs/collocation.md,
/// 'Solve time').
inline SolveOptions with_objective_scaling(SolveOptions o, Objective kind) {
  if (o.objective_scaling <= 0) o.objective_scaling = kind == Objective::Effort ? 100.0 : 1.0;
  return o;
}

struct SolveReport {
  bool success = false;        ///< Ipopt converged (to its tolerance or an acceptable point)
  std::string status;          ///< Ipopt's return status, in words
  int iterations = 0;
  double max_defect = NAN;     ///< of the returned transcription
  double effort = NAN;         ///< integral of u^2 dt
  double peak = NAN;           ///< max |u|
  double seconds = 0;          ///< wall time in Ipopt (with the function evaluations)
  WarmStart warm;              ///< the returned iterate's, for a neighbouring solve
};

}  // namespace swingup::collocation
