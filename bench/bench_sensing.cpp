// The estimators' cost per control sample (docs/sensing.md, 'Cost'): one update of each
// estimator on a recorded swing-up (case 2's torque-limited nominal, 4096 counts/rev,
// one sample of sensor delay), against one right-hand side of the plant in the same run.
#include <benchmark/benchmark.h>

#include <vector>

#include "swingup/io/config.hpp"
#include "swingup/sensing/estimator.hpp"
#include "swingup/simulation/closed_loop.hpp"

using namespace swingup;

namespace {
struct Recorded {
  Config cfg;
  Pipeline pipe;
  std::vector<Vec3> y;       // the encoders' delayed readings, per sample
  std::vector<double> tau;   // the commands
  std::vector<int> phase;
};
const Recorded& recorded(EstimatorKind k) {
  static Recorded r[4];
  Recorded& out = r[static_cast<int>(k)];
  if (out.y.empty()) {
    out.cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/limited/case2.toml");
    out.cfg.sensing.estimator = k;
    out.cfg.sensing.sensor.counts_per_rev = Vec3::Constant(4096);
    out.cfg.sensing.sensor.delay_samples = 1;
    out.pipe = design_pipeline(out.cfg);
    ClosedLoopOptions traced = out.cfg.closed_loop;
    traced.record_trace = true;
    const ClosedLoopResult run = simulate_closed_loop(out.cfg.problem.plant, out.pipe, out.cfg.problem.x0, traced);
    DelayLine line(1);
    for (size_t i = 0; i < run.trace.size(); ++i) {
      out.y.push_back(line.push(static_cast<long>(i), encoder_reading(out.cfg.sensing.sensor, run.trace[i].x.head<3>())));
      out.tau.push_back(run.trace[i].tau);
      out.phase.push_back(run.trace[i].phase);
    }
  }
  return out;
}

// Arg: the estimator (1 differences, 2 observer, 3 ekf). Per iteration: one whole run's
// updates; the counter reports the time per sample.
void BM_Estimator_PerSample(benchmark::State& state) {
  const auto kind = static_cast<EstimatorKind>(state.range(0));
  const Recorded& r = recorded(kind);
  state.SetLabel(to_string(kind));
  for (auto _ : state) {
    Estimator e(&r.pipe.estimator);
    Vec6 acc = Vec6::Zero();
    for (size_t i = 0; i < r.y.size(); ++i)
      acc += e.update(static_cast<long>(i), r.y[i], i ? r.tau[i - 1] : 0.0, r.phase[i]);
    benchmark::DoNotOptimize(acc);
  }
  state.counters["per_sample"] = benchmark::Counter(static_cast<double>(state.iterations() * r.y.size()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Estimator_PerSample)->DenseRange(1, 3)->Unit(benchmark::kMillisecond);
}  // namespace
