// Every registered controller (control/registry.hpp), in every stage it can fill, on every
// plant it supports (the APP's three torque-limited cases and case 2 without a limit; the
// chains fly their own TVLQR, montecarlo/chain_sweep.hpp): the commanded torque is finite
// at every sample, the plant never receives more than the actuator's limit, a design shared
// by const reference gives the same run twice, a run on another plant in between leaves no
// trace in the next (no hidden state), a fresh design equals the shared one, and a bad
// table of the controller is refused naming it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "swingup/control/registry.hpp"
#include "swingup/io/config.hpp"
#include "swingup/simulation/closed_loop.hpp"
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
