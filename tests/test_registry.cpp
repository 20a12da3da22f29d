// Every registered controller (control/registry.hpp), in every stage it can fill, on every
// plant it supports (the APP's three torque-limited cases and case 2 without a limit; the
// chains fly their own TVLQR, montecarlo/chain_sweep.hpp): the commanded torque is finite
// at every sample, the plant never receives more than the actuator's limit, a design shared
// by const reference gives the same run twice, a run on another plant in between leaves no
// trace in the next (no hidden state), a fresh design equals the shared one, and a bad
// table of the controller is refused naming it. Per-run data (control/controller.hpp):
// fresh data gives the same commands every time, data carried from one run into the next
// changes a stateful law's commands (so each run must make its own, as the closed loop
// does), and a law with data is refused in a continuous loop.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "swingup/control/registry.hpp"
#include "swingup/io/config.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "sweep_config.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

// The spec that puts `name` in `stage` and the case's own choice in the other.
PipelineSpec spec_with(const Config& cfg, const std::string& name, Stage stage) {
  PipelineSpec s = cfg.pipeline;
  (stage == kSwingUp ? s.swing_up : s.balance) = name;
  return s;
}

bool same_run(const ClosedLoopResult& a, const ClosedLoopResult& b) {
  if (a.trace.size() != b.trace.size()) return false;
  for (size_t k = 0; k < a.trace.size(); ++k)
    if (a.trace[k].x != b.trace[k].x || a.trace[k].tau != b.trace[k].tau || a.trace[k].applied != b.trace[k].applied) return false;
  return a.metrics.success == b.metrics.success;
}

std::string temp_config(const std::string& text) { return swingup::test::write_temp("case.toml", text); }
}  // namespace

TEST_CASE("Registry: every controller, every stage, every APP case: finite, limited, repeatable", "[registry]") {
  const std::vector<std::string> cases = {"configs/limited/case1.toml", "configs/limited/case2.toml", "configs/limited/case3.toml",
                                          "configs/unlimited/case2.toml"};
  int runs = 0;
  for (const ControllerInfo& info : registered_controllers())
    for (Stage stage : {kSwingUp, kBalance}) {
      if (!(info.stages & stage)) continue;
      for (const std::string& file : cases) {
        const Config cfg = load_config(src(file));
        INFO(info.name << (stage == kSwingUp ? " (swing-up)" : " (balance)") << " on " << file);
        const Pipeline shared = design_pipeline(cfg, spec_with(cfg, info.name, stage), cfg.trajectory);
        const ClosedLoopOptions o = swingup::test::traced(cfg.closed_loop);
        const double limit = o.actuator.torque_limit > 0 ? o.actuator.torque_limit : INFINITY;
        const ClosedLoopResult first = simulate_closed_loop(cfg.problem.plant, shared, cfg.problem.x0, o);
        REQUIRE(!first.trace.empty());
        bool finite = true, limited = true;
        for (const TraceRow& r : first.trace) {
          finite = finite && std::isfinite(r.tau) && std::isfinite(r.applied);
          limited = limited && std::abs(r.applied) <= limit + 1e-9;
        }
        CHECK(finite);
        CHECK(limited);
        // Another plant in between (masses +5 %), then the first again: the same run.
        PlantParams other = cfg.problem.plant;
        other.m *= 1.05;
        (void)simulate_closed_loop(other, shared, cfg.problem.x0, o);
        CHECK(same_run(first, simulate_closed_loop(cfg.problem.plant, shared, cfg.problem.x0, o)));
        const Pipeline fresh = design_pipeline(cfg, spec_with(cfg, info.name, stage), cfg.trajectory);
        CHECK(same_run(first, simulate_closed_loop(cfg.problem.plant, fresh, cfg.problem.x0, o)));
        ++runs;
      }
    }
  CHECK(runs >= 4 * static_cast<int>(registered_controllers().size()));
}

TEST_CASE("Registry: a bad table of any controller is refused naming the controller's key", "[registry]") {
  for (const ControllerInfo& info : registered_controllers()) {
    INFO(info.name);
    for (const std::string& body : {std::string("[") + info.name + "]\nno_such_key = 1\n", info.name + " = 3\n"}) {
      const std::string path = temp_config("include = \"" + src("configs/case2.toml") + "\"\n" + body);
      try {
        load_config(path);
        FAIL("accepted: " << body);
      } catch (const ConfigError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find(path) != std::string::npos);
        CHECK(what.find(info.name) != std::string::npos);
      }
      swingup::test::remove_temp(path);
    }
  }
}

namespace {
// The commands of `c` along the first `n` samples of a recorded run, with `d` as its data.
std::vector<double> commands(const AnyController& c, AnyControllerData& d, const ClosedLoopResult& run, size_t n, double h) {
  std::vector<double> out;
  for (size_t k = 0; k < n && k < run.trace.size(); ++k) out.push_back(command(c, d, run.trace[k].t, run.trace[k].x, h).tau);
  return out;
}
}  // namespace

TEST_CASE("Registry: per-run data, fresh each run, is the only state a controller keeps", "[registry]") {
  const Config cfg = load_config(src("configs/unlimited/case2.toml"));
  REQUIRE(cfg.closed_loop.rate_hz > 0);
  const double h = 1.0 / cfg.closed_loop.rate_hz;
  int stateful = 0;
  for (const ControllerInfo& info : registered_controllers())
    for (Stage stage : {kSwingUp, kBalance}) {
      if (!(info.stages & stage)) continue;
      INFO(info.name << (stage == kSwingUp ? " (swing-up)" : " (balance)"));
      const Pipeline p = design_pipeline(cfg, spec_with(cfg, info.name, stage), cfg.trajectory);
      const AnyController& c = stage == kSwingUp ? p.swing_up : p.balance;
      CHECK(keeps_state(c) == info.keeps_state);
      CHECK(keeps_state(c) == controller_keeps_state(info.name));
      const ClosedLoopResult run = simulate_closed_loop(cfg.problem.plant, p, cfg.problem.x0, swingup::test::traced(cfg.closed_loop));
      const size_t n = 400;  // the first 0.4 s of the swing-up
      AnyControllerData a = make_data(c), b = make_data(c);
      const std::vector<double> first = commands(c, a, run, n, h);
      REQUIRE(first.size() == n);
      for (double tau : first) CHECK(std::isfinite(tau));
      CHECK(commands(c, b, run, n, h) == first);  // fresh data: the same commands
      // Data carried on from that run into the next: a stateful law starts elsewhere.
      const std::vector<double> reused = commands(c, a, run, n, h);
      if (info.keeps_state) {
        ++stateful;
        CHECK(reused != first);
        AnyControllerData fresh = make_data(c);
        CHECK(commands(c, fresh, run, n, h) == first);
        // A digital loop only: the continuous one would call the law inside the
        // integrator's right-hand side, at times that are not samples.
        ClosedLoopOptions continuous = cfg.closed_loop;
        continuous.rate_hz = 0;
        CHECK_THROWS_AS(simulate_closed_loop(cfg.problem.plant, p, cfg.problem.x0, continuous), InvalidOption);
      } else {
        CHECK(reused == first);
      }
    }
  CHECK(stateful >= 1);  // the split is exercised by at least one registered law
}

TEST_CASE("Registry: a stateful controller in a continuous case or sweep is refused at the config", "[registry]") {
  for (const ControllerInfo& info : registered_controllers()) {
    if (!info.keeps_state) continue;
    INFO(info.name);
    const std::string path = temp_config("include = \"" + src("configs/unlimited/case2.toml") + "\"\n[simulation]\ncontroller = \"" +
                                         info.name + "\"\nrate_hz = 0\n");
    try {
      load_config(path);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK(std::string(e.what()).find("simulation.controller") != std::string::npos);
    }
    swingup::test::remove_temp(path);
    const std::string sweep = swingup::test::write_temp("sweep.toml", "[sweep]\ntrials = 1\nlevels = [0]\nrate_hz = 0\ncases = [\"" +
                                                                      src("configs/unlimited/case2.toml") + "\"]\npipelines = [\"" +
                                                                      info.name + "\"]\n");
    try {
      swingup::mc::load_sweep_config(sweep);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK(std::string(e.what()).find("sweep.pipelines") != std::string::npos);
    }
    swingup::test::remove_temp(sweep);
  }
}
