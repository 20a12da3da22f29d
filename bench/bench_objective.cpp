// The objective f of eq. (11) against its arithmetic limit (docs/performance.md, 'The
// objective'): the eq. (10) prediction with FixedErk, the same right-hand sides alone,
// ARKODE's ErkSolver on the same problem, and the paper's whole IDE run (Algorithm 1).
// Speed is recorded here, never asserted; the goals and the measurements are in that
// section.
#include <benchmark/benchmark.h>

#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "swingup/io/config.hpp"
#include "swingup/optimisation/ide.hpp"
#include "swingup/optimisation/objective.hpp"
#include "swingup/optimisation/optimizer_options.hpp"
#include "swingup/optimisation/switching_cost.hpp"

using namespace swingup;

using bench::paper_vector_32;

namespace {
const Config& case2_config() { return bench::case2(); }
// Arg 0 of the objective benchmarks: 0 the config's vector (with its terminal
// correction), 1 the paper's vector (32).
TrajectoryParams vector_of(int arg) { return arg == 0 ? case2_config().trajectory : paper_vector_32(); }
const char* label_of(int arg) { return arg == 0 ? "config vector" : "paper vector (32)"; }

using State = std::array<double, 4>;
// Every (t, y) at which the prediction evaluates eq. (10), in order.
struct Recorder {
  const PassivePredictor& p;
  std::vector<std::pair<double, State>>& log;
  bool operator()(double t, const State& y, State& dy) {
    log.emplace_back(t, y);
    return p(t, y, dy);
  }
};
}  // namespace

// The arithmetic limit: the prediction's own right-hand-side calls (same t and y, same
// order), without the integrator around them.
static void BM_Objective_RhsOnly(benchmark::State& st) {
  const Config& cfg = case2_config();
  const TrajectoryParams v = vector_of(static_cast<int>(st.range(0)));
  PassivePredictor p(cfg.problem, cfg.integrator);
  p.predict(v);  // sets the trajectory the right-hand side follows
  std::vector<std::pair<double, State>> log;
  Recorder rec{p, log};
  FixedErk<4> solver(cfg.integrator);
  State y{cfg.problem.x0(1), cfg.problem.x0(2), cfg.problem.x0(4), cfg.problem.x0(5)};
  solver.integrate(rec, 0.0, y, v.ts);
  for (auto _ : st) {
    State dy;
    for (const auto& [t, x] : log) {
      p(t, x, dy);
      benchmark::DoNotOptimize(dy);
    }
  }
  st.SetLabel(label_of(static_cast<int>(st.range(0))));
  st.counters["rhs_per_eval"] = static_cast<double>(log.size());
}
BENCHMARK(BM_Objective_RhsOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The same prediction with ARKODE's ErkSolver (the integrator the objective used before
// FixedErk) at the config's tolerance and method.
static void BM_Objective_Arkode(benchmark::State& st) {
  const Config& cfg = case2_config();
  const TrajectoryParams v = vector_of(static_cast<int>(st.range(0)));
  PassivePredictor p(cfg.problem, cfg.integrator);
  p.predict(v);
  ErkSolver solver(4, cfg.integrator, &PassivePredictor::rhs, &p);
  const double y0[4] = {cfg.problem.x0(1), cfg.problem.x0(2), cfg.problem.x0(4), cfg.problem.x0(5)};
  for (auto _ : st) {
    double y[4];
    solver.reset(0.0, y0);
    benchmark::DoNotOptimize(solver.advance(v.ts, y));
    benchmark::DoNotOptimize(y);
  }
  st.SetLabel(label_of(static_cast<int>(st.range(0))));
  st.counters["rhs_per_eval"] = static_cast<double>(solver.rhs_evaluations());
}
BENCHMARK(BM_Objective_Arkode)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The paper's IDE run on case 2: Np 50, Gmax 500 (22,550 evaluations), run to the end
// (no target), on 2 threads.
static void BM_Ide_Case2_Paper(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  const Config& cfg = case2_config();
  const Bounds b = make_bounds(cfg.problem, OptimizerOptions{});
  SwitchingObjective obj(cfg.problem, cfg.integrator, kPaperGaussians, threads);
  IdeOptions o;  // the paper's Np and Gmax
  o.target = 0;
  o.threads = threads;
  long evals = 0;
  for (auto _ : st) {
    const IdeResult r = minimise_ide(obj, b, o);
    evals = r.evaluations;
    benchmark::DoNotOptimize(r.best_f);
  }
  st.counters["evaluations"] = static_cast<double>(evals);
}
BENCHMARK(BM_Ide_Case2_Paper)->ArgName("threads")->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);
