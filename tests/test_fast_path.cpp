// The closed loop's fast path (fixed-step RK4 per control sample) against the reference
// path (ARKODE's adaptive pair), on the nominal runs of the shipped cases
// (docs/performance.md, 'Accuracy of the fast path'). The sweep-sized comparison is
// scripts/fast-vs-reference.sh (cli.fast_vs_reference runs a small one).
#include <catch2/catch.hpp>

#include "swingup/io/config.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
Config load(const std::string& name) { return load_config(std::string(SWINGUP_SOURCE_DIR "/configs/") + name + ".toml"); }
Pipeline design(const Config& cfg, const char* swing_up) {
  PipelineSpec spec = cfg.pipeline;
  spec.swing_up = swing_up;
  return design_pipeline(cfg, spec, cfg.trajectory);
}
ClosedLoopOptions with(const Config& cfg, PlantIntegrator k, int steps = kDefaultStepsPerSample) {
  ClosedLoopOptions o = cfg.closed_loop;
  o.plant_integrator = k;
  o.steps_per_sample = steps;  // before the switch; after it the default
  return o;
}
ClosedLoopResult run(const Config& cfg, const Pipeline& p, const ClosedLoopOptions& o) {
  return simulate_closed_loop(cfg.problem.plant, p, cfg.problem.x0, swingup::test::traced(o));
}
double max_diff(const Vec6& a, const Vec6& b) { return (a - b).cwiseAbs().maxCoeff(); }
}  // namespace

// Successful runs end at the upright under the LQR, which contracts differences: the
// bound of 1e-6 on the final state (docs/performance.md, 'Accuracy of the fast path')
// holds with room (2.5e-9 is the largest seen).
// Failed runs are compared by classification only: a falling arm amplifies any
// difference (the reference at rtol 1e-8 and 1e-12 differ there by more than 1).
TEST_CASE("fast path: nominal runs of the shipped cases classify as the reference does", "[fast_path]") {
  for (const char* name : {"case1", "case2", "case3", "balance", "limited/case1", "limited/case2", "limited/case3"}) {
    const Config cfg = load(name);
    for (const char* swing : {"nftsmc", "smc", "tvlqr"}) {
      const Pipeline p = design(cfg, swing);
      const ClosedLoopResult f = run(cfg, p, with(cfg, PlantIntegrator::Fixed));
      const ClosedLoopResult r = run(cfg, p, with(cfg, PlantIntegrator::Reference));
      INFO(name << " " << swing << ": fixed '" << f.metrics.failure << "', reference '" << r.metrics.failure << "'");
      CHECK(f.metrics.success == r.metrics.success);
      CHECK(f.metrics.switch_time == r.metrics.switch_time);
      if (f.metrics.success && r.metrics.success) CHECK(max_diff(f.trace.back().x, r.trace.back().x) <= 1e-6);
    }
  }
}

// The stepper inside the loop keeps the classical method's order: halving the step cuts
// the error at t_s 16-fold. Case 2 under the SMC is smooth enough to show it (its
// error at t_s converges; the NFTSMC's fractional powers do not, see the docs).
TEST_CASE("fast path: the error at the switch falls as h^4", "[fast_path]") {
  const Config cfg = load("case2");
  const Pipeline p = design(cfg, "smc");
  ClosedLoopOptions tight = with(cfg, PlantIntegrator::Reference);
  tight.integrator = {1e-13, 1e-13, ErkMethod::Fehlberg78, 10000000};
  const Vec6 exact = run(cfg, p, tight).metrics.state_error_at_switch;
  double previous = 0;
  for (int steps : {1, 2, 4}) {
    const double err = max_diff(run(cfg, p, with(cfg, PlantIntegrator::Fixed, steps)).metrics.state_error_at_switch, exact);
    INFO(steps << " steps per sample: error at t_s " << err);
    CHECK(err > 0);
    if (previous > 0) CHECK(previous / err > 10.0);  // 16 for a 4th-order method
    previous = err;
  }
  CHECK(previous < 1e-7);
}

TEST_CASE("fast path: no steps per sample outside [1, 64] reach the loop", "[fast_path]") {
  const Config cfg = load("balance");
  const Pipeline p = design(cfg, "tvlqr");
  ClosedLoopOptions o = with(cfg, PlantIntegrator::Fixed);
  o.balance_steps_per_sample = 0;
  CHECK_THROWS_AS(run(cfg, p, o), std::invalid_argument);
  o.balance_steps_per_sample = 1;
  o.steps_per_sample = 65;
  CHECK_THROWS_AS(run(cfg, p, o), std::invalid_argument);
}

// The reference of a design is tabulated at the control samples once (config's
// design_pipeline), and trials read it from there: the same bytes as evaluating it.
TEST_CASE("A reference tabulated at the samples gives the trial of the evaluated one", "[fast_path]") {
  for (const char* name : {"case2", "limited/case1"}) {
    const Config cfg = load(name);
    for (const char* swing : {"nftsmc", "smc"}) {
      PipelineSpec spec = cfg.pipeline;
      spec.swing_up = swing;
      const Pipeline tabulated = design_pipeline(cfg, spec, cfg.trajectory);
      REQUIRE(tabulated.reference.grid);
      const SwingUpReference plain = reference_of(cfg, cfg.trajectory);
      REQUIRE_FALSE(plain.grid);
      const Pipeline evaluated =
          design_pipeline(spec, DesignContext{cfg.problem.plant, cfg.problem, plain}, cfg.controllers, cfg.closed_loop.integrator);
      const ClosedLoopResult a = run(cfg, tabulated, cfg.closed_loop), b = run(cfg, evaluated, cfg.closed_loop);
      INFO(name << " " << swing);
      REQUIRE(a.trace.size() == b.trace.size());
      bool identical = true;
      for (size_t i = 0; i < a.trace.size(); ++i)
        identical = identical && a.trace[i].x == b.trace[i].x && a.trace[i].tau == b.trace[i].tau && a.trace[i].q_ref == b.trace[i].q_ref;
      CHECK(identical);
      CHECK(a.metrics.final_error_l1 == b.metrics.final_error_l1);
      // The loop does read the grid: a grid shifted by 1e-3 rad moves the trial.
      Pipeline shifted = tabulated;
      auto grid = std::make_shared<ReferenceGrid>(*tabulated.reference.grid);
      for (ReferenceSample& r : grid->at_sample) r.q += 1e-3;
      shifted.reference.grid = grid;
      shifted.swing_up = design_pipeline(spec, DesignContext{cfg.problem.plant, cfg.problem, shifted.reference},
                                         cfg.controllers, cfg.closed_loop.integrator).swing_up;
      CHECK(run(cfg, shifted, cfg.closed_loop).trace[500].q_ref == a.trace[500].q_ref + 1e-3);
      // And the grid holds eq. (6) itself: a sample time reads what evaluating it gives.
      const double t = 1234 * tabulated.reference.grid->period;
      CHECK(tabulated.reference(t).ddq == plain(t).ddq);
    }
  }
}
