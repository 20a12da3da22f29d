// Eq. (10)-(11): the passive prediction and the switching cost f.
#include <catch2/catch.hpp>

#include <cmath>

#include "swingup/io/config.hpp"
#include "swingup/optimisation/switching_cost.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
constexpr double kPi = 3.14159265358979323846;
Config case_config(int n) { return load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case" + std::to_string(n) + ".toml"); }
}  // namespace

TEST_CASE("f to the target and f to the nearest upright", "[cost]") {
  Vec6 x;
  x << 0.01, -2 * kPi + 0.02, 2 * kPi - 0.03, 0.1, -0.2, 0.3;
  CHECK(cost_to_target(x, Vec3(0, -2 * kPi, 2 * kPi)) == Approx(0.66));
  CHECK(cost_to_nearest_upright(x) == Approx(0.66));
  // A full extra turn of link 3 counts against the exact target only.
  x(2) += 2 * kPi;
  CHECK(cost_to_target(x, Vec3(0, -2 * kPi, 2 * kPi)) == Approx(0.60 + 2 * kPi));
  CHECK(cost_to_nearest_upright(x) == Approx(0.66));
  CHECK(wrap_to_upright(3.0) == Approx(3.0));
  CHECK(wrap_to_upright(3.3) == Approx(3.3 - 2 * kPi));
  CHECK(wrap_to_upright(-7.0) == Approx(-7.0 + 2 * kPi));
}

TEST_CASE("f converges as the integrator tolerance tightens", "[cost]") {
  // On smooth vectors: moderate amplitudes where the passive links swing rather than
  // tumble. (The paper's printed vectors spin the links at 30-40 rad/s; there the end
  // state is sensitive enough that 1e-8 and 1e-11 differ by a few 1e-6.)
  const TrajectoryParams smooth = swingup::test::smooth_vector();
  for (int n : {1, 2, 3}) {
    Config cfg = case_config(n);
    cfg.trajectory = smooth;
    IntegratorOptions coarse = cfg.integrator, tight = cfg.integrator;
    coarse.rtol = coarse.atol = 1e-8;
    tight.rtol = tight.atol = 1e-11;
    PassivePredictor a(cfg.problem, coarse), b(cfg.problem, tight);
    const SwitchingCost ca = evaluate_switching_cost(a, cfg.trajectory);
    const SwitchingCost cb = evaluate_switching_cost(b, cfg.trajectory);
    REQUIRE(ca.flag == 0);
    REQUIRE(cb.flag == 0);
    CHECK(std::abs(ca.f - cb.f) < 1e-6);
    CHECK(std::abs(ca.f_wrapped - cb.f_wrapped) < 1e-6);
    CHECK(cb.f > 0.0);
  }
}

TEST_CASE("A reused predictor gives bit-identical results", "[cost]") {
  const Config cfg = case_config(2);
  PassivePredictor p(cfg.problem, cfg.integrator);
  TrajectoryParams other = cfg.trajectory;
  other.A[0] = 3.0;
  other.ts = 2.6;
  const SwitchingCost first = evaluate_switching_cost(p, cfg.trajectory);
  const SwitchingCost mid = evaluate_switching_cost(p, other);
  const SwitchingCost again = evaluate_switching_cost(p, cfg.trajectory);
  CHECK(first.f == again.f);
  CHECK(first.x_ts == again.x_ts);
  CHECK(mid.f != first.f);
}

namespace {
// The full 6-state plant driven by the inverse-dynamics torque that makes ddq1 equal
// the reference's: its passive links must follow eq. (10)'s prediction.
struct Driven {
  PlantCoefficients c;
  ActiveTrajectory tr;
};
int driven_rhs(double t, const double* y, double* dy, void* user) {
  const auto* d = static_cast<const Driven*>(user);
  Eigen::Map<const Vec6> x(y);
  const Vec3 q = x.head<3>(), dq = x.tail<3>();
  const ReferenceSample r = d->tr(t);
  const Eigen::Vector2d pa = passive_accelerations(d->c, q, dq, r.ddq);
  const Vec3 ddq(r.ddq, pa(0), pa(1));
  const double tau1 = mass_matrix(d->c, q).row(0).dot(ddq) + bias(d->c, q, dq)(0);
  Eigen::Map<Vec6> out(dy);
  out = state_derivative(d->c, x, tau1);
  return 0;
}
}  // namespace

TEST_CASE("The prediction equals the full plant under the inverse-dynamics torque", "[cost]") {
  const Config cfg = case_config(2);
  IntegratorOptions opt = cfg.integrator;
  opt.rtol = opt.atol = 1e-12;
  PassivePredictor p(cfg.problem, opt);
  const Prediction pr = p.predict(cfg.trajectory);
  REQUIRE(pr.ok());
  Driven d{coefficients(cfg.problem.plant), ActiveTrajectory{cfg.trajectory, cfg.problem.x0(0), cfg.problem.q_target(0)}};
  ErkSolver full(6, opt, driven_rhs, &d);
  Vec6 x = cfg.problem.x0;
  full.reset(0.0, x.data());
  REQUIRE(full.advance(cfg.trajectory.ts, x.data()) == 0);
  CHECK((x - pr.x).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("At t = 0 the prediction is the case config's initial state", "[cost]") {
  // Eq. (9): the reference (with its terminal correction) starts at rest at q1s, and the
  // passive links start where the config puts them. Both x(0) and the loader's x0 are
  // sums of exact zeros and the parsed "-pi", so any difference is a real offset.
  for (int n : {1, 2, 3}) {
    const Config cfg = case_config(n);
    PassivePredictor p(cfg.problem, cfg.integrator);
    const Prediction pr = p.predict(cfg.trajectory, 0.0);
    REQUIRE(pr.ok());
    INFO("case " << n << ": x(0) = " << pr.x.transpose() << ", config x0 = " << cfg.problem.x0.transpose());
    CHECK((pr.x - cfg.problem.x0).cwiseAbs().maxCoeff() <= 1e-12);
    // The config's [case] table: hanging at rest, initial_q = ["-pi", 0, 0].
    CHECK(cfg.problem.x0(0) == Approx(-kPi).epsilon(1e-15));
    CHECK(cfg.problem.x0.tail<5>().cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("f is the eq. (11) distance of an independently integrated end state", "[cost]") {
  // The end state x(t_s) is integrated by the test (fixed-step RK4, test_util.hpp);
  // f must be sum_i |q_i(t_s) - q_i*| + sum_i |dq_i(t_s)| of that state (eq. 11 with
  // the config's target), and f_wrapped the same with each angle taken to its nearest
  // multiple of 2 pi. Tolerance: RK4's global error is O(h^4); at n = 100000 steps
  // (h < 3.5e-5 s) its Richardson estimate |x_h - x_2h|_1 / 15 is required below 1e-8
  // (measured: 9e-10 on case 3, the most sensitive, 5e-11 and below on the others).
  // The predictor runs at rtol = atol = 1e-12: local errors of 1e-12 grown by the
  // unstable passive motion (up to ~1e4 over case 3's swing) give ~1e-8. Each |.| is
  // 1-Lipschitz, so |f - f_rk4| <= |x_pred - x_rk4|_1 <= 2e-8 in that budget; the
  // bound is 1e-7.
  // Each case's shipped vector (f near 0) and the smooth vector (f of order 10, so that
  // a wrong f cannot hide below the tolerance).
  for (int n : {1, 2, 3})
    for (const bool shipped : {true, false}) {
      const Config cfg = case_config(n);
      const TrajectoryParams traj = shipped ? cfg.trajectory : swingup::test::smooth_vector();
      IntegratorOptions tight = cfg.integrator;
      tight.rtol = tight.atol = 1e-12;
      PassivePredictor p(cfg.problem, tight);
      const SwitchingCost sc = evaluate_switching_cost(p, traj);
      REQUIRE(sc.flag == 0);
      const int steps = 100000;
      const Vec6 x = swingup::test::rk4_passive(cfg.problem, traj, steps).back();
      const Vec6 x2 = swingup::test::rk4_passive(cfg.problem, traj, steps / 2).back();
      INFO("case " << n << (shipped ? " shipped" : " smooth") << ": RK4 step-halving estimate "
                   << (x - x2).cwiseAbs().sum() / 15);
      REQUIRE((x - x2).cwiseAbs().sum() / 15 < 1e-8);
      double f = 0.0, fw = 0.0;
      for (int i = 0; i < 3; ++i) {
        f += std::abs(x(i) - cfg.problem.q_target(i)) + std::abs(x(3 + i));
        fw += std::abs(x(i) - 2 * kPi * std::round(x(i) / (2 * kPi))) + std::abs(x(3 + i));
      }
      INFO("f " << sc.f << ", eq. (11) of the RK4 state " << f);
      CHECK(std::abs(sc.f - f) <= 1e-7);
      CHECK(std::abs(sc.f_wrapped - fw) <= 1e-7);
      CHECK((sc.x_ts - x).cwiseAbs().sum() <= 1e-7);
      if (!shipped) CHECK(f > 1.0);
    }
}
