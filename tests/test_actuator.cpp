// The actuator of joint 1 (model/actuator.hpp, docs/controllers.md 'The actuator'):
// the plant receives the command after noise, delay and lag, saturated at
// [actuator] torque_limit and slewing at most rate_limit; the command is not clamped.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "swingup/io/config.hpp"
#include "swingup/model/actuator.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "sweep_config.hpp"
#include "trial.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }
ClosedLoopResult run(const Config& cfg, const ClosedLoopOptions& o) {
  return simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg), cfg.problem.x0, swingup::test::traced(o));
}
double max_abs(const std::vector<TraceRow>& tr, double TraceRow::*f) {
  double m = 0;
  for (const TraceRow& r : tr) m = std::max(m, std::abs(r.*f));
  return m;
}
}  // namespace

TEST_CASE("One interval of the actuator: slew, lag and limit in closed form", "[actuator]") {
  // Lag 10 ms toward 500 N m from 0 asks for 5e4 N m/s; the rate limit 1e4 N m/s slews
  // until |h - u| = R lag = 100 N m, which is past the 186 N m limit: the output ramps
  // straight to the limit (at 18.6 ms) and rests there.
  ActuatorSegment a;
  const ActuatorParams p{186.0, 1e4};
  a.start(1.0, 0.0, 500.0, 0.01, p);
  REQUIRE(a.kinks() == 1);
  CHECK(a.kink(0) == Approx(1.0186).epsilon(1e-12));
  CHECK(a.at(1.005) == Approx(50.0).epsilon(1e-12));
  CHECK(a.at(1.5) == 186.0);
  // Without the limit: slew to u = 400 (at 40 ms), then the lag's exponential, C1 there.
  a.start(1.0, 0.0, 500.0, 0.01, {0.0, 1e4});
  REQUIRE(a.kinks() == 1);
  const double t1 = a.kink(0);
  CHECK(t1 == Approx(1.04).epsilon(1e-12));
  const double h = 1e-7;  // slope by central differences either side of t1: R, to O(h)
  CHECK((a.at(t1 + h) - a.at(t1)) / h == Approx(1e4).epsilon(1e-4));
  CHECK((a.at(t1) - a.at(t1 - h)) / h == Approx(1e4).epsilon(1e-4));
  CHECK(a.at(t1 + 0.01) == Approx(500.0 - 100.0 * std::exp(-1.0)).epsilon(1e-12));
  // Lag alone toward a command beyond the limit reaches the limit in finite time and
  // stays (no windup): 500 + (0 - 500) e^(-t/lag) = 186 at t = lag ln(500 / 314).
  a.start(0.0, 0.0, 500.0, 0.01, {186.0, 0.0});
  REQUIRE(a.kinks() == 1);
  CHECK(a.kink(0) == Approx(0.01 * std::log(500.0 / 314.0)).epsilon(1e-12));
  CHECK(a.at(1.0) == 186.0);
  // The slope never exceeds the rate limit anywhere in the interval.
  a.start(0.0, -150.0, 320.0, 0.003, {186.0, 2e4});
  double worst = 0;
  for (int k = 0; k < 1000; ++k) worst = std::max(worst, std::abs(a.at((k + 1) * 1e-5) - a.at(k * 1e-5)) / 1e-5);
  CHECK(worst <= 2e4 * (1 + 1e-9));
}

TEST_CASE("Below the nominal's peak the plant never receives more than the limit; the command does", "[actuator]") {
  // Case 2's shipped nominal needs 396 N m (configs/case2.toml); its [actuator] allows
  // 186. With torque noise (sigma 5 N m) and a 2 ms lag on top, the command runs past
  // the limit and so would a noisy or lagged command clamped before the actuator.
  const Config cfg = load_config(src("configs/case2.toml"));
  REQUIRE(cfg.closed_loop.actuator.torque_limit == 186.0);
  ClosedLoopOptions o = cfg.closed_loop;
  o.imperfections.torque_noise = 5.0;
  o.imperfections.lag = 0.002;
  o.imperfections.noise = CounterRng{1, 2};
  const ClosedLoopResult r = run(cfg, o);
  INFO("command " << max_abs(r.trace, &TraceRow::tau) << ", applied " << max_abs(r.trace, &TraceRow::applied));
  CHECK(max_abs(r.trace, &TraceRow::applied) <= 186.0);  // exactly: the output rests at +-limit
  CHECK(max_abs(r.trace, &TraceRow::tau) > 186.0 * 1.5);
  CHECK(r.metrics.max_applied_torque == max_abs(r.trace, &TraceRow::applied));
  CHECK(r.metrics.saturated_fraction > 0.01);
  CHECK(r.metrics.saturated_fraction <= 1.0);
  // With the limit off nothing is ever at it, and without lag or noise the plant
  // receives the command itself.
  ClosedLoopOptions off = cfg.closed_loop;
  off.actuator.torque_limit = 0;
  const ClosedLoopResult u = run(cfg, off);
  CHECK(u.metrics.saturated_fraction == 0.0);
  for (const TraceRow& row : u.trace) REQUIRE(row.applied == row.tau);
  CHECK(u.metrics.max_applied_torque > 186.0 * 2);
}

TEST_CASE("With a rate limit consecutive applied torques differ by at most rate_limit / rate_hz", "[actuator]") {
  // 2e4 N m/s at 1 kHz: 20 N m per sample, where the unlimited command of case 2 jumps by
  // up to hundreds. Rounding: the ramp is u0 + R (t - t0), a few ulps of 186 N m.
  Config cfg = load_config(src("configs/case2.toml"));
  ClosedLoopOptions o = cfg.closed_loop;
  o.actuator.rate_limit = 2e4;
  const double step = o.actuator.rate_limit / o.rate_hz;
  const ClosedLoopResult r = run(cfg, o);
  double worst = 0, worst_command = 0;
  for (size_t k = 1; k < r.trace.size(); ++k) {
    worst = std::max(worst, std::abs(r.trace[k].applied - r.trace[k - 1].applied));
    worst_command = std::max(worst_command, std::abs(r.trace[k].tau - r.trace[k - 1].tau));
  }
  INFO("largest step: applied " << worst << ", command " << worst_command << " N m; bound " << step);
  CHECK(worst <= step + 1e-9);
  CHECK(worst > 0.99 * step);           // the limit was reached, not merely respected
  CHECK(worst_command > 2 * step);      // and the command asked for more
  CHECK(max_abs(r.trace, &TraceRow::applied) <= 186.0);
}

TEST_CASE("Across the slew's ends the integration keeps its tolerance", "[actuator]") {
  // The balance canary at 1e3 N m/s (1 N m per sample: the slew binds at the start) still
  // balances. Case 2 saturated is chaotic, so accuracy is judged here, on a stable loop:
  // the trace at rtol = atol = 1e-8 against 1e-12 differs by 2.1e-11 (measured) with the
  // restarts at the actuator's piece ends (actuator.hpp); the bound is 1e-9.
  const Config cfg = load_config(src("configs/balance.toml"));
  ClosedLoopOptions o = cfg.closed_loop;
  o.actuator.rate_limit = 1e3;
  const ClosedLoopResult r = run(cfg, o);
  CHECK(r.metrics.success);
  int slewing = 0;
  for (size_t k = 1; k < r.trace.size(); ++k) slewing += std::abs(r.trace[k].applied - r.trace[k - 1].applied) > 0.999;
  CHECK(slewing > 10);  // measured 31
  ClosedLoopOptions tight = o;
  tight.integrator.rtol = tight.integrator.atol = 1e-12;
  const ClosedLoopResult t = run(cfg, tight);
  REQUIRE(t.trace.size() == r.trace.size());
  double diff = 0;
  for (size_t k = 0; k < r.trace.size(); ++k) diff = std::max(diff, (r.trace[k].x - t.trace[k].x).cwiseAbs().maxCoeff());
  CHECK(diff < 1e-9);
}

TEST_CASE("The balance canary balances with the default actuator, not with a weak one", "[actuator]") {
  // configs/balance.toml inherits case 2's [actuator] (186 N m); the LQR asks for 25 N m
  // at most from the 0.05 rad offset. At 5 N m it cannot hold the unstable pole.
  const Config cfg = load_config(src("configs/balance.toml"));
  REQUIRE(cfg.closed_loop.actuator.torque_limit == 186.0);
  const ClosedLoopResult r = run(cfg, cfg.closed_loop);
  CHECK(r.metrics.success);
  CHECK(r.metrics.saturated_fraction == 0.0);
  ClosedLoopOptions weak = cfg.closed_loop;
  weak.actuator.torque_limit = 5.0;
  const ClosedLoopResult w = run(cfg, weak);
  CHECK_FALSE(w.metrics.success);
  CHECK(w.metrics.saturated_fraction > 0.0);
}

TEST_CASE("A continuous controller saturates in the right-hand side and refuses a rate limit", "[actuator]") {
  Config cfg = load_config(src("configs/case2.toml"));
  ClosedLoopOptions o = cfg.closed_loop;
  o.rate_hz = 0;
  const ClosedLoopResult r = run(cfg, o);
  CHECK(max_abs(r.trace, &TraceRow::applied) <= 186.0);
  CHECK(r.metrics.saturated_fraction > 0.0);
  o.actuator.rate_limit = 1e4;
  CHECK_THROWS_AS(run(cfg, o), std::invalid_argument);
}

TEST_CASE("The torque_limit group draws limits with the configured spread", "[actuator][montecarlo]") {
  // tests/data/torque_limit_sweep.toml: spread 0.5 at level 100 %, case limits 186 and
  // 100 N m. Uniform: the limit is 186 (1 + 0.5 u), u on [-1, 1], sd 0.5 / sqrt 3 of it;
  // with 2000 draws the sd's relative standard error is 1 %, the tolerance 5 of them.
  const mc::SweepConfig s = mc::load_sweep_config(src("tests/data/torque_limit_sweep.toml"));
  const std::vector<mc::Cell> cells = mc::enumerate_cells(s);
  const auto cell = std::find_if(cells.begin(), cells.end(), [&](const mc::Cell& c) {
    return s.levels[c.level_index] == 100.0 && s.cases[c.case_index].name == "case2";
  });
  REQUIRE(cell != cells.end());
  std::vector<double> rel;
  for (int t = 0; t < 2000; ++t) {
    const mc::TrialDraw d = mc::draw_trial(s, *cell, t, 5);
    REQUIRE(d.sampled["torque_limit"].get<double>() == d.torque_limit);
    rel.push_back(d.torque_limit / 186.0 - 1.0);
  }
  double mean = 0, ss = 0;
  for (double x : rel) mean += x / rel.size();
  for (double x : rel) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / (rel.size() - 1)), want = 0.5 / std::sqrt(3.0);
  CHECK(std::abs(sd / want - 1.0) < 0.05);
  CHECK(*std::max_element(rel.begin(), rel.end()) <= 0.5 * (1 + 1e-12));
  CHECK(*std::min_element(rel.begin(), rel.end()) >= -0.5 * (1 + 1e-12));
  CHECK(*std::max_element(rel.begin(), rel.end()) > 0.49);
  // Level 0 keeps the case's limit, and a trial runs with the limit it drew.
  const mc::Cell& zero = cells[0];
  REQUIRE(s.levels[zero.level_index] == 0.0);
  CHECK(mc::draw_trial(s, zero, 0, 5).torque_limit == mc::torque_limit_of(s, s.cases[zero.case_index]));
  const nlohmann::json row = mc::run_trial(s, *cell, 0, 5);
  CHECK(row["metrics"]["max_applied_torque"].get<double>() <= row["sampled"]["torque_limit"].get<double>());
}

TEST_CASE("A sweep's torque_limit overrides every case's, 0 turns it off", "[actuator][montecarlo]") {
  mc::SweepConfig s = mc::load_sweep_config(src("tests/data/torque_limit_sweep.toml"));
  REQUIRE(s.torque_limit == -1.0);
  for (const Config& c : s.cases) CHECK(mc::torque_limit_of(s, c) == c.closed_loop.actuator.torque_limit);
  s.torque_limit = 0;
  for (const Config& c : s.cases) CHECK(mc::torque_limit_of(s, c) == 0.0);
  s.torque_limit = 50;
  for (const Config& c : s.cases) CHECK(mc::torque_limit_of(s, c) == 50.0);
  const mc::SweepConfig off = mc::load_sweep_config(src("tests/data/tvlqr_sweep.toml"));
  CHECK(off.torque_limit == 0.0);
}

TEST_CASE("The actuator's mean output over a span is the integral of its output", "[actuator]") {
  // Lag only, lag into the limit, and a rate limit with a lag (slew, then exponential):
  // the closed-form mean against the midpoint rule on 200,000 points.
  struct Case {
    double u0, command, lag, limit, rate;
  };
  for (const Case& c : {Case{0.0, 5.0, 0.01, 0.0, 0.0}, Case{-2.0, 50.0, 0.02, 6.0, 0.0}, Case{1.0, -30.0, 0.005, 10.0, 2000.0}}) {
    ActuatorParams a;
    a.torque_limit = c.limit, a.rate_limit = c.rate;
    ActuatorSegment s;
    s.start(0.0, c.u0, c.command, c.lag, a);
    for (const auto& [t0, t1] : {std::pair<double, double>{0.0, 1e-3}, {0.0, 0.05}, {0.003, 0.04}}) {
      const int n = 200000;
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += s.at(t0 + (i + 0.5) * (t1 - t0) / n);
      INFO("u0 " << c.u0 << ", command " << c.command << ", lag " << c.lag << ", span [" << t0 << ", " << t1 << "]");
      CHECK(s.mean(t0, t1) == Approx(sum / n).epsilon(1e-7).margin(1e-9));
    }
  }
}

TEST_CASE("The actuator's mean reaches back before its first piece as its output does", "[actuator]") {
  ActuatorParams a;
  ActuatorSegment s;
  s.start(1.0, 0.0, 2.0, 0.1, a);  // from 0 toward 2 N m with a 0.1 s lag, starting at t = 1 s
  // Before t = 1 the output is the first piece continued backwards (at()); the mean agrees.
  const int n = 100000;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += s.at(0.9 + (i + 0.5) * 0.2 / n);
  CHECK(s.mean(0.9, 1.1) == Approx(sum / n).epsilon(1e-7));
}
