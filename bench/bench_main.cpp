// Micro-benchmarks. Speed is recorded here (Google Benchmark JSON via
// scripts/bench.sh), never asserted in tests.
#include <benchmark/benchmark.h>

#include <random>

#include "swingup/config.hpp"
#include "swingup/model.hpp"
#include "swingup/switching_cost.hpp"

using namespace swingup;

namespace {
std::vector<Vec6> random_states(int n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> q(-7, 7), dq(-5, 5);
  std::vector<Vec6> xs(n);
  for (auto& x : xs) x << q(rng), q(rng), q(rng), dq(rng), dq(rng), dq(rng);
  return xs;
}
const Config& case2() {
  static const Config c = load_config(SWINGUP_SOURCE_DIR "/configs/case2.toml");
  return c;
}
}  // namespace

static void BM_Dynamics_MassMatrixAndBias(benchmark::State& st) {
  const PlantCoefficients c = coefficients(PlantParams{});
  const auto xs = random_states(1024);
  size_t i = 0;
  for (auto _ : st) {
    const Vec6& x = xs[i++ & 1023];
    Mat3 M = mass_matrix(c, x.head<3>());
    Vec3 H = bias(c, x.head<3>(), x.tail<3>());
    benchmark::DoNotOptimize(M);
    benchmark::DoNotOptimize(H);
  }
}
BENCHMARK(BM_Dynamics_MassMatrixAndBias);

static void BM_Dynamics_DriftAndInput(benchmark::State& st) {
  const PlantCoefficients c = coefficients(PlantParams{});
  const auto xs = random_states(1024);
  size_t i = 0;
  for (auto _ : st) {
    const Vec6& x = xs[i++ & 1023];
    DriftAndInput fb = drift_and_input(c, x.head<3>(), x.tail<3>());
    benchmark::DoNotOptimize(fb);
  }
}
BENCHMARK(BM_Dynamics_DriftAndInput);

static void BM_Dynamics_PassiveAccelerations(benchmark::State& st) {
  const PlantCoefficients c = coefficients(PlantParams{});
  const auto xs = random_states(1024);
  size_t i = 0;
  for (auto _ : st) {
    const Vec6& x = xs[i++ & 1023];
    auto a = passive_accelerations(c, x.head<3>(), x.tail<3>(), 1.0);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_Dynamics_PassiveAccelerations);

// The paper's printed vector (32): the passive links tumble at 30-40 rad/s, the
// expensive end of what the optimiser visits.
TrajectoryParams paper_vector_32() {
  TrajectoryParams p;
  p.ts = 2.86;
  p.A = {-6.8, 7.5151};
  p.t = {0.0703, 0.6026};
  p.s = {0.2320, 0.4164};
  p.k = 4.5037;
  return p;
}

// One objective evaluation of case 2 at the config's (optimiser's) tolerance.
// Arg 0, integrator: 0 dopri5, 1 verner6, 2 fehlberg8. Arg 1, vector: 0 the config's
// (the optimiser's best), 1 the paper's (32).
static void BM_Objective_Case2(benchmark::State& st) {
  IntegratorOptions opt = case2().integrator;
  opt.method = static_cast<ErkMethod>(st.range(0));
  const TrajectoryParams v = st.range(1) == 0 ? case2().trajectory : paper_vector_32();
  PassivePredictor p(case2().problem, opt);
  long rhs = 0;
  for (auto _ : st) {
    SwitchingCost c = evaluate_switching_cost(p, v);
    rhs = c.rhs_evals;
    benchmark::DoNotOptimize(c);
  }
  st.SetLabel(std::string(to_string(opt.method)) + (st.range(1) == 0 ? " optimised-vector" : " paper-vector"));
  st.counters["rhs_per_eval"] = static_cast<double>(rhs);
  st.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Objective_Case2)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
