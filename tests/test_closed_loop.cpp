// Closed-loop behaviour, and the SMC vs NFTSMC relations that the studies established
// (scripts/study-closed-loop.sh). Margins are stated against the measured figures.
#include <catch2/catch.hpp>

#include "swingup/simulation/closed_loop.hpp"
#include "swingup/io/config.hpp"
#include "test_util.hpp"

using namespace swingup;
using swingup::test::case2_eq6;

namespace {
Config case2() { return load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml"); }
ClosedLoopResult run(const Config& cfg, const ClosedLoopOptions& o, const Vec6& x0, const PipelineSpec& spec) {
  return simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg, spec, cfg.trajectory), x0, o);
}
ClosedLoopResult run(const Config& cfg, const ClosedLoopOptions& o, const Vec6& x0) {
  return run(cfg, o, x0, cfg.pipeline);
}
PipelineSpec swing_up(const Config& cfg, const std::string& name) {
  PipelineSpec p = cfg.pipeline;
  p.swing_up = name;
  return p;
}
// The same set-up under NFTSMC, then SMC, from the case's start: {nftsmc, smc}.
std::pair<ClosedLoopMetrics, ClosedLoopMetrics> nftsmc_and_smc(const Config& cfg, const ClosedLoopOptions& o) {
  const ClosedLoopMetrics n = run(cfg, o, cfg.problem.x0, swing_up(cfg, "nftsmc")).metrics;
  return {n, run(cfg, o, cfg.problem.x0, swing_up(cfg, "smc")).metrics};
}
}  // namespace

TEST_CASE("With a perfect model and a continuous controller the active joint tracks the reference", "[closed_loop]") {
  const Config cfg = case2_eq6();
  for (const std::string law : {"nftsmc", "smc"}) {
    ClosedLoopOptions o = cfg.closed_loop;
    o.rate_hz = 0;
    // SMC's sign(s_r) makes the continuous right-hand side discontinuous on s_r = 0,
    // where it sits: at 1e-10 ARKODE runs out of steps chattering across it, so SMC is
    // checked at the default 1e-8 (the simulator reports such a failure, see below).
    o.integrator.rtol = o.integrator.atol = law == "nftsmc" ? 1e-10 : 1e-8;
    const ClosedLoopResult r = run(cfg, o, cfg.problem.x0, swing_up(cfg, law));
    INFO(law);
    CHECK(r.metrics.switch_time == Approx(cfg.trajectory.ts));
    CHECK(r.metrics.peak_tracking_error < 100 * o.integrator.rtol);
    // ... and so the state at the switch is the prediction of eq. (10).
    PassivePredictor p(cfg.problem, o.integrator);
    const Prediction pr = p.predict(cfg.trajectory);
    Vec6 x_star;
    x_star << cfg.problem.q_target, Vec3::Zero();
    CHECK((r.metrics.state_error_at_switch + x_star - pr.x).cwiseAbs().maxCoeff() < 1e3 * o.integrator.rtol);
  }
  // The chattering failure is reported, not thrown.
  ClosedLoopOptions o = cfg.closed_loop;
  o.rate_hz = 0;
  o.integrator.rtol = o.integrator.atol = 1e-10;
  const ClosedLoopResult r = run(cfg, o, cfg.problem.x0, swing_up(cfg, "smc"));
  CHECK_FALSE(r.metrics.success);
  CHECK(r.metrics.failure.rfind("integrator:", 0) == 0);
}

TEST_CASE("The LQR balances the nonlinear plant from a small offset", "[closed_loop]") {
  Config cfg = case2();
  cfg.trajectory.ts = 1e-3;  // switch at once
  ClosedLoopOptions o = cfg.closed_loop;
  Vec6 x0;
  x0 << 0.03, -0.02, 0.02, 0.0, 0.05, -0.05;
  const ClosedLoopResult r = run(cfg, o, x0);
  CHECK(r.metrics.success);
  CHECK(r.metrics.final_error_l1 < 1e-3);
  // A large offset is outside its region of attraction.
  x0 << 0.0, 1.0, -0.8, 0.0, 0.0, 0.0;
  CHECK_FALSE(run(cfg, o, x0).metrics.success);
}

TEST_CASE("The state-based switch waits for Remark 1's region", "[closed_loop]") {
  Config cfg = case2_eq6();
  ClosedLoopOptions o = cfg.closed_loop;
  cfg.pipeline.rule = SwitchRule::State;
  // eq. (6) alone ends far outside the region (f = 1.79): no switch.
  const ClosedLoopResult r = run(cfg, o, cfg.problem.x0);
  CHECK(r.metrics.switch_time < 0);
  CHECK(r.metrics.failure == "never switched");
  // The shipped nominal arrives (f = 4e-8): the switch fires, inside the region, no
  // later than about t_s, and the LQR balances.
  Config shipped = case2();
  shipped.pipeline.rule = SwitchRule::State;
  ClosedLoopOptions unlimited = o;
  unlimited.actuator.torque_limit = 0;  // its premise: the nominal's 396 N m, beyond [actuator]'s 186
  const ClosedLoopResult a = run(shipped, unlimited, shipped.problem.x0);
  INFO("switch at " << a.metrics.switch_time << ", t_s = " << shipped.trajectory.ts);
  CHECK(a.metrics.switch_time > 0.5 * shipped.trajectory.ts);
  CHECK(a.metrics.switch_time <= shipped.trajectory.ts + 0.05);
  CHECK(a.metrics.success);
  // Started inside the region, it switches at the first sample.
  cfg.trajectory.ts = 1e-3;
  Vec6 x0;
  x0 << 0.01, 0.0, 0.0, 0.0, 0.0, 0.0;
  const ClosedLoopResult in = run(cfg, o, x0);
  CHECK(in.metrics.switch_time == 0.0);
  CHECK(in.metrics.success);
}

TEST_CASE("Fig. 8 set-up: under a 0.5 N m step on joint 1, NFTSMC's error stays far below SMC's",
          "[closed_loop][regression]") {
  // Measured (1 kHz, rtol 1e-8 / 1e-11): peak error during and after the step
  // NFTSMC 1.83e-3 / 1.81e-3 rad, SMC 0.287 / 0.287 rad (ratio 156); peak |s| 0.050 vs
  // 0.497 (ratio 10); NFTSMC never leaves the 0.01 rad recovery band, SMC has not
  // returned to it by t_s. The tolerance moves the figures by about 1 %, the control
  // rate (10 kHz, continuous) raises the error ratio to about 1200: the margins below
  // (20x and 3x) hold under both. On eq. (6) alone, where these were measured; on the
  // shipped nominal (terminal correction, 396 N m peaks) see the next test.
  const Config cfg = case2_eq6();
  ClosedLoopOptions o = cfg.closed_loop;
  o.disturbances = {StepDisturbance{0, 0.5, 1.0, 2.0}};
  const auto [n, s] = nftsmc_and_smc(cfg, o);
  CHECK(n.peak_disturbed_error * 20.0 < s.peak_disturbed_error);
  CHECK(n.peak_sliding_disturbed * 3.0 < s.peak_sliding_disturbed);
  CHECK(n.recovery_time == 0.0);
  CHECK(std::isnan(s.recovery_time));
  // The disturbance really acted: both errors grew beyond the undisturbed ones.
  CHECK(n.peak_disturbed_error > 2.0 * n.peak_tracking_error_undisturbed);
  CHECK(s.peak_disturbed_error > 10.0 * s.peak_tracking_error_undisturbed);
}

TEST_CASE("Table 3 set-up at 1 kHz: NFTSMC tracks more tightly than SMC before the switch",
          "[closed_loop][regression]") {
  // Measured at 1 kHz: peak tracking error NFTSMC 3.62e-4 rad, SMC 1.18e-3 (ratio 3.3),
  // unchanged at rtol 1e-11. The relation is the ZOH regime's: at 10 kHz and in
  // continuous time it reverses (1.3e-6 vs 3.2e-7), so the test pins the rate.
  const Config cfg = case2();
  ClosedLoopOptions o = cfg.closed_loop;
  o.rate_hz = 1000;
  o.actuator.torque_limit = 0;  // Table 3 flies the nominal's 396 N m peaks, beyond [actuator]'s 186
  const auto [n, s] = nftsmc_and_smc(cfg, o);
  CHECK(n.peak_tracking_error * 1.5 < s.peak_tracking_error);
  CHECK(n.state_error_at_switch_l1 < s.state_error_at_switch_l1);
}

TEST_CASE("Imperfections: noise is keyed; delay and lag cost phase margin and need a digital loop", "[closed_loop]") {
  Config cfg = case2();
  cfg.trajectory.ts = 1e-3;  // balance only
  Vec6 x0;
  x0 << 0.05, -0.05, 0.05, 0, 0, 0;
  ClosedLoopOptions o = cfg.closed_loop;
  const ClosedLoopMetrics clean = run(cfg, o, x0).metrics;
  o.imperfections.q_noise = 1e-3;
  o.imperfections.noise = CounterRng{1, 2};
  const ClosedLoopMetrics a = run(cfg, o, x0).metrics, b = run(cfg, o, x0).metrics;
  CHECK(a.final_error_l1 == b.final_error_l1);  // same key, same noise
  o.imperfections.noise = CounterRng{1, 3};
  CHECK(run(cfg, o, x0).metrics.final_error_l1 != a.final_error_l1);
  CHECK(a.final_error_l1 > 10 * clean.final_error_l1);  // the noise really reaches the loop
  // Delay and lag eat phase margin: against an unstable pole at 18.7 1/s the loop
  // survives a few milliseconds and is lost at 100 ms.
  ClosedLoopOptions d = cfg.closed_loop;
  d.imperfections.delay_samples = 2;
  CHECK(run(cfg, d, x0).metrics.success);
  d.imperfections.delay_samples = 100;
  CHECK_FALSE(run(cfg, d, x0).metrics.success);
  ClosedLoopOptions l = cfg.closed_loop;
  l.imperfections.lag = 0.002;
  CHECK(run(cfg, l, x0).metrics.success);
  l.imperfections.lag = 0.1;
  CHECK_FALSE(run(cfg, l, x0).metrics.success);
  d.rate_hz = 0;
  CHECK_THROWS_AS(run(cfg, d, x0), std::invalid_argument);
}

TEST_CASE("Table 3 and Fig. 8 on the shipped case-2 nominal: NFTSMC fluctuates less and rides out the step",
          "[closed_loop][regression]") {
  // The shipped nominal ends at the upright (f = 4e-8; terminal correction), so the
  // paper's pipeline switches and balances and Table 3's comparison can be made.
  // Measured (1 kHz): delta after the switch NFTSMC 0.070 / 0.122 / 0.052 rad, SMC
  // 0.626 / 1.099 / 0.420 (9x on every joint; the paper: 0.362 vs 0.838). Under the
  // 0.5 N m step on joint 1 in [1, 2] s: peak error 2.1e-3 vs 0.31 rad (148x), NFTSMC
  // balances and SMC falls. The margins asked for: 3x and 20x.
  const Config cfg = case2();
  ClosedLoopOptions o = cfg.closed_loop;
  o.actuator.torque_limit = 0;  // the premise: the nominal's 396 N m peaks, beyond [actuator]'s 186
  const auto [n, s] = nftsmc_and_smc(cfg, o);
  REQUIRE(n.success);
  REQUIRE(s.success);
  for (int i = 0; i < 3; ++i) {
    INFO("joint " << i + 1 << ": NFTSMC " << n.fluctuation[i].delta << ", SMC " << s.fluctuation[i].delta);
    CHECK(3.0 * n.fluctuation[i].delta < s.fluctuation[i].delta);
  }
  o.disturbances = {StepDisturbance{0, 0.5, 1.0, 2.0}};
  const auto [nd, sd] = nftsmc_and_smc(cfg, o);
  CHECK(nd.peak_disturbed_error * 20.0 < sd.peak_disturbed_error);
  CHECK(nd.success);
  CHECK_FALSE(sd.success);
}

// The measurement noise reaches the channel it is drawn for: each sample's x_seen - x is
// sigma_j times the standard normal keyed by (sample, channel 10 + j), angles and rates
// with their own sigma (CounterRng::normals draws them four at a time, within a few ulp
// of normal()). A swapped channel, a wrong sigma or a draw shifted by a sample fails.
TEST_CASE("Measurement noise: each sample's and channel's draw, with its own sigma", "[closed_loop]") {
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/balance.toml");
  ClosedLoopOptions o = cfg.closed_loop;
  o.imperfections.q_noise = 1e-3;
  o.imperfections.dq_noise = 5e-3;
  o.imperfections.noise = CounterRng{77, 5};
  o.record_trace = true;
  o.t_after = o.success_window = 0.5;
  const ClosedLoopResult r = run(cfg, o, cfg.problem.x0);
  REQUIRE(r.trace.size() > 400);
  double worst = 0.0, sum_sq[2] = {0.0, 0.0};
  for (size_t k = 0; k < r.trace.size(); ++k) {
    const TraceRow& row = r.trace[k];
    for (int j = 0; j < 6; ++j) {
      const double sigma = j < 3 ? o.imperfections.q_noise : o.imperfections.dq_noise;
      const double drawn = sigma * o.imperfections.noise.normal(k, 10 + j);
      const double seen = row.x_seen(j) - row.x(j);
      worst = std::max(worst, std::abs(seen - drawn) / sigma);
      sum_sq[j < 3 ? 0 : 1] += seen * seen;
    }
  }
  INFO("worst |x_seen - x - sigma z| / sigma: " << worst);
  CHECK(worst < 1e-9);  // the draw to a few ulp, less x's rounding in x + noise - x
  const double n = 3.0 * static_cast<double>(r.trace.size());
  CHECK(std::sqrt(sum_sq[0] / n) == Approx(1e-3).epsilon(0.1));  // each channel's own sigma
  CHECK(std::sqrt(sum_sq[1] / n) == Approx(5e-3).epsilon(0.1));
}
