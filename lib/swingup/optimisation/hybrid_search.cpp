#include "swingup/optimisation/hybrid_search.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "swingup/optimisation/objective.hpp"
#include "swingup/optimisation/terminal_correction.hpp"
#include "swingup/numerics/parallel.hpp"

namespace swingup {

namespace {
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

// Up to n individuals of a population sorted best first, skipping any within 1e-3
// (relative to the box) of one already taken: LM from near-copies finds the same point.
std::vector<std::vector<double>> distinct_candidates(const std::vector<std::vector<double>>& population,
                                                     const Bounds& b, int n) {
  std::vector<std::vector<double>> cand;
  for (size_t i = 0; i < population.size() && static_cast<int>(cand.size()) < n; ++i) {
    bool distinct = true;
    for (const auto& c : cand) {
      double d = 0;
      for (int j = 0; j < b.size(); ++j) d = std::max(d, std::abs(c[j] - population[i][j]) / (b.hi[j] - b.lo[j]));
      distinct = distinct && d > 1e-3;
    }
    if (distinct) cand.push_back(population[i]);
  }
  return cand;
}

// One search: the objective, the best point so far, and the result's counters. Each
// stage (an IDE round, LM polishing, the correction) updates the best point when it
// improves on it.
class Search {
 public:
  Search(const SearchSetup& s, OptimizationResult& res)
      : s_(s), res_(res), obj_(s.problem, s.integ, s.o.n_gauss, s.threads, s.plant_set), b_(make_bounds(s.problem, s.o)) {}

  const SearchBest& best() const { return best_; }
  IdeResult ide_round(const IdeOptions& io);
  /// LM from the round's distinct best individuals, one solve per thread at a time.
  std::vector<LmResult> polish(const IdeResult& r);
  /// Counts the polished end points into the result; returns their best f.
  double take_polished(const std::vector<LmResult>& polished);
  /// The terminal-correction stage on the polished end points; returns its best f.
  double correct(const std::vector<LmResult>& polished);
  void report(const char* stage) const {
    if (s_.monitor) s_.monitor({res_.generations, best_.f, res_.evaluations, s_.seconds(), stage});
  }

 private:
  LmResult polish_one(const std::vector<double>& x0, int thread);

  const SearchSetup& s_;
  OptimizationResult& res_;
  SwitchingObjective obj_;
  const Bounds b_;
  SearchBest best_;
  std::unique_ptr<CorrectionStage> correction_;  // built at its first use
};

IdeResult Search::ide_round(const IdeOptions& io) {
  IdeMonitor m;
  if (s_.monitor)
    m = [this](const IdeGeneration& g) {
      s_.monitor({res_.generations + g.generation, std::min(g.best_f, best_.f), res_.evaluations + g.evaluations,
                  s_.seconds(), "ide"});
    };
  IdeResult r = minimise_ide(obj_, b_, io, m);
  res_.evaluations += r.evaluations;
  res_.generations += r.generations;
  for (size_t i = (res_.history.empty() ? 0 : 1); i < r.history.size(); ++i)
    res_.history.push_back(std::min(r.history[i], best_.f));
  if (best_.x.empty() || r.best_f < best_.f) {  // even if every evaluation failed (f = inf)
    best_.f = r.best_f;
    best_.x = r.best_x;
    best_.correction = TerminalCorrection{};  // an eq. (6) point: no correction of its own
  }
  return r;
}

std::vector<LmResult> Search::polish(const IdeResult& r) {
  const std::vector<std::vector<double>> cand = distinct_candidates(r.population, b_, s_.o.polish_candidates);
  std::vector<LmResult> polished(cand.size());
  parallel_for(static_cast<long>(cand.size()), s_.threads,
               [&](long i) { polished[i] = polish_one(cand[i], omp_get_thread_num()); });
  return polished;
}

// Single shooting on the end-state residuals, or multiple shooting (shooting_segments > 1,
// nominal plant); an empty result where the start or the answer cannot be integrated.
LmResult Search::polish_one(const std::vector<double>& x0, int th) {
  const Eigen::Map<const Eigen::VectorXd> lo(b_.lo.data(), b_.size()), hi(b_.hi.data(), b_.size());
  const int M = s_.o.shooting_segments;
  if (M <= 1) {
    ResidualFn fn = [this, th](const Eigen::VectorXd& x, Eigen::VectorXd& rr) { return obj_.residual(x.data(), th, rr); };
    return levenberg_marquardt(fn, Eigen::Map<const Eigen::VectorXd>(x0.data(), b_.size()), obj_.residual_size(), lo,
                               hi, s_.o.lm);
  }
  Eigen::VectorXd z;
  if (!obj_.shooting_start(x0.data(), M, th, z)) return {};
  Eigen::VectorXd zlo = Eigen::VectorXd::Constant(z.size(), -1e4), zhi = -zlo;
  zlo.head(b_.size()) = lo;
  zhi.head(b_.size()) = hi;
  ResidualFn fn = [this, th, M](const Eigen::VectorXd& x, Eigen::VectorXd& rr) {
    return obj_.shooting_residual(x, M, th, rr);
  };
  LmResult ms = levenberg_marquardt(fn, z, 4 * (M - 1) + 6, zlo, zhi, s_.o.lm);
  // The answer is judged by single shooting: defects left over are not a trajectory.
  ms.x.conservativeResize(b_.size());
  Eigen::VectorXd rr;
  if (!obj_.residual(ms.x.data(), th, rr)) return {};
  ms.r = rr;
  return ms;
}

double Search::take_polished(const std::vector<LmResult>& polished) {
  double round_best = INFINITY;
  for (const LmResult& p : polished) {
    res_.evaluations += p.evaluations;
    // Mean L1 over the plants, as the IDE scores it (eq. 11).
    const double f = p.r.size() == obj_.residual_size() ? mean_l1(p.r) : INFINITY;
    round_best = std::min(round_best, f);
    if (f < best_.f) {
      best_.f = f;
      best_.x.assign(p.x.data(), p.x.data() + p.x.size());
      best_.correction = TerminalCorrection{};
    }
  }
  return round_best;
}

double Search::correct(const std::vector<LmResult>& polished) {
  if (!correction_)
    correction_ = std::make_unique<CorrectionStage>(s_.problem, s_.plant_set, s_.integ, s_.verify, s_.o, s_.threads);
  const CorrectionOutcome c = correction_->run(polished);
  res_.evaluations += c.evaluations;
  if (c.picked && c.f < best_.f) {
    best_.f = c.f;
    best_.x.assign(best_.x.size(), 0.0);
    pack(c.params, best_.x.data());
    best_.correction = c.params.correction;
  }
  report("correction");
  return c.best_f;
}
}  // namespace

SearchBest paper_search(const SearchSetup& s, OptimizationResult& res) {
  Search search(s, res);
  const IdeResult r = search.ide_round(s.o.ide);
  res.log.push_back(fmt("ide: %g generations, best f %.6g", r.generations, r.best_f));
  return search.best();
}

SearchBest hybrid_search(const SearchSetup& s, OptimizationResult& res) {
  const OptimizerOptions& o = s.o;
  Search search(s, res);
  for (int restart = 0; restart <= o.restarts; ++restart) {
    IdeOptions io = o.ide;
    io.gmax = o.hybrid_generations;
    io.seed = restart == 0 ? o.ide.seed : derive_seed(o.ide.seed, restart);
    const IdeResult r = search.ide_round(io);
    res.restarts_used = restart;
    const std::vector<LmResult> polished = search.polish(r);
    const double round_best = search.take_polished(polished);
    res.history.push_back(search.best().f);
    res.log.push_back(fmt("restart %g: ide best f %.6g, after LM on the best candidates %.6g", restart, r.best_f, round_best));
    if (o.correction_terms > 0 && search.best().f >= o.ide.target) {
      const double fc = search.correct(polished);
      res.history.push_back(search.best().f);
      res.log.push_back(fmt("restart %g: terminal correction, best f %.6g", restart, fc));
    }
    search.report("lm");
    if (search.best().f < o.ide.target || s.seconds() > o.max_seconds) break;
  }
  return search.best();
}

}  // namespace swingup
