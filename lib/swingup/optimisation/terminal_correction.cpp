#include "swingup/optimisation/terminal_correction.hpp"

#include <omp.h>

#include <algorithm>

#include "swingup/optimisation/objective.hpp"
#include "swingup/numerics/parallel.hpp"

namespace swingup {

LmResult solve_terminal_correction(std::vector<PassivePredictor>& plants, TrajectoryParams& p, const LmOptions& o) {
  const int n = p.correction.terms;
  ResidualFn fn = [&plants, &p, n](const Eigen::VectorXd& c, Eigen::VectorXd& r) {
    for (int j = 0; j < n; ++j) p.correction.c[j] = c(j);
    return stacked_end_residual(plants, p, r);
  };
  // Bounded only to keep q1 sane: a correction of 10 rad is not a swing-up.
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -10.0), hi = -lo;
  LmResult res = levenberg_marquardt(fn, Eigen::Map<const Eigen::VectorXd>(p.correction.c.data(), n),
                                     6 * static_cast<int>(plants.size()), lo, hi, o);
  for (int j = 0; j < n; ++j) p.correction.c[j] = res.x(j);
  return res;
}

namespace {
struct Attempt {
  TrajectoryParams p;
  double f = INFINITY;
  long evals = 0;
};

// Best candidates first (by mean L1, stable); failed LM end points start no attempt but
// still count against correction_candidates.
std::vector<Attempt> plan_attempts(const std::vector<LmResult>& polished, const OptimizerOptions& o) {
  std::vector<int> order(polished.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto f_of = [&](int i) { return mean_l1(polished[i].r); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return f_of(a) < f_of(c); });
  std::vector<Attempt> att;
  for (int i = 0; i < static_cast<int>(order.size()) && i < o.correction_candidates; ++i) {
    if (!(f_of(order[i]) < INFINITY)) continue;
    for (int m : o.correction_powers) {
      Attempt a;
      a.p = unpack(polished[order[i]].x.data(), o.n_gauss);
      a.p.correction.terms = o.correction_terms;
      a.p.correction.power = m;
      att.push_back(a);
    }
  }
  return att;
}

// Solves one attempt at correction_rtol, then scores it at the verify tolerance: where
// the end state is very sensitive (case 3) a solution at correction_rtol can miss the
// target there; a short LM polish at the verify tolerance then finishes it.
void solve_attempt(Attempt& a, std::vector<PassivePredictor>& corrector, std::vector<PassivePredictor>& verifier,
                   const LmOptions& lo, const LmOptions& polish, double target) {
  const LmResult lr = solve_terminal_correction(corrector, a.p, lo);
  a.evals = lr.evaluations;
  Eigen::VectorXd rv;
  if (!(mean_l1(lr.r) < INFINITY && stacked_end_residual(verifier, a.p, rv))) {
    a.f = INFINITY;
    return;
  }
  TrajectoryParams q = a.p;
  a.evals += 1;
  a.f = mean_l1(rv);
  if (a.f < target) return;
  const LmResult pv = solve_terminal_correction(verifier, q, polish);
  a.evals += pv.evaluations;
  if (mean_l1(pv.r) < a.f) {
    a.f = mean_l1(pv.r);
    a.p = q;
  }
}

double squared_size(const TerminalCorrection& c) {
  double n = 0;
  for (int j = 0; j < c.terms; ++j) n += c.c[j] * c.c[j];
  return n;
}

// Among the attempts that meet the target, the smallest correction (the gentlest
// departure from eq. 6, hence the least torque); otherwise the smallest f. -1: none.
int pick_attempt(const std::vector<Attempt>& att, double target) {
  int pick = -1;
  for (int i = 0; i < static_cast<int>(att.size()); ++i) {
    const bool ok = att[i].f < target;
    const bool pick_ok = pick >= 0 && att[pick].f < target;
    if (pick < 0 || (ok && (!pick_ok || squared_size(att[i].p.correction) < squared_size(att[pick].p.correction))) ||
        (!ok && !pick_ok && att[i].f < att[pick].f))
      pick = i;
  }
  return pick;
}
}  // namespace

// The stage's integrator is the working method at correction_rtol: the forward-difference
// Jacobian needs more digits than the IDE. A robust objective's plant set is corrected
// for as a whole (least squares).
CorrectionStage::CorrectionStage(const SwingUpProblem& problem, const std::vector<PlantParams>& plant_set,
                                 const IntegratorOptions& integ, const IntegratorOptions& verify,
                                 const OptimizerOptions& o, int threads)
    : o_(o), threads_(threads) {
  IntegratorOptions ci = integ;
  ci.rtol = ci.atol = o.correction_rtol;
  for (int t = 0; t < threads; ++t) {
    correctors_.push_back(plant_workers(problem, plant_set, ci));
    verifiers_.push_back(plant_workers(problem, plant_set, verify));
  }
}

CorrectionOutcome CorrectionStage::run(const std::vector<LmResult>& polished) {
  std::vector<Attempt> att = plan_attempts(polished, o_);
  LmOptions lo = o_.lm;
  lo.max_iterations = o_.correction_iterations;
  LmOptions polish = o_.lm;
  polish.max_iterations = 30;
  parallel_for(static_cast<long>(att.size()), threads_, [&](long i) {
    const int th = omp_get_thread_num();
    solve_attempt(att[i], correctors_[th], verifiers_[th], lo, polish, o_.ide.target);
  });
  CorrectionOutcome out;
  for (const Attempt& a : att) {
    out.evaluations += a.evals;
    out.best_f = std::min(out.best_f, a.f);
  }
  const int pick = pick_attempt(att, o_.ide.target);
  if (pick >= 0) {
    out.picked = true;
    out.params = att[pick].p;
    out.f = att[pick].f;
  }
  return out;
}

}  // namespace swingup
