#pragma once
// The value types of a transcription: bounds, samples, objective, solver options and
// report (multiple_shooting.hpp transcribes and solves; this header needs no Ipopt).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "swingup/enum_names.hpp"

namespace swingup::collocation {

struct Bounds {
  double u_limit = 0.0;       ///< |u| <= u_limit on every sample; 0: none
  double T_min = 1, T_max = 1;
};

/// A trajectory under a zero-order-hold input: N samples of h = T / N, the state at
/// the N + 1 sample boundaries and the input held over each sample.
template <int NX>
struct Samples {
  using Vec = Eigen::Matrix<double, NX, 1>;
  double T = 0;
  std::vector<Vec> x;    ///< N + 1 states
  std::vector<double> u; ///< N inputs, u[k] on [k h, (k + 1) h)
  /// Optional: the feedback gain K_k of each sample that a robust nominal was solved
  /// with (u = u_k - K_k (x - x_k)); empty for a plain nominal.
  std::vector<Eigen::Matrix<double, 1, NX>> feedback;
  int samples() const { return static_cast<int>(u.size()); }
};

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

/// The sizes and weights a transcription needs besides the model.
struct ShootingSetup {
  Bounds bounds;
  ObjectiveOptions objective;
  int steps = 4;             ///< RK4 steps per sample
  int segment = 10;          ///< samples per shooting segment (and per torque knot interval)
  double input_scale = 1.0;  ///< typical |u|: the objective is scaled by it
};

struct SolveOptions {
  int max_iterations = 3000;
  double tolerance = 1e-8;             ///< Ipopt's tol (scaled NLP error)
  double constraint_tolerance = 1e-9;  ///< Ipopt's constr_viol_tol on the defects
  double max_seconds = 600;
  int print_level = 0;                 ///< Ipopt's own output, 0 to 12
};

struct SolveReport {
  bool success = false;        ///< Ipopt converged (to its tolerance or an acceptable point)
  std::string status;          ///< Ipopt's return status, in words
  int iterations = 0;
  double max_defect = NAN;     ///< of the returned transcription
  double effort = NAN;         ///< integral of u^2 dt
  double peak = NAN;           ///< max |u|
};

}  // namespace swingup::collocation
