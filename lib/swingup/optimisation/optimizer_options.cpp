#include "swingup/optimisation/optimizer_options.hpp"

#include <string>

#include "swingup/invalid_option.hpp"

namespace swingup {

void IdeOptions::validate() const {  // Algorithm 1
  const char* S = "IdeOptions";
  require_option(np >= 5 && np <= 100000, S, "np", np, "[5, 100000]");
  require_option(gmax >= 1 && gmax <= 10000000, S, "gmax", gmax, "[1, 1e7]");
  require_option(F0 > 0 && F0 <= 2, S, "F0", F0, "(0, 2]");
  require_option(cr0 >= 0 && cr0 <= 1, S, "cr0", cr0, "[0, 1]");
  require_option(elite_fraction >= 0 && elite_fraction <= 0.5, S, "elite_fraction", elite_fraction, "[0, 0.5]");
  require_option(reset_period >= 0 && reset_period <= 10000000, S, "reset_period", reset_period, "[0, 1e7] (0: never)");
  require_option(reset_fraction >= 0 && reset_fraction <= 1, S, "reset_fraction", reset_fraction, "[0, 1]");
  require_option(target > 0 && target < 1e300, S, "target", target, "(0, 1e300)");
  require_option(threads >= 0 && threads <= 1024, S, "threads", threads, "[0, 1024] (0: all cores)");
}

void LmOptions::validate() const {
  const char* S = "LmOptions";
  require_option(max_iterations >= 1 && max_iterations <= 1000000, S, "max_iterations", max_iterations, "[1, 1e6]");
  require_option(initial_lambda > 0 && initial_lambda < 1e300, S, "initial_lambda", initial_lambda, "(0, 1e300)");
  require_option(fd_relative_step > 0 && fd_relative_step <= 1e-2, S, "fd_relative_step", fd_relative_step, "(0, 1e-2]");
  require_option(cost_tolerance >= 0 && cost_tolerance < 1e300, S, "cost_tolerance", cost_tolerance, "[0, 1e300)");
  require_option(step_tolerance >= 0 && step_tolerance < 1, S, "step_tolerance", step_tolerance, "[0, 1)");
  require_option(max_inner >= 1 && max_inner <= 1000, S, "max_inner", max_inner, "[1, 1000]");
}

namespace {
// A member struct's InvalidOption under this struct's name, its field prefixed.
template <class Check>
void nested(const char* structure, const char* prefix, const Check& check) {
  try {
    check();
  } catch (const InvalidOption& e) {
    throw InvalidOption(structure, prefix + e.field, e.value, e.range);
  }
}
}  // namespace

void OptimizerOptions::validate() const {
  const char* S = "OptimizerOptions";
  nested(S, "ide.", [this] { ide.validate(); });
  nested(S, "lm.", [this] { lm.validate(); });
  require_option(n_gauss >= 1 && n_gauss <= kMaxGaussians, S, "n_gauss", n_gauss, "[1, " + std::to_string(kMaxGaussians) + "]");
  require_option(bounds.A_max > 0 && bounds.A_max < 1e300, S, "bounds.A_max", bounds.A_max, "(0, 1e300)");
  require_option(bounds.s_min > 0, S, "bounds.s_min", bounds.s_min, "(0, s_max)");
  require_option(bounds.s_max > bounds.s_min && bounds.s_max < 1e300, S, "bounds.s_max", bounds.s_max, "(s_min, 1e300)");
  require_option(bounds.k_min > 0, S, "bounds.k_min", bounds.k_min, "(0, k_max)");
  require_option(bounds.k_max > bounds.k_min && bounds.k_max < 1e300, S, "bounds.k_max", bounds.k_max, "(k_min, 1e300)");
  require_option(hybrid_generations >= 1 && hybrid_generations <= 10000000, S, "hybrid_generations", hybrid_generations, "[1, 1e7]");
  require_option(polish_candidates >= 1 && polish_candidates <= 10000, S, "polish_candidates", polish_candidates, "[1, 10000]");
  require_option(restarts >= 0 && restarts <= 100000, S, "restarts", restarts, "[0, 100000]");
  require_option(shooting_segments >= 1 && shooting_segments <= 1000, S, "shooting_segments", shooting_segments, "[1, 1000]");
  require_option(robust_plants >= 0 && robust_plants <= 1000, S, "robust_plants", robust_plants, "[0, 1000]");
  require_option(robust_plants == 0 || shooting_segments == 1, S, "shooting_segments", shooting_segments,
                 "1 with robust_plants > 0 (multiple shooting is for the nominal plant only)");
  // The work, bounded before it starts: objective evaluations of the IDE (eq. 11), at
  // some 20 us each on one core (docs/performance.md), at most about half an hour.
  const double evaluations = mode == OptimizerMode::Paper ? static_cast<double>(ide.np) * ide.gmax
                                                           : static_cast<double>(ide.np) * hybrid_generations * (restarts + 1.0);
  require_option(evaluations <= kMaxObjectiveEvaluations, S, mode == OptimizerMode::Paper ? "ide.gmax" : "hybrid_generations",
                 mode == OptimizerMode::Paper ? ide.gmax : hybrid_generations,
                 "np x generations" + std::string(mode == OptimizerMode::Paper ? "" : " x (restarts + 1)") +
                     " <= 1e8 objective evaluations (asked: " + std::to_string(static_cast<long long>(evaluations)) + ")");
  require_option(robust_mass >= 0 && robust_mass < 1, S, "robust_mass", robust_mass, "[0, 1)");
  require_option(robust_inertia >= 0 && robust_inertia < 1, S, "robust_inertia", robust_inertia, "[0, 1)");
  require_option(correction_terms >= 0 && correction_terms <= kMaxCorrectionTerms, S, "correction_terms", correction_terms,
                 "[0, " + std::to_string(kMaxCorrectionTerms) + "]");
  require_option(correction_terms == 0 || mode == OptimizerMode::Hybrid, S, "correction_terms", correction_terms,
                 "0 with mode = paper (the correction stage is the hybrid mode's)");
  require_option(!correction_powers.empty(), S, "correction_powers", 0, "a non-empty list of integers 2 to 16");
  for (int m : correction_powers) require_option(m >= 2 && m <= 16, S, "correction_powers", m, "integers 2 to 16");
  require_option(correction_candidates >= 1 && correction_candidates <= 1000, S, "correction_candidates", correction_candidates, "[1, 1000]");
  require_option(correction_iterations >= 1 && correction_iterations <= 1000000, S, "correction_iterations", correction_iterations, "[1, 1e6]");
  require_option(correction_rtol >= 1e-14 && correction_rtol <= 1e-4, S, "correction_rtol", correction_rtol, "[1e-14, 1e-4]");
  require_option(max_seconds > 0 && max_seconds < 1e300, S, "max_seconds", max_seconds, "(0, 1e300) s");
}

Bounds make_bounds(const SwingUpProblem& pb, const OptimizerOptions& o) {
  TrajectoryParams lo, hi;
  lo.n_gauss = hi.n_gauss = o.n_gauss;
  lo.ts = pb.ts_min;
  hi.ts = pb.ts_max;
  for (int i = 0; i < o.n_gauss; ++i) {
    lo.A[i] = -o.bounds.A_max;
    hi.A[i] = o.bounds.A_max;
    lo.t[i] = 0.0;
    hi.t[i] = pb.ts_max;
    lo.s[i] = o.bounds.s_min;
    hi.s[i] = o.bounds.s_max;
  }
  lo.k = o.bounds.k_min;
  hi.k = o.bounds.k_max;
  Bounds b;
  b.lo.resize(lo.size());
  b.hi.resize(hi.size());
  pack(lo, b.lo.data());
  pack(hi, b.hi.data());
  return b;
}

}  // namespace swingup
