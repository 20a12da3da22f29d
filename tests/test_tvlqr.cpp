// Time-varying LQR: the Riccati ODE, the gain schedule, and the closed loop.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>

#include "swingup/simulation/closed_loop.hpp"
#include "swingup/io/config.hpp"
#include "swingup/numerics/riccati.hpp"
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
}

TEST_CASE("The TVLQR nominal is eq. (10) integrated independently and its torque is inverse dynamics", "[tvlqr]") {
  // The nominal state against the test's own fixed-step RK4 integration of eq. (10)
  // (test_util.hpp) at 8 times including t_s. Tolerance: RK4's global error is O(h^4);
  // with 100000 steps (h < 3.5e-5 s) the Richardson estimate |x_h - x_2h|_1 / 15 is
  // required below 1e-8 (checked; measured 9e-10 on case 3), make_nominal runs at
  // rtol = atol = 1e-12 (local errors grown by up to ~1e4 over the swing: ~1e-8), and
  // its cubic Hermite interpolation between 1 ms nodes errs by at most dt^4 / 384 |d4x|
  // (2.6e-15 |d4x|, about 1e-10 here); measured in all: 3e-8 at most (case 3). The
  // bound 1e-7 on |.|_1 covers that, and is far below any modelling error (a wrong
  // coupling term moves the states by O(1)).
  for (int n : {1, 2, 3}) {
    const Config cfg = case_cfg(n);
    const TrajectoryParams& traj = cfg.trajectory;
    const PlantCoefficients c = coefficients(cfg.problem.plant);
    const IntegratorOptions tight{1e-12, 1e-12, ErkMethod::DormandPrince45, 10000000};
    const NominalTrajectory nom = make_nominal(c, cfg.problem, traj, tight, 1e-3);
    const int steps = 100000;
    const std::vector<Vec6> x = swingup::test::rk4_passive(cfg.problem, traj, steps);
    const std::vector<Vec6> x2 = swingup::test::rk4_passive(cfg.problem, traj, steps / 2);
    INFO("case " << n << ": RK4 step-halving estimate at t_s " << (x.back() - x2.back()).cwiseAbs().sum() / 15);
    REQUIRE((x.back() - x2.back()).cwiseAbs().sum() / 15 < 1e-8);
    const double h = traj.ts / steps;
    for (int k : {1, 8042, 20000, 37503, 50000, 69442, 83333, steps}) {
      const double t = k * h;
      INFO("t = " << t << ": nominal " << nom.state(t).transpose() << ", RK4 " << x[k].transpose());
      CHECK((nom.state(t) - x[k]).cwiseAbs().sum() <= 1e-7);
    }
    REQUIRE(nom.x.size() == nom.tau.size());
    CHECK((nom.x.back() - x.back()).cwiseAbs().sum() <= 1e-7);  // the last node is at t_s
    // The nominal torque, put through the forward dynamics at the nominal's node states,
    // gives the reference's ddq1 (eq. 6) and the passive accelerations of the nominal's
    // own derivative. forward_dynamics inverts M: a path independent of the torque's
    // row-1 formula. Both sides are O(1e2) rad/s^2 at most; 1e-8 is a few thousand
    // roundings of the 3x3 solve.
    const ActiveTrajectory ref{traj, cfg.problem.x0(0), cfg.problem.q_target(0)};
    for (size_t k = 0; k < nom.x.size(); k += nom.x.size() / 7) {
      const double t = k * nom.dt;
      const Vec6& xk = nom.x[k];
      const Vec3 ddq = forward_dynamics(c, xk.head<3>(), xk.tail<3>(), nom.torque(t));
      INFO("node " << k << " (t = " << t << "): tau " << nom.torque(t));
      CHECK(std::abs(ddq(0) - ref(t).ddq) <= 1e-8 * (1 + std::abs(ref(t).ddq)));
      CHECK((ddq.tail<2>() - nom.dx[k].tail<2>()).cwiseAbs().maxCoeff() <= 1e-8 * (1 + ddq.norm()));
    }
  }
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
  // intervals allow), and the TVLQR's median drift below half of NFTSMC's. The sweep
  // turns the actuator limit off ([sweep] torque_limit = 0): the nominal needs 396 N m.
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

TEST_CASE("The nominal's sample-mean torque is the mean of its interpolant", "[tvlqr]") {
  const Config cfg = case_cfg(2);
  const Tvlqr tv = design_tvlqr(cfg.problem.plant, cfg.problem, cfg.trajectory, cfg.controllers.of<Tvlqr>());
  const NominalTrajectory& n = tv.nominal;
  for (double t0 : {0.0, 0.3337, 1.2, 2.0, cfg.trajectory.ts - 1e-3}) {
    const double t1 = t0 + 1e-3;
    double avg = 0;  // midpoint rule on a fine grid: exact to O(h^2) on a linear interpolant's kinks
    const int m = 20000;
    for (int i = 0; i < m; ++i) avg += n.torque(t0 + (i + 0.5) * (t1 - t0) / m) / m;
    CHECK(n.mean_torque(t0, t1) == Approx(avg).epsilon(1e-8).margin(1e-8));
  }
  CHECK(n.mean_torque(1.0, 1.0) == n.torque(1.0));
}

TEST_CASE("At 1 kHz the TVLQR's zero-order-hold feedforward brings the nominal plant to the target", "[tvlqr][regression]") {
  // Holding the nominal torque of each sample's start lags the fast-changing torque by
  // half a sample: on the shipped nominals the nominal plant then arrives 1.84 / 0.44 /
  // 0.16 (L1) from the target at t_s. Holding the sample's mean torque (what the plant
  // must receive over the sample) arrives 0.031 / 0.017 / 0.0004. 0.1 separates the two.
  for (int c = 1; c <= 3; ++c) {
    Config cfg = case_cfg(c);
    cfg.pipeline.swing_up = Tvlqr::name;
    cfg.closed_loop.rate_hz = 1000;
    cfg.closed_loop.actuator.torque_limit = 0;  // the shipped nominals need 221-396 N m
    const ClosedLoopMetrics m = simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg), cfg.problem.x0, cfg.closed_loop).metrics;
    INFO("case " << c << ": |x - x*|_1 at the switch " << m.state_error_at_switch_l1);
    CHECK(m.state_error_at_switch_l1 < 0.1);
    CHECK(m.success);
  }
}

namespace {
// The Riccati equation's right-hand side -dP/dt = A^T P + P A - P B R^-1 B^T P + Q on grid
// interval k of a nominal, with that interval's own A and B (one-sided at its ends: a
// nominal file's torque is held on [t_k, t_k+1]); `scale` gets the sum of the terms'
// Frobenius norms, the size a residual is measured against.
struct RiccatiOnNominal {
  const PlantCoefficients& c;
  const NominalTrajectory& n;
  Mat6 Q;
  double R;
  Mat6 operator()(size_t k, double t, const Mat6& P, double* scale = nullptr) const {
    const Linearisation l = linearise(c, n.state(t), n.held ? n.tau[std::min(k, n.tau.size() - 1)] : n.torque(t));
    const Mat6 AtP = l.A.transpose() * P, PBBP = (P * l.B) * (P * l.B).transpose() / R;
    if (scale) *scale = 2 * AtP.norm() + PBBP.norm() + Q.norm();
    return AtP + AtP.transpose() - PBBP + Q;
  }
};
// The test's own solution: fixed-step RK4 backwards from Pf, m steps per grid interval,
// each interval with its own A and B.
std::vector<Mat6> riccati_rk4(const RiccatiOnNominal& f, const Mat6& Pf, double dt, int m) {
  std::vector<Mat6> P(f.n.x.size());
  P.back() = Pf;
  Mat6 p = Pf;
  const double h = dt / m;
  for (size_t k = P.size() - 1; k-- > 0;) {
    for (int j = 0; j < m; ++j) {
      const double t = (k + 1) * dt - j * h;  // dP/dt = -F, stepped towards smaller t
      const Mat6 k1 = f(k, t, p), k2 = f(k, t - h / 2, p + h / 2 * k1), k3 = f(k, t - h / 2, p + h / 2 * k2),
                 k4 = f(k, t - h, p + h * k3);
      p += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    P[k] = p;
  }
  return P;
}
}  // namespace

TEST_CASE("On every shipped nominal a fresh TVLQR design solves the Riccati equation", "[tvlqr]") {
  // [tvlqr] nominal_feedback = false on the six torque-limited nominals (ensemble and
  // minimum effort). Their torque is held per sample, so A(t) jumps at every grid point
  // (where case 1 failed, t = 1.977 s, by 14 % of the equation's right-hand side); between
  // grid points the equation is smooth. Integrated across the jumps, ARKODE failed on
  // case 1 (ARK_ERR_FAILURE) and on the others erred by 1.4e-4 to 4.6e-4 in P (relative,
  // the worst grid point):
  // the first stage of a step from a grid point saw the neighbouring interval's A, and
  // Dormand-Prince's error estimate weighs that stage 74 times less than its solution does.
  // Checked at every grid point: P symmetric positive definite; the trapezoidal rule
  // on the stored P (the interval's own A and B at both ends) vanishes to its truncation
  // error h^2/12 |P'''| relative to the terms (measured at most 8.5e-3, the same on a
  // converged reference: asked 2e-2); P equals the test's RK4 (8 steps per interval, its
  // own error below 1.2e-7 against 64) to 2e-5 (measured at most 2.1e-6); and P(t_s) is
  // the CARE's.
  const std::string dir = std::string(SWINGUP_SOURCE_DIR) + "/configs/limited/";
  for (const std::string name : {"case1", "case2", "case3", "effort/case1", "effort/case2", "effort/case3"}) {
    INFO(name);
    const Config cfg = load_config(dir + name + ".toml");
    REQUIRE(cfg.nominal);
    const NominalTrajectory& n = *cfg.nominal;
    TvlqrParams p = cfg.controllers.of<Tvlqr>();
    p.nominal_feedback = false;
    const PlantCoefficients c = coefficients(cfg.problem.plant);
    const RiccatiOnNominal f{c, n, p.Q_diag.asDiagonal(), p.R};
    const Linearisation up = linearise_at_equilibrium(c, cfg.problem.q_target);
    const CareSolution care = solve_care(up.A, up.B, f.Q, Eigen::MatrixXd::Constant(1, 1, p.R));
    Tvlqr tv;
    REQUIRE_NOTHROW(tv = design_tvlqr(cfg.problem.plant, cfg.problem, n, p));
    const GainSchedule& g = tv.schedule;
    REQUIRE(g.P.size() == n.x.size());
    REQUIRE(g.dt == Approx(n.dt).epsilon(1e-12));
    CHECK((g.P.back() - care.P).norm() <= 1e-12 * care.P.norm());
    const std::vector<Mat6> ref = riccati_rk4(f, care.P, g.dt, 8);
    double residual = 0, condition = INFINITY, deviation = 0;
    for (size_t k = 0; k < g.P.size(); ++k) {
      REQUIRE((g.P[k] - g.P[k].transpose()).norm() <= 1e-12 * g.P[k].norm());
      const Eigen::SelfAdjointEigenSolver<Mat6> eig(g.P[k]);
      condition = std::min(condition, eig.eigenvalues()(0) / eig.eigenvalues()(5));
      deviation = std::max(deviation, (g.P[k] - ref[k]).norm() / ref[k].norm());
      if (k + 1 == g.P.size()) break;
      double s0, s1;
      const Mat6 F0 = f(k, k * g.dt, g.P[k], &s0), F1 = f(k, (k + 1) * g.dt, g.P[k + 1], &s1);
      residual = std::max(residual, ((g.P[k + 1] - g.P[k]) / g.dt + 0.5 * (F0 + F1)).norm() / (0.5 * (s0 + s1)));
    }
    INFO("relative residual " << residual << ", min eigenvalue / max " << condition << ", |P - P_rk4| / |P_rk4| "
                              << deviation);
    CHECK(condition > 0);
    CHECK(residual < 2e-2);
    CHECK(deviation < 2e-5);
  }
}
