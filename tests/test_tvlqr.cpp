// Time-varying LQR: the Riccati ODE, the gain schedule, and the closed loop.
#include <catch2/catch.hpp>

#include "swingup/simulation/closed_loop.hpp"
#include "swingup/io/config.hpp"
#include "swingup/control/lqr.hpp"
#include "swingup/control/tvlqr.hpp"
#include "sweep_config.hpp"
#include "test_util.hpp"
#include "trial.hpp"

using namespace swingup;

namespace {
Config case_cfg(int n) { return load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case" + std::to_string(n) + ".toml"); }
}  // namespace
using swingup::test::case2_eq6;

TEST_CASE("The Riccati ODE converges to the stationary solution on a long horizon", "[tvlqr]") {
  const PlantCoefficients c = coefficients(PlantParams{});
  const Linearisation lin = linearise_at_equilibrium(c, Vec3::Zero());
  const auto ab = [&lin](double, Mat6& A, Vec6& B) {
    A = lin.A;
    B = lin.B;
  };
  const Mat6 Q = (Vec6() << 100, 100, 100, 1, 1, 1).finished().asDiagonal();
  const double R = 0.1;
  const CareSolution care = solve_care(lin.A, lin.B, Q, Eigen::MatrixXd::Constant(1, 1, R));
  IntegratorOptions opt{1e-10, 1e-10, ErkMethod::DormandPrince45, 10000000};
  // From P(tf) = 0, 5 s back: the slowest closed-loop mode (3.8 1/s or faster) has decayed.
  const GainSchedule g = solve_riccati_backward(ab, Q, R, Mat6::Zero(), 5.0, 1e-2, opt);
  CHECK((g.P.front() - care.P).norm() / care.P.norm() < 1e-6);
  CHECK((g.K.front() - Row6(care.K)).norm() / care.K.norm() < 1e-6);
  // ... and near tf it is still far from it (the test is not trivially true).
  CHECK((g.P.back() - care.P).norm() / care.P.norm() > 0.5);
}

TEST_CASE("The gain schedule interpolates continuously and hits its grid values", "[tvlqr]") {
  const Config cfg = case_cfg(2);
  const Tvlqr tv = design_tvlqr(cfg.problem.plant, cfg.problem, cfg.trajectory, cfg.controllers.of<Tvlqr>());
  const GainSchedule& g = tv.schedule;
  REQUIRE(g.K.size() > 100);
  for (size_t k = 1; k + 1 < g.K.size(); k += 97) {
    const double t = g.t0 + k * g.dt;
    CHECK((g.gain(t) - g.K[k]).norm() <= 1e-9 * (1 + g.K[k].norm()));
    const double eps = 1e-9;
    CHECK((g.gain(t + eps) - g.gain(t - eps)).norm() <= 1e-6 * (1 + g.K[k].norm()));
    // Between grid points it lies between the neighbours' values (linear interpolation).
    const Row6 mid = g.gain(t + 0.5 * g.dt);
    CHECK((mid - 0.5 * (g.K[k] + g.K[k + 1])).norm() <= 1e-9 * (1 + g.K[k].norm()));
  }
  // The nominal it follows ends at the eq. (10) prediction.
  CHECK((tv.nominal.state(cfg.trajectory.ts) - tv.nominal.x.back()).norm() < 1e-12);
}

TEST_CASE("With a perfect model, the TVLQR reproduces the nominal trajectory", "[tvlqr]") {
  // Continuous controller: the remaining deviation is the interpolation of the nominal
  // torque (linear) between grid points, second order in the grid step. On eq. (6)
  // alone: the shipped nominal's terminal correction is more aggressive (396 N m), and
  // its 1 ms grid leaves 4.9e-3 (0.25 ms: 3.2e-4, the same second order).
  Config cfg = case2_eq6();
  cfg.pipeline.swing_up = Tvlqr::name;
  ClosedLoopOptions o = cfg.closed_loop;
  o.rate_hz = 0;
  auto deviation = [&](double grid) {
    cfg.controllers.of<Tvlqr>().grid_step = grid;
    return simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg), cfg.problem.x0, o)
        .metrics.deviation_from_prediction_l1;
  };
  const double coarse = deviation(1e-3), fine = deviation(2.5e-4);
  INFO("deviation " << coarse << " (1 ms grid), " << fine << " (0.25 ms grid)");
  CHECK(coarse < 1e-3);       // measured 1.2e-4
  CHECK(fine < coarse / 4.0);  // second order: about 16x
}

TEST_CASE("On perturbed plants the TVLQR succeeds where NFTSMC + LQR fails", "[tvlqr][regression]") {
  // The shipped case-2 nominal ends at the upright (f = 4e-8, terminal correction).
  // Measured with 100 plants per pipeline at +-5 % mass and inertia, 1 kHz: TVLQR 100/100
  // (Wilson 95 % interval [0.963, 1]), NFTSMC + LQR 1/100 ([0.002, 0.054]); the median
  // drift |x(t_s) - x_pred(t_s)|_1 is where they part. On these 12 plants the test asks
  // for at least 10 TVLQR successes, at most 3 NFTSMC ones (each far inside what those
  // intervals allow), and the TVLQR's median drift below half of NFTSMC's.
  const std::string path = std::string(SWINGUP_SOURCE_DIR) + "/tests/data/tvlqr_sweep.toml";
  const mc::SweepConfig s = mc::load_sweep_config(path);
  const std::vector<mc::Cell> cells = mc::enumerate_cells(s);
  std::vector<double> dev[2];
  int successes[2] = {0, 0};
  for (const mc::Cell& c : cells) {
    if (s.levels[c.level_index] != 5.0) continue;
    const int which = s.pipelines[c.pipeline] == Tvlqr::name ? 1 : 0;
    for (int t = 0; t < s.trials; ++t) {
      const nlohmann::json row = mc::run_trial(s, c, t, 1);
      dev[which].push_back(row["metrics"]["deviation_from_prediction_l1"].get<double>());
      successes[which] += row["success"].get<bool>() ? 1 : 0;
    }
  }
  REQUIRE(dev[0].size() == 12);
  REQUIRE(dev[1].size() == 12);
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  INFO("NFTSMC " << median(dev[0]) << " (" << successes[0] << "/12), TVLQR " << median(dev[1]) << " ("
                  << successes[1] << "/12)");
  CHECK(successes[1] >= 10);
  CHECK(successes[0] <= 3);
  CHECK(2.0 * median(dev[1]) < median(dev[0]));
}
