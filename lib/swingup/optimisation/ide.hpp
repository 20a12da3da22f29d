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

namespace swingup {

enum class Mutation { Rand1, Best1, CurrentToBest1 };  ///< all with binomial crossover
const char* to_string(Mutation m);
bool parse_mutation(const std::string& s, Mutation& out);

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

/// Objective: double obj(const double* x, int thread) — thread in [0, threads) indexes
/// a per-thread workspace. It must be a pure function of x.
template <class Objective>
IdeResult minimise_ide(Objective& obj, const Bounds& b, const IdeOptions& o, const IdeMonitor& monitor = {}) {
  const int D = b.size(), NP = o.np;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto pick = [&](int n) { return std::min(n - 1, static_cast<int>(U(rng) * n)); };
  auto uniform_in_bounds = [&](std::vector<double>& x) {
    for (int j = 0; j < D; ++j) x[j] = b.lo[j] + U(rng) * (b.hi[j] - b.lo[j]);
  };
  std::vector<std::vector<double>> X(NP, std::vector<double>(D)), V = X;
  std::vector<double> fX(NP), fV(NP);
  std::vector<char> evaluate(NP, 1);
  for (auto& x : X) uniform_in_bounds(x);

  auto evaluate_batch = [&](const std::vector<std::vector<double>>& P, std::vector<double>& fP) {
    long n = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(o.threads) reduction(+ : n)
    for (int i = 0; i < NP; ++i) {
      if (!evaluate[i]) continue;
      const double f = obj(P[i].data(), omp_get_thread_num());
      fP[i] = std::isnan(f) ? std::numeric_limits<double>::infinity() : f;
      ++n;
    }
    return n;
  };

  IdeResult r;
  r.evaluations = evaluate_batch(X, fX);
  auto best_index = [&] { return static_cast<int>(std::min_element(fX.begin(), fX.end()) - fX.begin()); };
  r.history.push_back(fX[best_index()]);
  const int n_elite = std::max(1, static_cast<int>(std::ceil(o.elite_fraction * NP)));
  std::vector<int> order(NP);
  int g = 0;
  while (g < o.gmax && !(fX[best_index()] < o.target)) {
    ++g;
    const double Fg = ide_mutation_factor(o.F0, static_cast<double>(g) / o.gmax);  // eq. (13)
    const double CRg = ide_crossover_rate(o.cr0, U(rng));                           // eq. (14)
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return fX[a] < fX[c]; });
    const int best = order[0];
    std::fill(evaluate.begin(), evaluate.end(), 1);
    for (int e = 0; e < n_elite; ++e) evaluate[order[e]] = 0;  // elites pass unchanged
    for (int i = 0; i < NP; ++i) {
      if (!evaluate[i]) continue;
      int r1, r2, r3;
      do r1 = pick(NP); while (r1 == i);
      do r2 = pick(NP); while (r2 == i || r2 == r1);
      do r3 = pick(NP); while (r3 == i || r3 == r1 || r3 == r2);
      const int jrand = pick(D);
      for (int j = 0; j < D; ++j) {
        double base, v;
        switch (o.mutation) {
          case Mutation::Rand1: base = X[r1][j]; v = base + Fg * (X[r2][j] - X[r3][j]); break;
          case Mutation::Best1: base = X[best][j]; v = base + Fg * (X[r1][j] - X[r2][j]); break;
          default:
            base = X[i][j];
            v = base + Fg * (X[best][j] - X[i][j]) + Fg * (X[r1][j] - X[r2][j]);
            break;
        }
        // Bounds: bounce back to a random point between the base and the violated bound.
        if (v < b.lo[j]) v = b.lo[j] + U(rng) * (base - b.lo[j]);
        if (v > b.hi[j]) v = b.hi[j] - U(rng) * (b.hi[j] - base);
        V[i][j] = (U(rng) < CRg || j == jrand) ? v : X[i][j];  // binomial crossover
      }
    }
    if (o.reset_period > 0 && g % o.reset_period == 0) {  // Algorithm 1, lines 6-7
      std::vector<int> non_elite(order.begin() + n_elite, order.end());
      std::sort(non_elite.begin(), non_elite.end());
      std::shuffle(non_elite.begin(), non_elite.end(), rng);
      const int n_reset = static_cast<int>(std::lround(o.reset_fraction * non_elite.size()));
      for (int k = 0; k < n_reset; ++k) uniform_in_bounds(V[non_elite[k]]);
    }
    r.evaluations += evaluate_batch(V, fV);
    for (int i = 0; i < NP; ++i)  // greedy selection, lines 9-17
      if (evaluate[i] && fV[i] < fX[i]) {
        X[i].swap(V[i]);
        fX[i] = fV[i];
      }
    r.history.push_back(fX[best_index()]);
    if (monitor) monitor({g, r.history.back(), r.evaluations, X, fX});
  }
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int c) { return fX[a] < fX[c]; });
  for (int i : order) {
    r.population.push_back(X[i]);
    r.population_f.push_back(fX[i]);
  }
  r.best_x = r.population.front();
  r.best_f = r.population_f.front();
  r.generations = g;
  r.reached_target = r.best_f < o.target;
  return r;
}

}  // namespace swingup
