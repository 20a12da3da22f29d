// Options structs carry one set of defaults and one check (validate(): struct, field, value,
// range), which the TOML readers, the command line and the library entry points all call:
// the defaults pass, each field out of its range is named, an entry point refuses before it
// works, and the case reader turns the check into the key that set the field.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>

#include "roa.hpp"
#include "swingup/control/chain_lqr.hpp"
#include "swingup/control/robust_nominal.hpp"
#include "swingup/control/registry.hpp"
#include "swingup/io/config.hpp"
#include "swingup/optimisation/chain_collocation.hpp"
#include "swingup/optimisation/collocation.hpp"
#include "swingup/optimisation/trajectory_optimizer.hpp"
#include "swingup/simulation/chain_balance.hpp"
#include "swingup/simulation/chain_flight.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

using swingup::test::refused;

std::string temp_config(const std::string& text) { return swingup::test::write_temp("case.toml", text); }
}  // namespace

TEST_CASE("Options: every struct's defaults pass its own check", "[options]") {
  CHECK_NOTHROW(ClosedLoopOptions{}.validate());
  CHECK_NOTHROW(CollocationOptions{}.validate());
  CHECK_NOTHROW(collocation::SolveOptions{}.validate());
  CHECK_NOTHROW(ChainCollocationOptions{}.validate());
  CHECK_NOTHROW(ChainFlightOptions{}.validate());
  CHECK_NOTHROW(ChainBalanceOptions{}.validate());
  CHECK_NOTHROW(ChainLqrWeights{}.validate());
  // ... and so do the shipped cases' (read through the same check).
  for (const char* c : {"configs/case1.toml", "configs/case2.toml", "configs/limited/case3.toml", "configs/balance.toml"})
    CHECK_NOTHROW(load_config(src(c)).closed_loop.validate());
}

TEST_CASE("Options: ClosedLoopOptions names the field out of its range", "[options]") {
  using O = ClosedLoopOptions;
  const O base;
  refused<O>(base, "rate_hz", [](O& o) { o.rate_hz = -1; });
  refused<O>(base, "rate_hz", [](O& o) { o.rate_hz = NAN; });
  refused<O>(base, "t_after", [](O& o) { o.t_after = 0; });
  refused<O>(base, "success_window", [](O& o) { o.success_window = o.t_after + 1; });
  refused<O>(base, "region_q", [](O& o) { o.region_q = 0; });
  refused<O>(base, "steps_per_sample", [](O& o) { o.steps_per_sample = 65; });
  refused<O>(base, "balance_steps_per_sample", [](O& o) { o.balance_steps_per_sample = 0; });
  refused<O>(base, "integrator.rtol", [](O& o) { o.integrator.rtol = 1; });
  refused<O>(base, "actuator.torque_limit", [](O& o) { o.actuator.torque_limit = -1; });
  refused<O>(base, "actuator.rate_limit", [](O& o) { o.rate_hz = 0, o.actuator.rate_limit = 100; });
  refused<O>(base, "imperfections.q_noise", [](O& o) { o.rate_hz = 0, o.imperfections.q_noise = 0.01; });
  refused<O>(base, "imperfections.lag", [](O& o) { o.imperfections.lag = -1; });
  refused<O>(base, "imperfections.delay_samples", [](O& o) { o.imperfections.delay_samples = -1; });
  refused<O>(base, "imperfections.coulomb_width", [](O& o) { o.imperfections.coulomb_width = 0; });
}

TEST_CASE("Options: the library's entry points refuse bad options before any work", "[options]") {
  const Config cfg = load_config(src("configs/case2.toml"));
  ClosedLoopOptions o = cfg.closed_loop;
  o.success_tolerance = -1;
  CHECK_THROWS_AS(simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg), cfg.problem.x0, o), InvalidOption);
  CollocationOptions co;
  co.steps = 0;
  const Samples6 guess = guess_from_trajectory(cfg.problem, cfg.trajectory, 100);
  CHECK_THROWS_AS(collocate_swing_up(cfg.problem, guess, co), InvalidOption);
  co = CollocationOptions{};
  co.solver.max_seconds = 0;
  try {
    collocate_swing_up(cfg.problem, guess, co);
    FAIL("accepted");
  } catch (const InvalidOption& e) {
    CHECK(e.structure == "CollocationOptions");
    CHECK(e.field == "solver.max_seconds");
  }
}

TEST_CASE("Options: the case reader reports the check as the key that set the field", "[options]") {
  struct Bad {
    std::string text, key;
  };
  const std::vector<Bad> bad = {
      {"[simulation]\nt_after = 2.0\nsuccess_window = 3.0\n", "simulation.success_window"},
      {"[simulation]\nrtol = 0.5\n", "simulation.rtol"},
      {"[simulation]\nrate_hz = 2e7\n", "simulation.rate_hz"},
      {"[simulation]\nbalance_steps_per_sample = 100\n", "simulation.balance_steps_per_sample"},
      {"[actuator]\ntorque_limit = -5\n", "actuator.torque_limit"},
  };
  for (const Bad& b : bad) {
    INFO(b.text);
    const std::string path = temp_config("include = \"" + src("configs/case2.toml") + "\"\n" + b.text);
    try {
      load_config(path);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find("'" + b.key + "'") != std::string::npos);
    }
    swingup::test::remove_temp(path);
  }
}

TEST_CASE("Options: the optimiser's and the integrators' checks, from the library and from the reader", "[options]") {
  CHECK_NOTHROW(OptimizerOptions{}.validate());
  CHECK_NOTHROW(IntegratorOptions{}.validate());
  using O = OptimizerOptions;
  const O base;
  refused<O>(base, "ide.np", [](O& o) { o.ide.np = 2; });
  refused<O>(base, "ide.F0", [](O& o) { o.ide.F0 = NAN; });
  refused<O>(base, "lm.max_iterations", [](O& o) { o.lm.max_iterations = 0; });
  refused<O>(base, "bounds.s_max", [](O& o) { o.bounds.s_max = o.bounds.s_min; });
  refused<O>(base, "correction_terms", [](O& o) { o.correction_terms = 3; });  // paper mode
  refused<O>(base, "shooting_segments", [](O& o) { o.robust_plants = 4, o.shooting_segments = 3; });
  refused<IntegratorOptions>(IntegratorOptions{}, "rtol", [](IntegratorOptions& o) { o.rtol = 0.5; });
  // The library entry point refuses before any work.
  const Config cfg = load_config(src("configs/case2.toml"));
  O o = cfg.optimizer;
  o.ide.gmax = 0;
  CHECK_THROWS_AS(optimise_trajectory(cfg.problem, cfg.integrator, cfg.verify_integrator, o), InvalidOption);
  // The reader names the key that set the field.
  for (const auto& [text, key] : {std::pair<std::string, std::string>{"[optimizer]\nnp = 2\n", "optimizer.np"},
                                  {"[optimizer]\nlm_iterations = 0\n", "optimizer.lm_iterations"},
                                  {"[optimizer]\ns_min = 2.0\n", "optimizer.s_max"},
                                  {"[integrator]\nverify_rtol = 1.0\n", "integrator.verify_rtol"}}) {
    const std::string path = temp_config("include = \"" + src("configs/case2.toml") + "\"\n" + text);
    try {
      load_config(path);
      FAIL("accepted: " << text);
    } catch (const ConfigError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find("'" + key + "'") != std::string::npos);
    }
    swingup::test::remove_temp(path);
  }
}

TEST_CASE("Options: the robust nominal's and the region of attraction's checks", "[options]") {
  CHECK_NOTHROW(RobustNominalOptions{}.validate());
  CHECK_NOTHROW(mc::RoaOptions{}.validate());
  refused<RobustNominalOptions>(RobustNominalOptions{}, "members", [](RobustNominalOptions& o) { o.members = 0; });
  refused<RobustNominalOptions>(RobustNominalOptions{}, "level", [](RobustNominalOptions& o) { o.level = NAN; });
  refused<mc::RoaOptions>(mc::RoaOptions{}, "radii", [](mc::RoaOptions& o) { o.radii.clear(); });
  refused<mc::RoaOptions>(mc::RoaOptions{}, "bisections", [](mc::RoaOptions& o) { o.bisections = 100; });
  // The entry point refuses before flying anything.
  mc::RoaOptions bad;
  bad.samples = 0;
  CHECK_THROWS_AS(mc::region_of_attraction({"q1"}, [](const std::vector<double>&) { return true; }, bad), InvalidOption);
}

TEST_CASE("Options: sensing and every controller's Params, from the struct, the reader and design", "[options]") {
  // Defaults pass (the APP's sensing at a 1 kHz loop, and at 0 Hz while inactive).
  CHECK_NOTHROW(SensingParams{}.validate(1000.0));
  CHECK_NOTHROW(SensingParams{}.validate(0.0));
  const auto sensing = [](const std::string& field, const std::function<void(SensingParams&)>& change, double rate = 1000.0) {
    SensingParams p;
    change(p);
    INFO(field);
    try {
      p.validate(rate);
      FAIL("accepted");
    } catch (const InvalidOption& e) {
      CHECK(e.field == field);
    }
  };
  sensing("sensor.counts_per_rev", [](SensingParams& p) { p.sensor.counts_per_rev(1) = 8; });
  sensing("sensor.counts_per_rev", [](SensingParams& p) { p.sensor.counts_per_rev(0) = 1000.5; });
  sensing("sensor.delay_samples", [](SensingParams& p) { p.sensor.delay_samples = kMaxSensorDelay + 1; });
  sensing("cutoff_hz", [](SensingParams& p) { p.cutoff_hz = 600; });  // above half of 1 kHz
  sensing("estimator", [](SensingParams& p) { p.estimator = EstimatorKind::Ekf; }, 0.0);  // continuous
  sensing("process_covariance", [](SensingParams& p) { p.process_covariance(0, 0) = -1; });
  sensing("measurement_covariance", [](SensingParams& p) { p.measurement_covariance(0, 1) = 1; });  // not symmetric
  sensing("initial_std", [](SensingParams& p) { p.initial_std(4) = 0; });
  CHECK_THROWS_AS(design_estimator([] { SensingParams p; p.estimator = EstimatorKind::Differences; p.cutoff_hz = 900; return p; }(),
                                   PlantCoefficients{}, Vec6::Zero(), 1000.0, 0.0),
                  InvalidOption);

  CHECK_NOTHROW(NftsmcParams{}.validate());
  CHECK_NOTHROW(SmcParams{}.validate());
  CHECK_NOTHROW(SuperTwistingParams{}.validate());
  CHECK_NOTHROW(TvlqrParams{}.validate());
  CHECK_NOTHROW(FeedforwardParams{}.validate());
  CHECK_NOTHROW(LqrParams{}.validate());
  refused<NftsmcParams>({}, "r2", [](NftsmcParams& p) { p.r2 = 2.0; });
  refused<NftsmcParams>({}, "r1", [](NftsmcParams& p) { p.r1 = 1.05; });  // below r2
  refused<NftsmcParams>({}, "delta", [](NftsmcParams& p) { p.delta = 0; });
  refused<SmcParams>({}, "eps3", [](SmcParams& p) { p.eps3 = -0.1; });
  refused<SmcParams>({}, "c", [](SmcParams& p) { p.c = NAN; });
  refused<SuperTwistingParams>({}, "k2", [](SuperTwistingParams& p) { p.k2 = -1; });
  refused<SuperTwistingParams>({}, "c", [](SuperTwistingParams& p) { p.c = 0; });
  refused<TvlqrParams>({}, "grid_step", [](TvlqrParams& p) { p.grid_step = 1.0; });
  refused<TvlqrParams>({}, "Q_diag", [](TvlqrParams& p) { p.Q_diag(3) = -1; });
  refused<FeedforwardParams>({}, "grid_step", [](FeedforwardParams& p) { p.grid_step = 0; });
  refused<LqrParams>({}, "R", [](LqrParams& p) { p.R = 0; });

  // design_controller checks what a library user built (no reader in between) ...
  const Config cfg = load_config(src("configs/unlimited/case2.toml"));
  ControllerSettings bad = cfg.controllers;
  bad.of<SmcController>().c = -1;
  const SwingUpReference ref = reference_of(cfg, cfg.trajectory);
  const DesignContext ctx{cfg.problem.plant, cfg.problem, ref};
  CHECK_THROWS_AS(design_controller(SmcController::name, kSwingUp, ctx, bad), InvalidOption);
  // ... and the reader names the key that set the field.
  const std::string path = temp_config("include = \"" + src("configs/case2.toml") + "\"\n[nftsmc]\nr1 = 1.05\n");
  try {
    load_config(path);
    FAIL("accepted");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("nftsmc.r1") != std::string::npos);
  }
  swingup::test::remove_temp(path);
}
