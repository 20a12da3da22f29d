#include "swingup/optimisation/trajectory_optimizer.hpp"

#include <omp.h>

#include <cstdio>

#include "swingup/simulation/counter_rng.hpp"

namespace swingup {

const char* to_string(OptimizerMode m) { return m == OptimizerMode::Paper ? "paper" : "hybrid"; }

bool parse_optimizer_mode(const std::string& s, OptimizerMode& out) {
  if (s == "paper") out = OptimizerMode::Paper;
  else if (s == "hybrid") out = OptimizerMode::Hybrid;
  else return false;
  return true;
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

std::vector<PlantParams> robust_plant_set(const PlantParams& nominal, const OptimizerOptions& o) {
  std::vector<PlantParams> plants{nominal};
  const CounterRng rng{o.robust_seed, 0x524F42555354ULL};  // "ROBUST"
  for (int k = 0; k < o.robust_plants; ++k) {
    PlantParams p = nominal;
    for (int i = 0; i < 3; ++i) {
      p.m(i) *= 1.0 + o.robust_mass * rng.symmetric(k, i);
      p.J(i) *= 1.0 + o.robust_inertia * rng.symmetric(k, 16 + i);
    }
    plants.push_back(p);
  }
  return plants;
}

namespace {
// One predictor per plant of the set (the nominal alone when the set is empty).
std::vector<PassivePredictor> plant_workers(const SwingUpProblem& problem, const std::vector<PlantParams>& plants,
                                            const IntegratorOptions& integ) {
  std::vector<PassivePredictor> out;
  out.reserve(std::max<size_t>(plants.size(), 1));
  if (plants.empty()) out.emplace_back(problem, integ);
  for (const PlantParams& pl : plants) {
    SwingUpProblem pb = problem;
    pb.plant = pl;
    out.emplace_back(pb, integ);
  }
  return out;
}

// The 6 signed end-state residuals of every plant, stacked; false if one integration failed.
bool stacked_end_residual(std::vector<PassivePredictor>& plants, const TrajectoryParams& p, Eigen::VectorXd& r) {
  r.resize(6 * static_cast<int>(plants.size()));
  for (size_t k = 0; k < plants.size(); ++k) {
    const Prediction pr = plants[k].predict(p);
    if (!pr.ok()) return false;
    r.segment<6>(6 * static_cast<int>(k)) = end_state_residual(pr.x, plants[k].problem().q_target);
  }
  return r.allFinite();
}

// Mean L1 end error over the plants of a stacked residual: f as the IDE scores it.
double mean_l1(const Eigen::VectorXd& r) {
  return r.size() > 0 && r.allFinite() ? r.cwiseAbs().sum() / (r.size() / 6) : INFINITY;
}
}  // namespace

SwitchingObjective::SwitchingObjective(const SwingUpProblem& problem, const IntegratorOptions& integ,
                                       int n_gauss, int threads, const std::vector<PlantParams>& plants)
    : n_gauss_(n_gauss) {
  for (int t = 0; t < threads; ++t) workers_.push_back(plant_workers(problem, plants, integ));
}

double SwitchingObjective::operator()(const double* x, int thread) {
  const TrajectoryParams p = unpack(x, n_gauss_);
  double sum = 0;
  for (PassivePredictor& w : workers_[thread]) sum += evaluate_switching_cost(w, p).f;
  return sum / workers_[thread].size();
}

bool SwitchingObjective::residual(const double* x, int thread, Eigen::VectorXd& r) {
  return stacked_end_residual(workers_[thread], unpack(x, n_gauss_), r);
}

bool SwitchingObjective::shooting_start(const double* x, int M, int thread, Eigen::VectorXd& z) {
  PassivePredictor& w = workers_[thread][0];  // multiple shooting: the nominal plant only
  const TrajectoryParams p = unpack(x, n_gauss_);
  const int np = p.size();
  z.resize(np + 4 * (M - 1));
  for (int i = 0; i < np; ++i) z(i) = x[i];
  double y[4] = {w.problem().x0(1), w.problem().x0(2), w.problem().x0(4), w.problem().x0(5)}, y1[4];
  for (int k = 0; k + 1 < M; ++k) {
    if (w.segment(p, p.ts * k / M, y, p.ts * (k + 1) / M, y1) != 0) return false;
    for (int i = 0; i < 4; ++i) z(np + 4 * k + i) = y[i] = y1[i];
  }
  return true;
}

bool SwitchingObjective::shooting_residual(const Eigen::VectorXd& z, int M, int thread, Eigen::VectorXd& r) {
  PassivePredictor& w = workers_[thread][0];
  const TrajectoryParams p = unpack(z.data(), n_gauss_);
  const int np = p.size();
  r.resize(4 * (M - 1) + 6);
  double y0[4] = {w.problem().x0(1), w.problem().x0(2), w.problem().x0(4), w.problem().x0(5)}, y1[4];
  for (int k = 0; k < M; ++k) {
    const double* start = k == 0 ? y0 : z.data() + np + 4 * (k - 1);
    if (w.segment(p, p.ts * k / M, start, p.ts * (k + 1) / M, y1) != 0) return false;
    if (k + 1 < M) {
      for (int i = 0; i < 4; ++i) r(4 * k + i) = y1[i] - z(np + 4 * k + i);
    } else {
      r.tail<6>() = end_state_residual(w.full_state(p.ts, y1), w.problem().q_target);
    }
  }
  return true;
}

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
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// Seeds of restarts derived from the user's seed (splitmix64), so each restart is a
// fresh but reproducible search.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}
}  // namespace

OptimizationResult optimise_trajectory(const SwingUpProblem& problem, const IntegratorOptions& integ,
                                       const IntegratorOptions& verify, const OptimizerOptions& o,
                                       const OptimizerMonitor& monitor) {
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = std::max(1, o.ide.threads);
  const std::vector<PlantParams> plant_set =
      o.robust_plants > 0 ? robust_plant_set(problem.plant, o) : std::vector<PlantParams>{};  // empty: nominal
  SwitchingObjective obj(problem, integ, o.n_gauss, threads, plant_set);
  const Bounds b = make_bounds(problem, o);
  OptimizationResult res;
  std::vector<double> best_x;
  TerminalCorrection best_corr;  // stays empty unless the correction stage improves f
  double best_f = INFINITY;
  long gen_offset = 0;

  auto run_ide = [&](IdeOptions io, const char* stage) {
    IdeMonitor m;
    if (monitor)
      m = [&, stage](const IdeGeneration& g) {
        monitor({static_cast<int>(gen_offset + g.generation), std::min(g.best_f, best_f), res.evaluations + g.evaluations,
                 seconds_since(t0), stage});
      };
    IdeResult r = minimise_ide(obj, b, io, m);
    res.evaluations += r.evaluations;
    res.generations += r.generations;
    gen_offset += r.generations;
    for (size_t i = (res.history.empty() ? 0 : 1); i < r.history.size(); ++i)
      res.history.push_back(std::min(r.history[i], best_f));
    if (best_x.empty() || r.best_f < best_f) {  // even if every evaluation failed (f = inf)
      best_f = r.best_f;
      best_x = r.best_x;
      best_corr = TerminalCorrection{};  // an eq. (6) point: no correction of its own
    }
    return r;
  };

  // Terminal correction (beyond the paper) from the round's best LM end points, one
  // attempt per (candidate, envelope power), each scored at the verify tolerance. All
  // attempts run, and the choice depends on their results only, not on which thread
  // ran them: the same on any thread count. The stage's integrator is the working method at
  // correction_rtol: the forward-difference Jacobian needs more digits than the IDE.
  // A robust objective's plant set is corrected for as a whole (least squares).
  std::vector<std::vector<PassivePredictor>> correctors, verifier_sets;  // [thread][plant]
  auto correction_stage = [&](const std::vector<LmResult>& polished) {
    if (correctors.empty()) {
      IntegratorOptions ci = integ;
      ci.rtol = ci.atol = o.correction_rtol;
      for (int t = 0; t < threads; ++t) {
        correctors.push_back(plant_workers(problem, plant_set, ci));
        verifier_sets.push_back(plant_workers(problem, plant_set, verify));
      }
    }
    std::vector<int> order(polished.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    auto f_of = [&](const LmResult& p) { return mean_l1(p.r); };
    std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return f_of(polished[a]) < f_of(polished[c]); });
    struct Attempt { TrajectoryParams p; double f = INFINITY; long evals = 0; };
    std::vector<Attempt> att;
    for (int i = 0; i < static_cast<int>(order.size()) && i < o.correction_candidates; ++i) {
      if (!(f_of(polished[order[i]]) < INFINITY)) continue;
      for (int m : o.correction_powers) {
        Attempt a;
        a.p = unpack(polished[order[i]].x.data(), o.n_gauss);
        a.p.correction.terms = o.correction_terms;
        a.p.correction.power = m;
        att.push_back(a);
      }
    }
    LmOptions lo = o.lm;
    lo.max_iterations = o.correction_iterations;
    LmOptions polish = o.lm;
    polish.max_iterations = 30;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int i = 0; i < static_cast<int>(att.size()); ++i) {
      const int th = omp_get_thread_num();
      const LmResult lr = solve_terminal_correction(correctors[th], att[i].p, lo);
      att[i].evals = lr.evaluations;
      // Scored at the verify tolerance: where the end state is very sensitive (case 3)
      // a solution at correction_rtol can miss the target there; a short LM polish at
      // the verify tolerance then finishes it.
      Eigen::VectorXd rv;
      if (mean_l1(lr.r) < INFINITY && stacked_end_residual(verifier_sets[th], att[i].p, rv)) {
        TrajectoryParams q = att[i].p;
        att[i].evals += 1;
        att[i].f = mean_l1(rv);
        if (att[i].f >= o.ide.target) {
          const LmResult pv = solve_terminal_correction(verifier_sets[th], q, polish);
          att[i].evals += pv.evaluations;
          if (mean_l1(pv.r) < att[i].f) {
            att[i].f = mean_l1(pv.r);
            att[i].p = q;
          }
        }
      } else {
        att[i].f = INFINITY;
      }
    }
    double stage_best = INFINITY;
    int pick = -1;
    // Among the attempts that meet the target, the smallest correction (the gentlest
    // departure from eq. 6, hence the least torque); otherwise the smallest f.
    auto size_of = [](const TerminalCorrection& c) {
      double n = 0;
      for (int j = 0; j < c.terms; ++j) n += c.c[j] * c.c[j];
      return n;
    };
    for (int i = 0; i < static_cast<int>(att.size()); ++i) {
      res.evaluations += att[i].evals;
      const bool ok = att[i].f < o.ide.target;
      const bool pick_ok = pick >= 0 && att[pick].f < o.ide.target;
      if (pick < 0 || (ok && (!pick_ok || size_of(att[i].p.correction) < size_of(att[pick].p.correction))) ||
          (!ok && !pick_ok && att[i].f < att[pick].f))
        pick = i;
      stage_best = std::min(stage_best, att[i].f);
    }
    if (pick >= 0 && att[pick].f < best_f) {
      best_f = att[pick].f;
      best_x.assign(best_x.size(), 0.0);
      pack(att[pick].p, best_x.data());
      best_corr = att[pick].p.correction;
    }
    if (monitor) monitor({static_cast<int>(gen_offset), best_f, res.evaluations, seconds_since(t0), "correction"});
    return stage_best;
  };

  if (o.mode == OptimizerMode::Paper) {
    IdeResult r = run_ide(o.ide, "ide");
    res.log.push_back(fmt("ide: %g generations, best f %.6g", r.generations, r.best_f));
  } else {
    const Eigen::Map<const Eigen::VectorXd> lo(b.lo.data(), b.size()), hi(b.hi.data(), b.size());
    for (int restart = 0; restart <= o.restarts; ++restart) {
      IdeOptions io = o.ide;
      io.gmax = o.hybrid_generations;
      io.seed = restart == 0 ? o.ide.seed : derive_seed(o.ide.seed, restart);
      IdeResult r = run_ide(io, "ide");
      res.restarts_used = restart;
      // Distinct candidates: skip individuals within 1e-3 (scaled) of one already taken.
      std::vector<std::vector<double>> cand;
      for (size_t i = 0; i < r.population.size() && static_cast<int>(cand.size()) < o.polish_candidates; ++i) {
        bool distinct = true;
        for (const auto& c : cand) {
          double d = 0;
          for (int j = 0; j < b.size(); ++j) d = std::max(d, std::abs(c[j] - r.population[i][j]) / (b.hi[j] - b.lo[j]));
          distinct = distinct && d > 1e-3;
        }
        if (distinct) cand.push_back(r.population[i]);
      }
      std::vector<LmResult> polished(cand.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
      for (int i = 0; i < static_cast<int>(cand.size()); ++i) {
        const int th = omp_get_thread_num();
        const int M = o.shooting_segments;
        if (M <= 1) {
          ResidualFn fn = [&obj, th](const Eigen::VectorXd& x, Eigen::VectorXd& rr) { return obj.residual(x.data(), th, rr); };
          polished[i] = levenberg_marquardt(fn, Eigen::Map<const Eigen::VectorXd>(cand[i].data(), b.size()),
                                            obj.residual_size(), lo, hi, o.lm);
        } else {
          Eigen::VectorXd z;
          if (!obj.shooting_start(cand[i].data(), M, th, z)) continue;
          Eigen::VectorXd zlo = Eigen::VectorXd::Constant(z.size(), -1e4), zhi = -zlo;
          zlo.head(b.size()) = lo;
          zhi.head(b.size()) = hi;
          ResidualFn fn = [&obj, th, M](const Eigen::VectorXd& x, Eigen::VectorXd& rr) {
            return obj.shooting_residual(x, M, th, rr);
          };
          LmResult ms = levenberg_marquardt(fn, z, 4 * (M - 1) + 6, zlo, zhi, o.lm);
          // The answer is judged by single shooting: defects left over are not a trajectory.
          ms.x.conservativeResize(b.size());
          Eigen::VectorXd rr;
          if (!obj.residual(ms.x.data(), th, rr)) continue;
          ms.r = rr;
          polished[i] = ms;
        }
      }
      double round_best = INFINITY;
      for (const LmResult& p : polished) {
        res.evaluations += p.evaluations;
        // Mean L1 over the plants, as the IDE scores it.
        const double f = p.r.size() == obj.residual_size() ? mean_l1(p.r) : INFINITY;
        round_best = std::min(round_best, f);
        if (f < best_f) {
          best_f = f;
          best_x.assign(p.x.data(), p.x.data() + p.x.size());
          best_corr = TerminalCorrection{};
        }
      }
      res.history.push_back(best_f);
      res.log.push_back(fmt("restart %g: ide best f %.6g, after LM on the best candidates %.6g", restart, r.best_f, round_best));
      if (o.correction_terms > 0 && best_f >= o.ide.target) {
        const double fc = correction_stage(polished);
        res.history.push_back(best_f);
        res.log.push_back(fmt("restart %g: terminal correction, best f %.6g", restart, fc));
      }
      if (monitor) monitor({static_cast<int>(gen_offset), best_f, res.evaluations, seconds_since(t0), "lm"});
      if (best_f < o.ide.target || seconds_since(t0) > o.max_seconds) break;
    }
  }
  res.params = unpack(best_x.data(), o.n_gauss);
  res.params.correction = best_corr;
  PassivePredictor p(problem, integ), pv(problem, verify);
  res.cost = evaluate_switching_cost(p, res.params);
  res.verified = evaluate_switching_cost(pv, res.params);
  if (o.robust_plants > 0) {  // with the terminal correction, which the packed vector lacks
    std::vector<PassivePredictor> ws = plant_workers(problem, plant_set, integ);
    Eigen::VectorXd r;
    res.f_robust = stacked_end_residual(ws, res.params, r) ? mean_l1(r) : INFINITY;
  }
  res.ts_in_interval = res.params.ts >= problem.ts_min && res.params.ts <= problem.ts_max;
  res.success = res.verified.f < o.ide.target && res.ts_in_interval;
  res.seconds = seconds_since(t0);
  return res;
}

}  // namespace swingup
