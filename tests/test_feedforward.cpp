// The open-loop feedforward baseline (control/feedforward.hpp): on the nominal plant it
// flies the eq. (10) prediction, converging at the order of its torque interpolation;
// on a perturbed plant nothing corrects the drift, which feedback (the TVLQR) does.
#include <catch2/catch.hpp>

#include <algorithm>

#include "swingup/io/config.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
double deviation_at_switch(const Config& cfg, const PlantParams& plant, const std::string& swing_up, double rate_hz) {
  PipelineSpec spec = cfg.pipeline;
  spec.swing_up = swing_up;
  ClosedLoopOptions o = cfg.closed_loop;
  o.rate_hz = rate_hz;
  return simulate_closed_loop(plant, design_pipeline(cfg, spec, cfg.trajectory), cfg.problem.x0, o)
      .metrics.deviation_from_prediction_l1;
}
}  // namespace

TEST_CASE("On the nominal plant the feedforward flies the eq. (10) prediction, second order in its grid",
          "[controllers][feedforward]") {
  // Continuous controller: the torque is the nominal's, linearly interpolated between
  // grid points, so the error in the torque (and in the state it drives) falls as the
  // grid step squared: 4x finer, about 16x smaller. Open loop, the unstable passive
  // dynamics amplify that error (0.53 at t_s on the 1 ms grid, where the TVLQR's
  // feedback keeps 1e-4), but by the same factor at every grid step.
  Config cfg = test::case2_eq6();
  auto deviation = [&](double grid) {
    cfg.controllers.of<Feedforward>().grid_step = grid;
    return deviation_at_switch(cfg, cfg.problem.plant, Feedforward::name, 0.0);
  };
  const double coarse = deviation(1e-3), fine = deviation(2.5e-4);
  INFO("deviation " << coarse << " (1 ms grid), " << fine << " (0.25 ms grid)");
  // Second order: 16x (measured 16.8). First order would give 4x, a held (not
  // interpolated) torque 4x as well; 8x to 32x admits only the second order.
  CHECK(fine < coarse / 8.0);
  CHECK(fine > coarse / 32.0);
}

TEST_CASE("On a perturbed plant the feedforward drifts where feedback holds the nominal", "[controllers][feedforward]") {
  // 2 % more mass on link 2: the feedforward's torque is no longer the plant's inverse
  // dynamics and nothing corrects it, while the TVLQR's feedback holds the state near
  // the nominal. Measured at 1 kHz: 72 against 0.077 (940x); 5x asks only that the
  // feedback acts.
  const Config cfg = test::case2_eq6();
  PlantParams plant = cfg.problem.plant;
  plant.m(1) *= 1.02;
  const double ff = deviation_at_switch(cfg, plant, Feedforward::name, 1000.0);
  const double tv = deviation_at_switch(cfg, plant, Tvlqr::name, 1000.0);
  INFO("feedforward " << ff << ", TVLQR " << tv);
  CHECK(ff > 5.0 * tv);
}

TEST_CASE("The feedforward is registered as a swing-up stage with its own table", "[controllers][feedforward]") {
  const auto up = controller_names(kSwingUp), bal = controller_names(kBalance);
  CHECK(std::count(up.begin(), up.end(), Feedforward::name) == 1);
  CHECK(std::count(bal.begin(), bal.end(), Feedforward::name) == 0);
  const std::string bad = std::string(SWINGUP_SOURCE_DIR) + "/tests/data/bad/feedforward_grid.toml";
  try {
    load_config(bad);
    FAIL("a grid step of 1 s was accepted");
  } catch (const ConfigError& e) {
    CHECK(e.key == "feedforward.grid_step");
    CHECK(std::string(e.what()).find(bad) != std::string::npos);
  }
}
