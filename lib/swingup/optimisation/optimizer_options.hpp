#pragma once
// What optimise_trajectory is asked to do (a config's [optimizer] table): the mode,
// Algorithm 1's options, the box bounds of the decision vector, and the hybrid mode's
// stages (LM polishing, restarts, robust plant set, terminal correction).
#include <cstdint>
#include <string>
#include <vector>

#include "swingup/model/problem.hpp"
#include "swingup/optimisation/ide.hpp"
#include "swingup/optimisation/levenberg_marquardt.hpp"
#include "swingup/trajectory/trajectory.hpp"

#include "swingup/enum_names.hpp"

namespace swingup {

enum class OptimizerMode { Paper, Hybrid };
inline constexpr Named<OptimizerMode> kOptimizerModeNames[] = {{OptimizerMode::Paper, "paper"},
                                                               {OptimizerMode::Hybrid, "hybrid"}};
inline const char* to_string(OptimizerMode m) { return name_of(kOptimizerModeNames, m); }

/// Box bounds of the decision vector (the paper does not print them: chosen).
struct SearchBounds {
  double A_max = 10.0;               ///< A_i in [-A_max, A_max]
  double s_min = 0.05, s_max = 1.0;  ///< s_i
  double k_min = 1.0, k_max = 10.0;  ///< k
  // t_s in the case's interval; t_i in [0, ts_max].
};

/// The IDE's evaluations of f (eq. 11) one optimisation may ask for (OptimizerOptions::validate).
inline constexpr double kMaxObjectiveEvaluations = 1e8;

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
  /// Throws InvalidOption naming the field ("ide.np", "bounds.s_min", "lm.max_iterations",
  /// ...), its value and range: the one check, which the case reader and
  /// optimise_trajectory call.
  void validate() const;
};

/// The box of the packed decision vector (trajectory.hpp's pack): t_s in the case's
/// interval, the rest from o.bounds.
Bounds make_bounds(const SwingUpProblem& problem, const OptimizerOptions& o);

}  // namespace swingup
