// The paper's IDE (Algorithm 1) on standard test functions, and its invariants.
#include <catch2/catch.hpp>

#include <cmath>

#include "swingup/io/config.hpp"
#include "swingup/optimisation/ide.hpp"
#include "swingup/optimisation/objective.hpp"

using namespace swingup;

namespace {
constexpr double kPi = 3.14159265358979323846;
struct Fn {
  double (*f)(const double*, int);
  int D;
  double operator()(const double* x, int) const { return f(x, D); }
};
double sphere(const double* x, int D) {
  double s = 0;
  for (int i = 0; i < D; ++i) s += x[i] * x[i];
  return s;
}
double rosenbrock(const double* x, int D) {
  double s = 0;
  for (int i = 0; i + 1 < D; ++i) s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return s;
}
double rastrigin(const double* x, int D) {
  double s = 10.0 * D;
  for (int i = 0; i < D; ++i) s += x[i] * x[i] - 10 * std::cos(2 * kPi * x[i]);
  return s;
}
Bounds box(int D, double lo, double hi) { return {std::vector<double>(D, lo), std::vector<double>(D, hi)}; }
}  // namespace

TEST_CASE("IDE minimises the 8-D sphere to 1e-8 within 500 generations", "[ide]") {
  Fn fn{sphere, 8};
  IdeOptions o;
  o.target = 1e-8;
  const IdeResult r = minimise_ide(fn, box(8, -5, 5), o);
  CHECK(r.reached_target);
  CHECK(r.generations <= 500);
}

TEST_CASE("IDE finds the 8-D Rosenbrock valley's minimum to 1e-4 within 5000 generations", "[ide]") {
  Fn fn{rosenbrock, 8};
  IdeOptions o;
  o.gmax = 5000;
  o.target = 1e-4;
  const IdeResult r = minimise_ide(fn, box(8, -2, 2), o);
  CHECK(r.reached_target);
  for (double xi : r.best_x) CHECK(xi == Approx(1.0).margin(0.05));
}

TEST_CASE("IDE finds the global basin of the 8-D Rastrigin function", "[ide]") {
  // Every non-global local minimum has f >= ~0.99 (one coordinate at +-1).
  Fn fn{rastrigin, 8};
  IdeOptions o;
  o.gmax = 2000;
  o.target = 1e-6;
  o.cr0 = 0.1;  // a separable function: low crossover (the eq. 14 cap still applies)
  const IdeResult r = minimise_ide(fn, box(8, -5.12, 5.12), o);
  CHECK(r.best_f < 0.5);
  for (double xi : r.best_x) CHECK(std::abs(xi) < 0.1);
}

TEST_CASE("IDE's best f never worsens across generations", "[ide]") {
  Fn fn{rastrigin, 8};
  IdeOptions o;
  o.gmax = 300;
  o.target = 0;
  const IdeResult r = minimise_ide(fn, box(8, -5.12, 5.12), o);
  REQUIRE(r.history.size() == 301);
  for (size_t i = 1; i < r.history.size(); ++i) CHECK(r.history[i] <= r.history[i - 1]);
  CHECK(r.history.back() < r.history.front());
}

TEST_CASE("F_g and CR_g follow eq. 13 and eq. 14", "[ide]") {
  CHECK(ide_mutation_factor(0.5, 0.0) == Approx(0.6));
  CHECK(ide_mutation_factor(0.5, 0.29) == Approx(0.6));
  CHECK(ide_mutation_factor(0.5, 0.3) == Approx(0.45));
  CHECK(ide_mutation_factor(0.5, 0.69) == Approx(0.45));
  CHECK(ide_mutation_factor(0.5, 0.7) == Approx(0.35));
  CHECK(ide_mutation_factor(0.5, 1.0) == Approx(0.35));
  CHECK(ide_crossover_rate(0.75, 0.0) == Approx(0.75));
  CHECK(ide_crossover_rate(0.75, 0.999) == Approx(0.79995));
  CHECK(ide_crossover_rate(0.93, 0.9) == Approx(0.95));  // capped
}

TEST_CASE("Elites survive the periodic reset", "[ide]") {
  Fn fn{rastrigin, 8};
  IdeOptions o;
  o.gmax = 150;
  o.target = 0;
  o.reset_period = 100;
  o.reset_fraction = 1.0;  // reset every non-elite trial vector
  const int n_elite = 5;   // 10 % of 50
  std::vector<std::vector<double>> elites_before;
  bool checked = false;
  IdeMonitor m = [&](const IdeGeneration& g) {
    std::vector<int> order(g.f.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return g.f[a] < g.f[b]; });
    if (g.generation == 99) {
      for (int e = 0; e < n_elite; ++e) elites_before.push_back(g.population[order[e]]);
    } else if (g.generation == 100) {
      for (const auto& e : elites_before)
        CHECK(std::find(g.population.begin(), g.population.end(), e) != g.population.end());
      checked = true;
    }
  };
  minimise_ide(fn, box(8, -5.12, 5.12), o, m);
  CHECK(checked);
  CHECK(elites_before.size() == n_elite);
}

TEST_CASE("IDE on the case-2 objective is bit-identical on 1 and 2 threads", "[ide][threads]") {
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  OptimizerOptions oo;
  const Bounds b = make_bounds(cfg.problem, oo);
  IdeOptions o;
  o.np = 20;
  o.gmax = 8;
  o.target = 0;
  o.seed = 7;
  o.threads = 1;
  SwitchingObjective one(cfg.problem, cfg.integrator, 2, 1);
  const IdeResult r1 = minimise_ide(one, b, o);
  o.threads = 2;
  SwitchingObjective two(cfg.problem, cfg.integrator, 2, 2);
  const IdeResult r2 = minimise_ide(two, b, o);
  CHECK(r1.history == r2.history);
  CHECK(r1.best_x == r2.best_x);
  CHECK(r1.population == r2.population);
  CHECK(r1.evaluations == r2.evaluations);
}
