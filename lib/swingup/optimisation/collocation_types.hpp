#pragma once
// The value types of a collocation: bounds, knots, solver options and report
// (hermite_simpson.hpp transcribes and solves; this header needs no Ipopt).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

namespace swingup::collocation {

struct Bounds {
  double u_limit = 0.0;       ///< |u| <= u_limit at knots and midpoints; 0: none
  double T_min = 1, T_max = 1;
};

/// One transcribed trajectory (knots, midpoint inputs, final time).
template <int NX>
struct Knots {
  using Vec = Eigen::Matrix<double, NX, 1>;
  double T = 0;
  std::vector<Vec> x;            ///< N + 1 states
  std::vector<double> u, u_mid;  ///< N + 1 knot inputs, N midpoint inputs
  int intervals() const { return static_cast<int>(u_mid.size()); }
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
  double objective = NAN;      ///< effort, unscaled: integral of u^2 dt
};

/// The input of a Hermite-Simpson interval at fraction s in [0, 1]: the quadratic
/// through (u_a, u_c, u_b) at s = 0, 1/2, 1.
inline double quadratic_input(double ua, double uc, double ub, double s) {
  return ua * (1 - s) * (1 - 2 * s) + 4 * uc * s * (1 - s) + ub * s * (2 * s - 1);
}

}  // namespace swingup::collocation
