// Levenberg-Marquardt: quadratic convergence on a smooth zero-residual problem, and
// an improvement of f on a case-2 start point.
#include <catch2/catch.hpp>

#include "swingup/io/config.hpp"
#include "swingup/optimisation/levenberg_marquardt.hpp"
#include "swingup/optimisation/objective.hpp"
#include "swingup/optimisation/terminal_correction.hpp"
#include "swingup/optimisation/trajectory_optimizer.hpp"
#include "test_util.hpp"

using namespace swingup;

TEST_CASE("LM converges quadratically on a smooth zero-residual problem", "[lm]") {
  // Rosenbrock as residuals, plus a third coupled equation: root at (1, 1, 2).
  ResidualFn fn = [](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
    r.resize(3);
    r << 10 * (x(1) - x(0) * x(0)), 1 - x(0), x(2) - x(0) - x(1) * x(1) * x(1) * 0.5 - 0.5;
    return true;
  };
  LmOptions o;
  o.fd_relative_step = 1e-8;
  o.cost_tolerance = 1e-24;
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, -10), hi = Eigen::VectorXd::Constant(3, 10);
  const LmResult r = levenberg_marquardt(fn, Eigen::Vector3d(-1.2, 1.0, 0.0), 3, lo, hi, o);
  for (double c : r.cost_history) UNSCOPED_INFO("cost " << c);
  REQUIRE(r.cost < 1e-20);
  CHECK((r.x - Eigen::Vector3d(1, 1, 2)).norm() < 1e-9);
  // |r|_{k+1} <= C |r|_k^2 once |r| is small: cost ~ |r|^2 / 2.
  int quadratic_steps = 0;
  for (size_t k = 0; k + 1 < r.cost_history.size(); ++k) {
    const double rk = std::sqrt(2 * r.cost_history[k]), rk1 = std::sqrt(2 * r.cost_history[k + 1]);
    if (rk < 1e-2 && rk1 > 1e-13) {
      CHECK(rk1 <= 50.0 * rk * rk);
      ++quadratic_steps;
    }
  }
  CHECK(quadratic_steps >= 1);
}

TEST_CASE("LM lowers f from a case-2 start point", "[lm]") {
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  OptimizerOptions oo;
  const Bounds b = make_bounds(cfg.problem, oo);
  SwitchingObjective obj(cfg.problem, cfg.integrator, 2, 1);
  const TrajectoryParams start = swingup::test::smooth_vector();
  Eigen::VectorXd x0(8);
  pack(start, x0.data());
  ResidualFn fn = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) { return obj.residual(x.data(), 0, r); };
  LmOptions o;
  o.max_iterations = 30;
  const LmResult r = levenberg_marquardt(fn, x0, 6, Eigen::Map<const Eigen::VectorXd>(b.lo.data(), 8),
                                         Eigen::Map<const Eigen::VectorXd>(b.hi.data(), 8), o);
  const double f0 = obj(x0.data(), 0);
  const double f1 = obj(r.x.data(), 0);
  INFO("f0 " << f0 << " f1 " << f1);
  CHECK(f1 < 0.5 * f0);
  for (size_t k = 1; k < r.cost_history.size(); ++k) CHECK(r.cost_history[k] < r.cost_history[k - 1]);
}

TEST_CASE("Multiple shooting from a single-shooting pass has zero defects and the same end residual", "[lm][shooting]") {
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  SwitchingObjective obj(cfg.problem, cfg.integrator, 2, 1);
  double x[8];
  pack(cfg.trajectory, x);
  Eigen::VectorXd single, z, multi;
  REQUIRE(obj.residual(x, 0, single));
  REQUIRE(obj.shooting_start(x, 5, 0, z));
  REQUIRE(obj.shooting_residual(z, 5, 0, multi));
  REQUIRE(multi.size() == 4 * 4 + 6);
  // Restarting the integrator at the nodes changes its steps: agreement to the
  // working tolerance's accuracy, not bit for bit.
  CHECK(multi.head(16).cwiseAbs().maxCoeff() == 0.0);  // nodes are the pass's own states
  CHECK((multi.tail(6) - single).cwiseAbs().maxCoeff() < 1e-5);
  // A defect appears when a node moves.
  z(8) += 0.1;
  REQUIRE(obj.shooting_residual(z, 5, 0, multi));
  CHECK(std::abs(multi(0) + 0.1) < 1e-12);
}

TEST_CASE("The robust objective is the mean of f over its plant set", "[lm][robust]") {
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  OptimizerOptions o;
  o.robust_plants = 3;
  const std::vector<PlantParams> plants = robust_plant_set(cfg.problem.plant, o);
  REQUIRE(plants.size() == 4);
  CHECK(plants[0].m == cfg.problem.plant.m);
  for (size_t k = 1; k < plants.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      CHECK(std::abs(plants[k].m(i) / cfg.problem.plant.m(i) - 1) <= 0.05);
      CHECK(plants[k].m(i) != cfg.problem.plant.m(i));
    }
  double x[8];
  pack(swingup::test::smooth_vector(), x);
  SwitchingObjective robust(cfg.problem, cfg.integrator, 2, 1, plants);
  double mean = 0;
  for (const PlantParams& p : plants) {
    SwingUpProblem pb = cfg.problem;
    pb.plant = p;
    SwitchingObjective one(pb, cfg.integrator, 2, 1);
    mean += one(x, 0) / plants.size();
  }
  CHECK(robust(x, 0) == Approx(mean).epsilon(1e-12));
  Eigen::VectorXd r;
  REQUIRE(robust.residual(x, 0, r));
  CHECK(r.size() == 24);
  CHECK(r.cwiseAbs().sum() / 4 == Approx(mean).epsilon(1e-12));
  // The same seed draws the same plants; another seed others.
  CHECK(robust_plant_set(cfg.problem.plant, o)[2].J == plants[2].J);
  o.robust_seed = 2;
  CHECK(robust_plant_set(cfg.problem.plant, o)[2].J != plants[2].J);
}

TEST_CASE("The terminal correction takes an eq. 6 local minimum to the upright (beyond the paper)", "[lm][correction]") {
  // Start: the hybrid mode's best eq. (6) vector for case 1 (f = 0.82 - the passive
  // links stop 0.19 and 0.58 rad short of upright). With t_s and eq. (6) fixed, LM on
  // 20 Chebyshev coefficients must close the end-state residual.
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case1.toml");
  TrajectoryParams p;
  p.ts = 2.5;
  p.A = {-7.388108820802731, -3.984096177327078};
  p.t = {0.34314702915669687, 0.043933057553641894};
  p.s = {0.13986695639455612, 0.4680279330376397};
  p.k = 3.3185396819119095;
  IntegratorOptions work = cfg.integrator;
  work.rtol = work.atol = 1e-10;
  std::vector<PassivePredictor> w;
  w.emplace_back(cfg.problem, work);
  PassivePredictor verify(cfg.problem, cfg.verify_integrator);
  const double f0 = evaluate_switching_cost(verify, p).f;
  REQUIRE(f0 > 0.5);
  p.correction.terms = 20;
  p.correction.power = 4;
  LmOptions o;
  o.max_iterations = 200;
  const LmResult r = solve_terminal_correction(w, p, o);
  INFO("stop: " << r.stop << " after " << r.iterations << " iterations");
  // Judged by the other integrator (Fehlberg 7(8) at 1e-12) than the one LM used.
  const SwitchingCost c = evaluate_switching_cost(verify, p);
  CHECK(c.f < 1e-4);
  CHECK(c.f < 1e-4 * f0);
  CHECK(c.x_ts.head<3>().isApprox(cfg.problem.q_target, 1e-4));
  // The start is untouched: at rest, hanging down.
  const ActiveTrajectory tr{p, cfg.problem.x0(0), cfg.problem.q_target(0)};
  CHECK(tr(0.0).q == Approx(cfg.problem.x0(0)).margin(1e-14));
  CHECK(tr(0.0).dq == Approx(0.0).margin(1e-14));
}

TEST_CASE("The hybrid with the terminal-correction stage is bit-identical on 1 and 2 threads", "[lm][correction][threads]") {
  // A small budget: the point is the order of the parallel attempts and the choice
  // among them, which must not depend on the thread count.
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  OptimizerOptions o;
  o.mode = OptimizerMode::Hybrid;
  o.ide.np = 16;
  o.hybrid_generations = 4;
  o.polish_candidates = 2;
  o.lm.max_iterations = 3;
  o.restarts = 0;
  o.correction_terms = 6;
  o.correction_powers = {4, 8};
  o.correction_candidates = 2;
  o.correction_iterations = 5;
  o.ide.seed = 5;
  OptimizationResult r[2];
  for (int t : {1, 2}) {
    o.ide.threads = t;
    r[t - 1] = optimise_trajectory(cfg.problem, cfg.integrator, cfg.verify_integrator, o);
  }
  REQUIRE(r[0].params.correction.terms == 6);  // the stage ran and its answer was kept
  CHECK(r[0].params.correction.c == r[1].params.correction.c);
  CHECK(r[0].params.A == r[1].params.A);
  CHECK(r[0].params.ts == r[1].params.ts);
  CHECK(r[0].verified.f == r[1].verified.f);
  CHECK(r[0].history == r[1].history);
  CHECK(r[0].evaluations == r[1].evaluations);
}
