#pragma once
// Finding t_s and eq. (6)'s parameters so that all links arrive upright at rest
// (f < target). Two modes:
//   paper  — Algorithm 1 exactly (IDE over the box bounds, objective f of eq. 11);
//   hybrid — IDE for the global search, then Levenberg-Marquardt on the 6 end-state
//            residuals from the best distinct candidates, with restarts of the whole
//            search under derived seeds until the target is met or the budget ends;
//            optionally (correction_terms > 0, beyond the paper) a terminal-correction
//            stage after each round: LM on the coefficients of trajectory.hpp's
//            terminal correction, t_s and eq. (6) fixed, from the round's best.
// Every result is re-verified at the tighter verify tolerance.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "swingup/optimisation/ide.hpp"
#include "swingup/optimisation/levenberg_marquardt.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup {

enum class OptimizerMode { Paper, Hybrid };
const char* to_string(OptimizerMode m);
bool parse_optimizer_mode(const std::string& s, OptimizerMode& out);

/// Box bounds of the decision vector (not printed in the paper: notes, item 8).
struct SearchBounds {
  double A_max = 10.0;               ///< A_i in [-A_max, A_max]
  double s_min = 0.05, s_max = 1.0;  ///< s_i
  double k_min = 1.0, k_max = 10.0;  ///< k
  // t_s in the case's interval; t_i in [0, ts_max].
};

struct OptimizerOptions {
  OptimizerMode mode = OptimizerMode::Paper;
  IdeOptions ide;                 ///< paper: Np 50, Gmax 500, F0 0.5, cr0 0.75 (eq. 30)
  SearchBounds bounds;
  int n_gauss = kPaperGaussians;  ///< > 2 departs from the paper
  // hybrid only
  int hybrid_generations = 150;   ///< IDE generations per restart before polishing
  int polish_candidates = 8;      ///< distinct best individuals polished by LM
  int restarts = 4;               ///< whole-search restarts (derived seeds)
  int shooting_segments = 1;      ///< LM on single (1) or multiple (> 1) shooting
  // Robust trajectories (beyond the paper): f averaged over the nominal plant and
  // robust_plants perturbed ones (+-robust_mass, +-robust_inertia relative, uniform,
  // drawn with the counter-based generator from robust_seed).
  int robust_plants = 0;
  double robust_mass = 0.05, robust_inertia = 0.05;
  std::uint64_t robust_seed = 1;
  LmOptions lm;
  // Terminal correction (hybrid only, beyond the paper): 0 terms = off.
  int correction_terms = 0;                       ///< Chebyshev terms n (<= kMaxCorrectionTerms)
  std::vector<int> correction_powers{4, 6, 8}; ///< envelope exponents m, one attempt each
  int correction_candidates = 2;                  ///< best distinct LM end points corrected per round
  int correction_iterations = 200;                ///< LM iterations per attempt
  double correction_rtol = 1e-10;                 ///< rtol = atol of the stage's integrator
  double max_seconds = 1800.0;    ///< wall-clock budget for the hybrid mode
};

Bounds make_bounds(const SwingUpProblem& problem, const OptimizerOptions& o);

/// The plants a robust objective averages over: the nominal first, then the draws.
std::vector<PlantParams> robust_plant_set(const PlantParams& nominal, const OptimizerOptions& o);

/// The objective f of eq. (11) with one PassivePredictor per thread (and per plant, for
/// a robust objective: f is then the mean over the plants).
class SwitchingObjective {
 public:
  SwitchingObjective(const SwingUpProblem& problem, const IntegratorOptions& integ, int n_gauss, int threads,
                     const std::vector<PlantParams>& plants = {});
  /// 6 per plant.
  int residual_size() const { return 6 * static_cast<int>(workers_[0].size()); }
  double operator()(const double* x, int thread);
  /// Signed end-state residuals [q - q*, dq] at t_s, plant after plant; false if an
  /// integration failed.
  bool residual(const double* x, int thread, Eigen::VectorXd& r);
  /// Multiple shooting with M segments of equal length on [0, t_s]: z = [params,
  /// passive states at the M - 1 inner nodes]; residuals = continuity defects (4 per
  /// inner node) then the 6 end-state residuals.
  bool shooting_residual(const Eigen::VectorXd& z, int M, int thread, Eigen::VectorXd& r);
  /// Initial nodes for z from one single-shooting pass (zero defects).
  bool shooting_start(const double* x, int M, int thread, Eigen::VectorXd& z);
  int n_gauss() const { return n_gauss_; }

 private:
  std::vector<std::vector<PassivePredictor>> workers_;  // [thread][plant]
  int n_gauss_;
};

/// The terminal-correction stage on one start: LM on p.correction.c (p.correction.terms
/// and .power set by the caller; t_s and eq. 6 fixed) against the end-state residuals
/// of every predictor in `plants` (one plant: the nominal; several: a robust
/// correction, least squares over the set). Writes the solved coefficients into p.
LmResult solve_terminal_correction(std::vector<PassivePredictor>& plants, TrajectoryParams& p, const LmOptions& o);

struct OptimizationResult {
  TrajectoryParams params;
  SwitchingCost cost;          ///< at the working tolerance
  SwitchingCost verified;      ///< at the verify tolerance
  double f_robust = NAN;       ///< the mean f over the robust plant set (robust_plants > 0)
  bool ts_in_interval = false;
  bool success = false;        ///< verified f < target and t_s in the interval
  int generations = 0;
  long evaluations = 0;
  double seconds = 0.0;
  int restarts_used = 0;
  std::vector<double> history; ///< best f per generation (hybrid: across restarts, LM as extra points)
  std::vector<std::string> log;  ///< one line per stage, for the record
};

struct OptimizerProgress {
  int generation;
  double best_f;
  long evaluations;
  double seconds;
  const char* stage;
};
using OptimizerMonitor = std::function<void(const OptimizerProgress&)>;

OptimizationResult optimise_trajectory(const SwingUpProblem& problem, const IntegratorOptions& integ,
                                       const IntegratorOptions& verify, const OptimizerOptions& o,
                                       const OptimizerMonitor& monitor = {});

}  // namespace swingup
