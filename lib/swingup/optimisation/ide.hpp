#pragma once
// The paper's improved differential evolution (IDE, Algorithm 1) as a generic
// box-constrained minimiser:
//   - elite retention: the best elite_fraction of the population passes unchanged;
//   - F_g of eq. (13) on the progress eta_g = g / Gmax, CR_g of eq. (14);
//   - every reset_period generations, a random reset of reset_fraction of the
//     non-elite trial vectors within the bounds;
//   - stop when the best f < target.
// Reproducible: every random draw happens on the calling thread, in a fixed order;
// only objective evaluations run in parallel (OpenMP), so 1 and N threads give
// bit-identical runs.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "swingup/numerics/parallel.hpp"
#include "swingup/enum_names.hpp"

namespace swingup {

enum class Mutation { Rand1, Best1, CurrentToBest1 };  ///< all with binomial crossover
inline constexpr Named<Mutation> kMutationNames[] = {
    {Mutation::Rand1, "rand1"}, {Mutation::Best1, "best1"}, {Mutation::CurrentToBest1, "current-to-best1"}};
inline const char* to_string(Mutation m) { return name_of(kMutationNames, m); }

struct Bounds {
  std::vector<double> lo, hi;
  int size() const { return static_cast<int>(lo.size()); }
};

struct IdeOptions {
  int np = 50;                  ///< population size N_p
  int gmax = 500;               ///< generations G_max
  double F0 = 0.5;              ///< eq. (13)
  double cr0 = 0.75;            ///< eq. (14)
  double elite_fraction = 0.1;  ///< best 10 % pass unchanged
  int reset_period = 100;       ///< Algorithm 1, line 6
  double reset_fraction = 0.2;  ///< part of the non-elite trial vectors reset (not printed: chosen)
  double target = 1e-3;         ///< stop at best f < target
  Mutation mutation = Mutation::Rand1;
  std::uint64_t seed = 1;
  int threads = 1;
  /// Throws InvalidOption naming the field, its value and range (optimizer_options.cpp).
  void validate() const;
};

/// F_g of eq. (13) for progress eta = g / Gmax.
inline double ide_mutation_factor(double F0, double eta) {
  return eta < 0.3 ? 1.2 * F0 : (eta < 0.7 ? 0.9 * F0 : 0.7 * F0);
}
/// CR_g of eq. (14) for a uniform draw u in [0, 1).
inline double ide_crossover_rate(double cr0, double u) { return std::min(0.95, cr0 + 0.05 * u); }

struct IdeResult {
  std::vector<double> best_x;
  double best_f = std::numeric_limits<double>::infinity();
  int generations = 0;
  long evaluations = 0;
  std::vector<double> history;  ///< best f after each generation (index 0: initial population)
  std::vector<std::vector<double>> population;  ///< final population, sorted best first
  std::vector<double> population_f;
  bool reached_target = false;
};

/// Called after each generation on the calling thread (progress display, tests).
struct IdeGeneration {
  int generation;
  double best_f;
  long evaluations;
  const std::vector<std::vector<double>>& population;
  const std::vector<double>& f;
};
using IdeMonitor = std::function<void(const IdeGeneration&)>;

namespace detail {
// One run of Algorithm 1: the population X with its f, the trial vectors V, and the one
// random stream every draw comes from, drawn on the calling thread in a fixed order.
template <class Objective>
class IdeRun {
 public:
  IdeRun(Objective& obj, const Bounds& b, const IdeOptions& o)
      : obj_(obj), b_(b), o_(o), D_(b.size()), NP_(o.np), rng_(o.seed),
        X_(NP_, std::vector<double>(D_)), V_(X_), fX_(NP_), fV_(NP_), evaluate_(NP_, 1), order_(NP_) {
    for (auto& x : X_) uniform_in_bounds(x);
  }

  IdeResult minimise(const IdeMonitor& monitor) {
    IdeResult r;
    r.evaluations = evaluate_batch(X_, fX_);
    r.history.push_back(fX_[best_index()]);
    const int n_elite = std::max(1, static_cast<int>(std::ceil(o_.elite_fraction * NP_)));
    int g = 0;
    while (g < o_.gmax && !(fX_[best_index()] < o_.target)) {
      ++g;
      r.evaluations += generation(g, n_elite);
      r.history.push_back(fX_[best_index()]);
      if (monitor) monitor({g, r.history.back(), r.evaluations, X_, fX_});
    }
    sort_order();
    for (int i : order_) {
      r.population.push_back(X_[i]);
      r.population_f.push_back(fX_[i]);
    }
    r.best_x = r.population.front();
    r.best_f = r.population_f.front();
    r.generations = g;
    r.reached_target = r.best_f < o_.target;
    return r;
  }

 private:
  int pick(int n) { return std::min(n - 1, static_cast<int>(U_(rng_) * n)); }
  void uniform_in_bounds(std::vector<double>& x) {
    for (int j = 0; j < D_; ++j) x[j] = b_.lo[j] + U_(rng_) * (b_.hi[j] - b_.lo[j]);
  }
  int best_index() const { return static_cast<int>(std::min_element(fX_.begin(), fX_.end()) - fX_.begin()); }
  void sort_order() {  // best first, ties by index
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int c) { return fX_[a] < fX_[c]; });
  }

  // The only parallel part: f of the marked members of P (NaN counts as +inf).
  long evaluate_batch(const std::vector<std::vector<double>>& P, std::vector<double>& fP) {
    const long n = std::count(evaluate_.begin(), evaluate_.end(), 1);
    parallel_for(NP_, o_.threads, [&](long i) {  // an objective's exception is rethrown here, not std::terminate
      if (!evaluate_[i]) return;
      const double f = obj_(P[i].data(), omp_get_thread_num());
      fP[i] = std::isnan(f) ? std::numeric_limits<double>::infinity() : f;
    });
    return n;
  }

  // Generation g: mutation and crossover of the non-elites, the periodic reset, the
  // evaluation and the greedy selection. Returns the evaluations.
  long generation(int g, int n_elite) {
    const double Fg = ide_mutation_factor(o_.F0, static_cast<double>(g) / o_.gmax);  // eq. (13)
    const double CRg = ide_crossover_rate(o_.cr0, U_(rng_));                          // eq. (14)
    sort_order();
    const int best = order_[0];
    std::fill(evaluate_.begin(), evaluate_.end(), 1);
    for (int e = 0; e < n_elite; ++e) evaluate_[order_[e]] = 0;  // elites pass unchanged
    for (int i = 0; i < NP_; ++i)
      if (evaluate_[i]) trial_vector(i, best, Fg, CRg);
    if (o_.reset_period > 0 && g % o_.reset_period == 0) reset_non_elite(n_elite);  // Algorithm 1, lines 6-7
    const long n = evaluate_batch(V_, fV_);
    for (int i = 0; i < NP_; ++i)  // greedy selection, lines 9-17
      if (evaluate_[i] && fV_[i] < fX_[i]) {
        X_[i].swap(V_[i]);
        fX_[i] = fV_[i];
      }
    return n;
  }

  // V_i from the mutation scheme and binomial crossover with X_i.
  void trial_vector(int i, int best, double Fg, double CRg) {
    int r1, r2, r3;
    do r1 = pick(NP_); while (r1 == i);
    do r2 = pick(NP_); while (r2 == i || r2 == r1);
    do r3 = pick(NP_); while (r3 == i || r3 == r1 || r3 == r2);
    const int jrand = pick(D_);
    const auto& X = X_;
    for (int j = 0; j < D_; ++j) {
      double base, v;
      switch (o_.mutation) {
        case Mutation::Rand1: base = X[r1][j]; v = base + Fg * (X[r2][j] - X[r3][j]); break;
        case Mutation::Best1: base = X[best][j]; v = base + Fg * (X[r1][j] - X[r2][j]); break;
        default:
          base = X[i][j];
          v = base + Fg * (X[best][j] - X[i][j]) + Fg * (X[r1][j] - X[r2][j]);
          break;
      }
      // Bounds: bounce back to a random point between the base and the violated bound.
      if (v < b_.lo[j]) v = b_.lo[j] + U_(rng_) * (base - b_.lo[j]);
      if (v > b_.hi[j]) v = b_.hi[j] - U_(rng_) * (b_.hi[j] - base);
      V_[i][j] = (U_(rng_) < CRg || j == jrand) ? v : X[i][j];  // binomial crossover
    }
  }

  // A random reset_fraction of the non-elite trial vectors, redrawn in the bounds.
  void reset_non_elite(int n_elite) {
    std::vector<int> non_elite(order_.begin() + n_elite, order_.end());
    std::sort(non_elite.begin(), non_elite.end());
    std::shuffle(non_elite.begin(), non_elite.end(), rng_);
    const int n_reset = static_cast<int>(std::lround(o_.reset_fraction * non_elite.size()));
    for (int k = 0; k < n_reset; ++k) uniform_in_bounds(V_[non_elite[k]]);
  }

  Objective& obj_;
  const Bounds& b_;
  const IdeOptions& o_;
  const int D_, NP_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> U_{0.0, 1.0};
  std::vector<std::vector<double>> X_, V_;
  std::vector<double> fX_, fV_;
  std::vector<char> evaluate_;
  std::vector<int> order_;
};
}  // namespace detail

/// Objective: double obj(const double* x, int thread) — thread in [0, threads) indexes
/// a per-thread workspace. It must be a pure function of x.
template <class Objective>
IdeResult minimise_ide(Objective& obj, const Bounds& b, const IdeOptions& o, const IdeMonitor& monitor = {}) {
  return detail::IdeRun<Objective>(obj, b, o).minimise(monitor);
}

}  // namespace swingup
