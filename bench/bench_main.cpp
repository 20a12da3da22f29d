// Micro-benchmarks. Speed is recorded here (Google Benchmark JSON via
// scripts/bench.sh), never asserted in tests.
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>

#include <boost/numeric/odeint/algebra/vector_space_algebra.hpp>
#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "swingup/control/balance_lqr.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "swingup/io/config.hpp"
#include "swingup/control/nftsmc.hpp"
#include "swingup/control/smc.hpp"
#include "swingup/optimisation/trajectory_optimizer.hpp"
#include "swingup/optimisation/objective.hpp"
#include "swingup/control/tvlqr.hpp"
#include "bench_common.hpp"
#include "sweep_config.hpp"
#include "trial.hpp"
#include "swingup/model/model.hpp"
#include "swingup/numerics/vector_math.hpp"
#include "swingup/optimisation/switching_cost.hpp"

using namespace swingup;
using bench::case2;
using bench::paper_vector_32;

namespace {
std::vector<Vec6> random_states(int n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> q(-7, 7), dq(-5, 5);
  std::vector<Vec6> xs(n);
  for (auto& x : xs) x << q(rng), q(rng), q(rng), dq(rng), dq(rng), dq(rng);
  return xs;
}
// One right-hand side of the closed loop's plant (state_derivative), timed here so that
// trial costs can be given in right-hand-side equivalents measured in the same run.
double rhs_nanoseconds(const PlantCoefficients& c) {
  const std::vector<Vec6> xs = random_states(1024);
  Vec6 acc = Vec6::Zero();
  const auto t0 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 200; ++rep)
    for (const Vec6& x : xs) acc += state_derivative(c, x, 1.0, Vec3::Zero());
  benchmark::DoNotOptimize(acc);
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / (200.0 * 1024);
}
}  // namespace

const Config& bench::case2() {
  static const Config c = load_config(SWINGUP_SOURCE_DIR "/configs/case2.toml");
  return c;
}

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

// swingup/numerics/vector_math.hpp against the scalar calls it replaces: `f(x, library)` over
// swing-up-sized states returns a sum that keeps the calls alive.
template <class F>
void time_vector_math(benchmark::State& st, F f) {
  const bool library = st.range(0) == 1;
  const auto xs = random_states(1024);
  size_t i = 0;
  double acc = 0.0;
  for (auto _ : st) acc += f(xs[i++ & 1023], library);
  benchmark::DoNotOptimize(acc);
  st.SetLabel(vector_math_is_vectorised() ? "libmvec avx2" : "std");
}

// The model's three sines and cosines: /0 three std::sin and std::cos (GCC pairs them
// into sincos), /1 sincos3 (libmvec's AVX2 kernels where the CPU has them).
static void BM_Sincos3(benchmark::State& st) {
  time_vector_math(st, [](const Vec6& x, bool library) {
    SinCos3 r;
    if (library) {
      r = sincos3(x(0), x(1), x(2));
    } else {
      for (int k = 0; k < 3; ++k) r.s[k] = std::sin(x(k)), r.c[k] = std::cos(x(k));
    }
    return r.s[0] * r.c[0] + r.s[1] * r.c[1] + r.s[2] * r.c[2];
  });
}
BENCHMARK(BM_Sincos3)->Arg(0)->Arg(1);

// eq. (6)'s exponentials for two Gaussian terms and the smooth step (three exponents):
// /0 three std::exp, /1 one exp4.
static void BM_Exp4(benchmark::State& st) {
  time_vector_math(st, [](const Vec6& x, bool library) {
    const double a = -x(0) * x(0), b = -x(1) * x(1), c = -std::fabs(x(2));
    if (!library) return std::exp(a) + std::exp(b) + std::exp(c);
    const Exp4 r = exp4(a, b, c, 0.0);
    return r.e[0] + r.e[1] + r.e[2];
  });
}
BENCHMARK(BM_Exp4)->Arg(0)->Arg(1);

// The joints' Coulomb friction, tanh(dq_j / width) for three joints: /0 three std::tanh,
// /1 one tanh4.
static void BM_Tanh4(benchmark::State& st) {
  time_vector_math(st, [](const Vec6& x, bool library) {
    if (!library) return std::tanh(x(3)) + std::tanh(x(4)) + std::tanh(x(5));
    const Four r = tanh4(x(3), x(4), x(5), 0.0);
    return r.v[0] + r.v[1] + r.v[2];
  });
}
BENCHMARK(BM_Tanh4)->Arg(0)->Arg(1);

// Box-Muller's log and cos for three normal draws (the angles' measurement noise): /0
// std::log and std::cos three times, /1 one log_cos4.
static void BM_LogCos4(benchmark::State& st) {
  time_vector_math(st, [](const Vec6& x, bool library) {
    const double u[4] = {0.5 + 0.07 * x(0), 0.5 + 0.07 * x(1), 0.5 + 0.07 * x(2), 1.0}, w[4] = {x(3), x(4), x(5), 0.0};
    if (!library) return std::log(u[0]) * std::cos(w[0]) + std::log(u[1]) * std::cos(w[1]) + std::log(u[2]) * std::cos(w[2]);
    const LogCos4 r = log_cos4(u[0], u[1], u[2], u[3], w[0], w[1], w[2], w[3]);
    return r.log.v[0] * r.cos.v[0] + r.log.v[1] * r.cos.v[1] + r.log.v[2] * r.cos.v[2];
  });
}
BENCHMARK(BM_LogCos4)->Arg(0)->Arg(1);

TrajectoryParams bench::paper_vector_32() {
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

// One control step, including the nominal dynamics it needs (F and B of eq. 5 for the
// sliding-mode laws), at random states.
template <class Law>
static void BM_ControlStep_Sliding(benchmark::State& st) {
  const PlantCoefficients c = coefficients(PlantParams{});
  const auto xs = random_states(1024);
  const Law law{};
  const ReferenceSample r{-1.0, 2.0, 3.0};
  size_t i = 0;
  for (auto _ : st) {
    const Vec6& x = xs[i++ & 1023];
    benchmark::DoNotOptimize(law.torque(tracking_input(c, x, r)));
  }
}
BENCHMARK_TEMPLATE(BM_ControlStep_Sliding, Nftsmc)->Name("BM_ControlStep_Nftsmc");
BENCHMARK_TEMPLATE(BM_ControlStep_Sliding, Smc)->Name("BM_ControlStep_Smc");

static void BM_ControlStep_Lqr(benchmark::State& st) {
  const PlantCoefficients c = coefficients(PlantParams{});
  const BalanceLqr lqr = BalanceLqr::design(c, Vec3::Zero(), LqrParams{});
  const auto xs = random_states(1024);
  size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(lqr.torque(xs[i++ & 1023]));
}
BENCHMARK(BM_ControlStep_Lqr);

static void BM_ControlStep_Tvlqr(benchmark::State& st) {
  const Tvlqr tv = design_tvlqr(case2().problem.plant, case2().problem, case2().trajectory, case2().controllers.of<Tvlqr>());
  const auto xs = random_states(1024);
  size_t i = 0;
  double t = 0;
  for (auto _ : st) {
    t = t > 2.5 ? 0.0 : t + 1e-3;
    benchmark::DoNotOptimize(tv.torque(t, xs[i++ & 1023]));
  }
}
BENCHMARK(BM_ControlStep_Tvlqr);

// Designing the TVLQR for case 2 (nominal on a 1 ms grid, backward Riccati ODE).
static void BM_TvlqrDesign_Case2(benchmark::State& st) {
  for (auto _ : st)
    benchmark::DoNotOptimize(design_tvlqr(case2().problem.plant, case2().problem, case2().trajectory, case2().controllers.of<Tvlqr>()));
}
BENCHMARK(BM_TvlqrDesign_Case2)->Unit(benchmark::kMillisecond);

// Ten IDE generations (Np 50, elites 5: 45 evaluations each) on the case-2 objective,
// after the initial population; thread count in the name.
static void BM_Ide_Case2_10Generations(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  OptimizerOptions oo;
  const Bounds b = make_bounds(case2().problem, oo);
  SwitchingObjective obj(case2().problem, case2().integrator, 2, threads);
  IdeOptions o;
  o.gmax = 10;
  o.target = 0;
  o.threads = threads;
  long evals = 0;
  for (auto _ : st) {
    const IdeResult r = minimise_ide(obj, b, o);
    evals += r.evaluations;
    benchmark::DoNotOptimize(r.best_f);
  }
  st.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Ide_Case2_10Generations)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// One closed-loop trial at 1 kHz: arg 0 the balance canary (1 ms + 5 s, runs to the
// end), 1 case 2 with NFTSMC (falls after the switch and stops at the divergence check),
// 2 case 2's torque-limited nominal flown by the TVLQR (succeeds: the full 8.3 s); second
// arg the plant integrator (0 fixed, the fast path; 1 reference). rhs_equivalents: the
// trial's time over one right-hand side's, timed in the same run.
static void BM_ClosedLoopTrial(benchmark::State& st) {
  static const Config balance = load_config(SWINGUP_SOURCE_DIR "/configs/balance.toml");
  static const Config limited = load_config(SWINGUP_SOURCE_DIR "/configs/limited/case2.toml");
  const Config& cfg = st.range(0) == 0 ? balance : st.range(0) == 1 ? case2() : limited;
  const Pipeline p = design_pipeline(cfg);  // once per case, as sweeps do
  ClosedLoopOptions o = cfg.closed_loop;
  o.plant_integrator = st.range(1) == 0 ? PlantIntegrator::Fixed : PlantIntegrator::Reference;
  const double rhs_ns = rhs_nanoseconds(coefficients(cfg.problem.plant));
  long samples = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, p, cfg.problem.x0, o);
    samples = r.metrics.samples;
    benchmark::DoNotOptimize(r.metrics.final_error_l1);
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  st.SetLabel(std::string(st.range(0) == 0 ? "balance, full 5 s" : st.range(0) == 1 ? "case 2 NFTSMC, until divergence"
                                                                                    : "limited case 2 TVLQR, full run") +
              (st.range(1) == 0 ? ", fixed" : ", reference"));
  st.counters["samples"] = static_cast<double>(samples);
  st.counters["rhs_equivalents"] = ns / static_cast<double>(st.iterations()) / rhs_ns;
}
BENCHMARK(BM_ClosedLoopTrial)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

// The floor under the balance canary (BM_ClosedLoopTrial/0/0): its 5,004 RK4 steps of the
// plant (5,001 intervals of 1 ms: four steps in the first, before the switch, one in each
// other) in a chain, each step
// starting from the last, with nothing else: no controller, actuator, metrics or marks.
// A trial's steps depend on each other, so they pay each right-hand side's latency, where
// rhs_nanoseconds (independent states) measures its throughput; the canary less this
// floor is the loop's own cost (docs/performance.md, 'The canary's floor').
static void BM_Rk4Chain_Canary(benchmark::State& st) {
  static const Config balance = load_config(SWINGUP_SOURCE_DIR "/configs/balance.toml");
  const PlantCoefficients c = coefficients(balance.problem.plant);
  const double rhs_ns = rhs_nanoseconds(c);
  using Stepper = boost::numeric::odeint::runge_kutta4<Vec6, double, Vec6, double, boost::numeric::odeint::vector_space_algebra>;
  const auto f = [&c](const Vec6& y, Vec6& dy, double) { dy = state_derivative(c, y, 0.0, Vec3::Zero()); };
  constexpr int kSteps = 5004;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : st) {
    Stepper stepper;
    Vec6 x = balance.problem.x0;
    for (int k = 0; k < kSteps; ++k) stepper.do_step(f, x, k * 1e-3, 1e-3);
    benchmark::DoNotOptimize(x);
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  st.counters["rhs_equivalents"] = ns / static_cast<double>(st.iterations()) / rhs_ns;
  st.counters["latency_over_throughput"] = ns / static_cast<double>(st.iterations()) / (4.0 * kSteps * rhs_ns);
}
BENCHMARK(BM_Rk4Chain_Canary)->Unit(benchmark::kMillisecond);

// How a trial's cost grows (docs/performance.md, 'How the cost grows'): the limited case-2
// TVLQR run (succeeds, so it runs to the end) at control rates of 1-10 kHz (arg 0, Hz)
// and t_after of 5-40 s (arg 1), on the fast path.
static void BM_ClosedLoopCost(benchmark::State& st) {
  static const Config limited = load_config(SWINGUP_SOURCE_DIR "/configs/limited/case2.toml");
  Config cfg = limited;
  cfg.closed_loop.rate_hz = static_cast<double>(st.range(0));
  cfg.closed_loop.t_after = static_cast<double>(st.range(1));
  const Pipeline p = design_pipeline(cfg);
  long samples = 0;
  bool success = false;
  for (auto _ : st) {
    const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, p, cfg.problem.x0, cfg.closed_loop);
    samples = r.metrics.samples;
    success = r.metrics.success;
  }
  st.counters["samples"] = static_cast<double>(samples);
  st.counters["us_per_sample"] = benchmark::Counter(static_cast<double>(samples) * 1e-6 * static_cast<double>(st.iterations()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (!success) st.SkipWithError("the limited case-2 TVLQR run did not succeed: it stops early and times less");
}
BENCHMARK(BM_ClosedLoopCost)
    ->ArgNames({"rate_hz", "t_after"})
    ->Args({1000, 5})->Args({2000, 5})->Args({5000, 5})->Args({10000, 5})
    ->Args({1000, 10})->Args({1000, 20})->Args({1000, 40})
    ->Unit(benchmark::kMillisecond);

// Monte Carlo throughput: 64 trials spread over the nightly sweep's cells, whole trials
// in parallel; second arg the plant integrator (0 fixed, the fast path; 1 reference).
static void BM_MonteCarlo_Nightly(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  static const mc::SweepConfig fixed = mc::load_sweep_config(SWINGUP_SOURCE_DIR "/configs/nightly.toml");
  static const mc::SweepConfig reference = [] {
    mc::SweepConfig s = fixed;
    for (Config& c : s.cases) c.closed_loop.plant_integrator = PlantIntegrator::Reference;
    return s;
  }();
  const mc::SweepConfig& s = st.range(1) == 0 ? fixed : reference;
  static const std::vector<mc::Cell> cells = mc::enumerate_cells(fixed);
  long trials = 0;
  for (auto _ : st) {
    const int n = 64;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int i = 0; i < n; ++i) {
      const mc::Cell& c = cells[(i * 7) % cells.size()];
      benchmark::DoNotOptimize(mc::run_trial(s, c, i, 1));
    }
    trials += n;
  }
  st.counters["trials_per_s"] = benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarlo_Nightly)
    ->ArgNames({"threads", "reference"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The nightly mix as a sweep runs it, a cell's trials together (docs/performance.md, 'Trials
// in lanes'): 24 cells spread over the nightly sweep, 16 trials each (384 trials), a batch
// per cell, whole batches in parallel; arg 1 the lanes (1: one trial at a time, 4: side by
// side). The rows are the same bytes either way (tests/test_lanes.cpp); only time differs.
static void BM_MonteCarlo_NightlyLanes(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0)), lanes = static_cast<int>(st.range(1));
  static const mc::SweepConfig s = mc::load_sweep_config(SWINGUP_SOURCE_DIR "/configs/nightly.toml");
  static const std::vector<mc::Cell> cells = mc::enumerate_cells(s);
  const int n_cells = 24, per_cell = mc::kTrialsPerBatch;
  const std::vector<int> trials = [&] {
    std::vector<int> t(per_cell);
    for (int i = 0; i < per_cell; ++i) t[i] = i;
    return t;
  }();
  long done = 0;
  for (auto _ : st) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int i = 0; i < n_cells; ++i) benchmark::DoNotOptimize(mc::run_trials(s, cells[(i * 13) % cells.size()], trials, 1, lanes));
    done += n_cells * per_cell;
  }
  st.counters["trials_per_s"] = benchmark::Counter(static_cast<double>(done), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarlo_NightlyLanes)
    ->ArgNames({"threads", "lanes"})
    ->ArgsProduct({{1, 2}, {1, 4}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
