// Peers: pagmo2's de, sade and de1220 on swingup's objective (f of eq. 11), against
// swingup's paper and hybrid modes, with the same evaluation budget and seeds.
// Prints one JSON line per run: algorithm, seed, best f at the budget, evaluations to
// the first f < 1 and f < 0.001 (null if never), seconds.
//   swingup_pagmo_peers CONFIG [--seeds N] [--budget EVALS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "swingup/io/config.hpp"
#include "swingup/optimisation/objective.hpp"

using namespace swingup;

namespace {
// pagmo's user-defined problem: copies are made by pagmo, so each holds its own
// integrator workspace (one PassivePredictor).
struct SwingUpUdp {
  const Config* cfg = nullptr;
  std::shared_ptr<SwitchingObjective> obj;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {(*obj)(x.data(), 0)}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const Bounds b = make_bounds(cfg->problem, cfg->optimizer);
    return {b.lo, b.hi};
  }
};

struct Trace {
  double best = std::numeric_limits<double>::infinity();
  long to1 = -1, to_target = -1;
  void see(double f, long evals) {
    best = std::min(best, f);
    if (to1 < 0 && best < 1.0) to1 = evals;
    if (to_target < 0 && best < 1e-3) to_target = evals;
  }
};

nlohmann::json line(const std::string& algo, unsigned seed, const Trace& t, long evals, double seconds) {
  auto opt = [](long v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
  return {{"algorithm", algo}, {"seed", seed}, {"best_f", t.best}, {"evaluations", evals},
          {"evaluations_to_f_below_1", opt(t.to1)}, {"evaluations_to_f_below_0.001", opt(t.to_target)},
          {"seconds", seconds}};
}

template <class Algo>
nlohmann::json run_pagmo(const std::string& name, Algo algo, const Config& cfg, unsigned seed, long budget) {
  const auto t0 = std::chrono::steady_clock::now();
  SwingUpUdp udp{&cfg, std::make_shared<SwitchingObjective>(cfg.problem, cfg.integrator, 2, 1)};
  pagmo::population pop{pagmo::problem{udp}, 50u, seed};
  Trace t;
  t.see(pop.champion_f()[0], static_cast<long>(pop.get_problem().get_fevals()));
  while (static_cast<long>(pop.get_problem().get_fevals()) + 50 <= budget) {
    pop = algo.evolve(pop);  // one generation per call (gen = 1; sade/de1220 keep memory)
    t.see(pop.champion_f()[0], static_cast<long>(pop.get_problem().get_fevals()));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return line(name, seed, t, static_cast<long>(pop.get_problem().get_fevals()), s);
}

nlohmann::json run_swingup(OptimizerMode mode, const Config& cfg, unsigned seed, long budget) {
  OptimizerOptions o = cfg.optimizer;
  o.mode = mode;
  o.ide.seed = seed;
  o.ide.threads = 1;
  o.ide.gmax = static_cast<int>((budget - o.ide.np) / (o.ide.np - 5));  // 45 evaluations per generation
  // Hybrid: two rounds, each giving about half its share to the IDE and the rest to LM.
  o.restarts = 1;
  o.hybrid_generations = std::max(10, static_cast<int>((budget / 2 - o.ide.np) / (o.ide.np - 5) / 2));
  const OptimizationResult r = optimise_trajectory(cfg.problem, cfg.integrator, cfg.verify_integrator, o);
  Trace t;
  if (mode == OptimizerMode::Paper)  // history: one entry per generation
    for (size_t g = 0; g < r.history.size(); ++g) t.see(r.history[g], 50 + 45 * static_cast<long>(g));
  else
    t.see(r.cost.f, r.evaluations);
  return line(std::string("swingup-") + to_string(mode), seed, t, r.evaluations, r.seconds);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: swingup_pagmo_peers CONFIG [--seeds N] [--budget EVALS]\n");
    return 2;
  }
  const Config cfg = load_config(argv[1]);
  unsigned seeds = 3;
  long budget = 22550;  // the paper mode's: 50 + 500 x 45
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seeds") seeds = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (a == "--budget") budget = std::atol(argv[i + 1]);
  }
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    std::puts(run_swingup(OptimizerMode::Paper, cfg, seed, budget).dump().c_str());
    std::puts(run_swingup(OptimizerMode::Hybrid, cfg, seed, budget).dump().c_str());
    std::puts(run_pagmo("pagmo-de", pagmo::de(1u, 0.8, 0.9, 2u, 0.0, 0.0, seed), cfg, seed, budget).dump().c_str());
    std::puts(run_pagmo("pagmo-sade", pagmo::sade(1u, 2u, 1u, 0.0, 0.0, true, seed), cfg, seed, budget).dump().c_str());
    std::puts(run_pagmo("pagmo-de1220", pagmo::de1220(1u, pagmo::de1220_statics<void>::allowed_variants, 1u, 0.0, 0.0, true, seed),
                        cfg, seed, budget).dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}
