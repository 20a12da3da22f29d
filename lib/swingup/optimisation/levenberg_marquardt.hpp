#pragma once
// Levenberg-Marquardt for box-constrained nonlinear least squares, min 0.5 |r(x)|^2,
// with a forward-difference Jacobian. Used to polish the IDE's best candidates on the
// end-state residual of the swing-up (6 residuals, 8+ unknowns: a shooting problem).
// Serial by design: callers run several solves in parallel, one per thread.
#include <Eigen/Core>
#include <functional>
#include <iosfwd>
#include <vector>

#include "swingup/enum_names.hpp"

namespace swingup {

struct LmOptions {
  int max_iterations = 100;
  double initial_lambda = 1e-3;   ///< initial mu of the damping mu |r|, relative to column scales
  double fd_relative_step = 1e-7; ///< forward-difference step, relative to max(|x|, 1)
  double cost_tolerance = 1e-14;  ///< stop when 0.5 |r|^2 falls below
  double step_tolerance = 1e-12;  ///< stop when the step is this small relative to |x|
  int max_inner = 30;             ///< rejected steps per iteration before giving up
  /// Throws InvalidOption naming the field, its value and range.
  void validate() const;
};

/// Why a solve ended.
enum class LmStop {
  NotRun,                  ///< a default LmResult: no solve
  IterationLimit,
  CostBelowTolerance,
  StepBelowTolerance,
  NoDecrease,              ///< max_inner rejected steps: a local minimum of |r|
  NotEvaluableAtStart,
  NotEvaluableNearIterate  ///< a forward-difference point could not be evaluated
};
inline constexpr Named<LmStop> kLmStopNames[] = {
    {LmStop::NotRun, "not run"},
    {LmStop::IterationLimit, "iteration limit"},
    {LmStop::CostBelowTolerance, "cost below tolerance"},
    {LmStop::StepBelowTolerance, "step below tolerance"},
    {LmStop::NoDecrease, "no decrease (local minimum of |r|)"},
    {LmStop::NotEvaluableAtStart, "residual not evaluable at the start"},
    {LmStop::NotEvaluableNearIterate, "residual not evaluable near the iterate"}};
inline const char* to_string(LmStop s) { return name_of(kLmStopNames, s); }
std::ostream& operator<<(std::ostream& os, LmStop s);

struct LmResult {
  Eigen::VectorXd x;
  Eigen::VectorXd r;
  double cost = 0;                 ///< 0.5 |r|^2
  int iterations = 0;
  long evaluations = 0;
  std::vector<double> cost_history;  ///< after each accepted iteration
  LmStop stop = LmStop::NotRun;
};

/// Residual: writes r(x) (size m) and returns false if it cannot be evaluated.
using ResidualFn = std::function<bool(const Eigen::VectorXd& x, Eigen::VectorXd& r)>;

LmResult levenberg_marquardt(const ResidualFn& residual, Eigen::VectorXd x0, int m,
                             const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const LmOptions& o);

}  // namespace swingup
