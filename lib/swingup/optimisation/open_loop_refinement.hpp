#pragma once
// Newton on a nominal's torques so that its open-loop flight arrives (beyond the paper;
// docs/collocation.md, 'Open-loop refinement').
//
// A transcription's samples are consistent with its own integrator (RK4 at a fixed
// step) to its step error, about 1e-8 per sample; the open-loop flight from the start
// amplifies those defects by the motion's instability, up to 1e6 on the swing-ups, so
// the nominal's true terminal error is 1e-6 to 1 although every defect is tiny. The
// refinement flies the torques open loop by a fixed-step 8th-order method in extended
// precision (accurate to about 1e-15 per sample, rounding 2000 times below double's, and
// smooth in the torques as no adaptive integrator is),
// linearises each sample's map (RK4 with its propagated derivative, ample for Newton),
// and corrects the torques by the least-norm step that removes the terminal error,
// keeping |tau1| <= the limit. The refined samples are that flight, and the check that
// follows (ARKODE, another method) judges it independently.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <vector>

#include "swingup/model/model.hpp"
#include "swingup/optimisation/collocation_types.hpp"
#include "swingup/trajectory/nominal.hpp"

namespace swingup {

struct OpenLoopRefinementOptions {
  int max_iterations = 20;      ///< Newton steps; 0: none
  double tolerance = 1e-10;     ///< stop when |x(t_s) - x*|_1 is below this
  double acceptance = 1e-6;     ///< keep the refined flight if its |x(t_s) - x*|_1 is below this
  int flight_steps = 16;        ///< fixed Fehlberg 7(8) steps per sample of the flight Newton drives (fly_open_loop_fixed)
  /// The flight's arithmetic. Extended: in double the flight's own rounding, amplified to
  /// t_s, moves its terminal state by 1e-7 to 1e-3 on the shipped nominals, so Newton would
  /// refine towards one rounding of the flight; in long double the flights at 8-32 steps
  /// per sample agree to 1e-8 (6e-7 on case 3's ensemble nominal: truncation at 8 steps;
  /// docs/collocation.md, 'Open-loop refinement').
  Precision flight_precision = Precision::Extended;
  int linearisation_steps = 32; ///< RK4 steps per sample for each sample's Jacobian
  /// Stop once below stall_below when a Newton step leaves more than this fraction of
  /// the terminal error (1: never): Newton has met its floor there, not the tolerance. A torque is a
  /// double, and one ulp of an early one (7e-15 N m) moves x(t_s) by up to 4e-10, so a
  /// 3000-sample swing-up stalls at about 1e-9, 40 times below what flights at 8 and 32
  /// steps per sample agree to (docs/collocation.md, 'Open-loop refinement'); before this
  /// rule the README's example spent 18 of its 20 steps (37 of 42 s) on 4e-9 -> 1.2e-9.
  double stall_ratio = 0.5;
  double stall_below = 1e-8;    ///< a stall counts only below this terminal error (the flights' agreement)
  /// Called after every Newton step with its number and the flight's terminal error
  /// (a terminal's progress line); none by default.
  std::function<void(int iteration, double terminal_error)> progress;
};

struct OpenLoopRefinementReport {
  bool converged = false;       ///< the terminal error reached the tolerance
  bool applied = false;         ///< it reached the acceptance: `s` is the refined flight
  bool stalled = false;         ///< it stopped on stall_ratio, within the acceptance
  int iterations = 0;
  double error_before = NAN;    ///< |x(t_s) - x*|_1 of the input's open-loop flight
  double error_after = NAN;     ///< of the refined flight
  double max_torque_change = 0; ///< max_k |tau_k refined - tau_k| [N m]
  double max_state_change = 0;  ///< max_k |x_k refined - x_k|_inf: how far the samples moved
  std::vector<double> history;  ///< the terminal error after each Newton step
  double seconds = 0;           ///< wall time of the refinement
};

/// d x_N / d u_k (6 x N) along the flight x: each sample's RK4 map (`steps` steps) and its
/// propagated derivative, chained backwards.
Eigen::MatrixXd open_loop_terminal_jacobian(const PlantCoefficients& c, const std::vector<double>& u, double h,
                                            const std::vector<Vec6>& x, int steps);

/// Refines `s` in place (torques and sample states; its feedback is kept): see the header.
/// `torque_limit` 0: none. `s` changes only if the flight's terminal error reaches the
/// acceptance; its last state is then the target exactly (the residual is the last
/// sample's defect). A nominal that cannot be refined keeps its samples.
OpenLoopRefinementReport refine_open_loop(const PlantCoefficients& c, collocation::Samples<6>& s, const Vec6& target,
                                          double torque_limit, const OpenLoopRefinementOptions& o = {});

}  // namespace swingup
