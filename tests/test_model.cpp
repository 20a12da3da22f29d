// Physics checks of the Lagrangian model against its own energy functions.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "swingup/simulation/integrator.hpp"
#include "swingup/model/model.hpp"
#include "test_util.hpp"

using namespace swingup;
using swingup::test::random_vec3;

namespace {
const PlantCoefficients kC = coefficients(PlantParams{});
constexpr double kPi = 3.14159265358979323846;
}  // namespace

TEST_CASE("M(q) is symmetric positive definite on random q", "[model]") {
  std::mt19937_64 rng(1);
  for (int n = 0; n < 200; ++n) {
    const Vec3 q = random_vec3(rng, -10, 10);
    const Mat3 M = mass_matrix(kC, q);
    CHECK((M - M.transpose()).norm() == 0.0);
    Eigen::SelfAdjointEigenSolver<Mat3> es(M);
    CHECK(es.eigenvalues().minCoeff() > 1e-3);
  }
}

TEST_CASE("M(q) is the Hessian of the kinetic energy in dq", "[model]") {
  std::mt19937_64 rng(2);
  const double h = 1e-3;  // T is quadratic in dq: central differences are exact up to rounding
  for (int n = 0; n < 50; ++n) {
    const Vec3 q = random_vec3(rng, -7, 7), dq = random_vec3(rng, -5, 5);
    const Mat3 M = mass_matrix(kC, q);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        auto T = [&](double a, double b) {
          Vec3 v = dq;
          v(i) += a;
          v(j) += b;
          return kinetic_energy(kC, q, v);
        };
        const double hess = (T(h, h) - T(h, -h) - T(-h, h) + T(-h, -h)) / (4 * h * h);
        CHECK(hess == Approx(M(i, j)).margin(1e-7));
      }
  }
}

TEST_CASE("G(q) is the gradient of the potential energy", "[model]") {
  std::mt19937_64 rng(3);
  const double h = 1e-5;
  for (int n = 0; n < 50; ++n) {
    const Vec3 q = random_vec3(rng, -7, 7);
    const Vec3 G = gravity(kC, q);
    for (int i = 0; i < 3; ++i) {
      Vec3 a = q, b = q;
      a(i) += h;
      b(i) -= h;
      const double grad = (potential_energy(kC, a) - potential_energy(kC, b)) / (2 * h);
      CHECK(grad == Approx(G(i)).margin(1e-7));
    }
  }
}

TEST_CASE("G vanishes at the upright and hanging equilibria", "[model]") {
  for (const Vec3& q : {Vec3(0, 0, 0), Vec3(0, -2 * kPi, 2 * kPi), Vec3(0, -10 * kPi, 6 * kPi),
                        Vec3(-kPi, 0, 0), Vec3(kPi, 2 * kPi, 0)})
    CHECK(gravity(kC, q).norm() < 1e-12);
  CHECK(gravity(kC, Vec3(0.1, 0, 0)).norm() > 1.0);  // and not elsewhere
}

TEST_CASE("dq^T (dM/dt - 2C) dq = 0 (passivity of the Coriolis terms)", "[model]") {
  std::mt19937_64 rng(4);
  const double h = 1e-6;
  for (int n = 0; n < 100; ++n) {
    const Vec3 q = random_vec3(rng, -7, 7), dq = random_vec3(rng, -5, 5);
    const Mat3 dM = (mass_matrix(kC, q + h * dq) - mass_matrix(kC, q - h * dq)) / (2 * h);
    const double lhs = dq.dot(dM * dq) - 2.0 * dq.dot(coriolis(kC, q, dq));
    const double scale = dq.dot(dM * dq);
    CHECK(std::abs(lhs) <= 1e-7 * (1.0 + std::abs(scale)));
  }
}

TEST_CASE("F(x), B(x) of eq. 5 and the passive rows of eq. 10 agree with M ddq + H = tau", "[model]") {
  std::mt19937_64 rng(5);
  for (int n = 0; n < 100; ++n) {
    const Vec3 q = random_vec3(rng, -7, 7), dq = random_vec3(rng, -5, 5), d = random_vec3(rng, -2, 2);
    const double tau1 = std::uniform_real_distribution<double>(-50, 50)(rng);
    const Vec3 ddq = forward_dynamics(kC, q, dq, tau1, d);
    const Vec3 residual = mass_matrix(kC, q) * ddq + bias(kC, q, dq) - Vec3(tau1 + d(0), d(1), d(2));
    CHECK(residual.norm() < 1e-9);
    const DriftAndInput fb = drift_and_input(kC, q, dq);
    CHECK((fb.F + fb.B * tau1 - forward_dynamics(kC, q, dq, tau1)).norm() < 1e-9);
    const Vec3 ddq0 = forward_dynamics(kC, q, dq, tau1);
    const Eigen::Vector2d pa = passive_accelerations(kC, q, dq, ddq0(0));
    CHECK((pa - ddq0.tail<2>()).norm() < 1e-9);
  }
}

namespace {
int unforced_rhs(double, const double* y, double* dy, void* c) {
  Eigen::Map<const Vec6> x(y);
  Eigen::Map<Vec6> out(dy);
  out = state_derivative(*static_cast<const PlantCoefficients*>(c), x, 0.0);
  return 0;
}
}  // namespace

TEST_CASE("An unforced run conserves the total energy to 1e-8 over 10 s", "[model][energy]") {
  IntegratorOptions opt;
  opt.rtol = 1e-13;
  opt.atol = 1e-13;
  opt.method = ErkMethod::Fehlberg78;
  PlantCoefficients c = kC;
  ErkSolver solver(6, opt, unforced_rhs, &c);
  Vec6 x;
  x << -2.0, 0.8, -0.5, 1.0, -2.0, 3.0;  // far from any equilibrium: a chaotic tumble
  const double E0 = total_energy(c, x.head<3>(), x.tail<3>());
  const double scale = std::abs(E0) + kinetic_energy(c, x.head<3>(), x.tail<3>());
  solver.reset(0.0, x.data());
  double max_rel = 0.0, motion = 0.0;
  for (int k = 1; k <= 100; ++k) {
    Vec6 y;
    REQUIRE(solver.advance(0.1 * k, y.data()) == 0);
    motion = std::max(motion, (y - x).head<3>().cwiseAbs().maxCoeff());
    max_rel = std::max(max_rel, std::abs(total_energy(c, y.head<3>(), y.tail<3>()) - E0) / scale);
  }
  CHECK(motion > 1.0);  // it really moved
  CHECK(max_rel < 1e-8);
}

TEST_CASE("The linearisation matches finite differences of the nonlinear dynamics", "[model][linear]") {
  for (const Vec3& qs : {Vec3(0, 0, 0), Vec3(0, -2 * kPi, 2 * kPi), Vec3(0, -10 * kPi, 6 * kPi), Vec3(-kPi, 0, 0)}) {
    const Linearisation lin = linearise_at_equilibrium(kC, qs);
    Vec6 xs;
    xs << qs, Vec3::Zero();
    const double h = 1e-6;
    Mat6 A;
    for (int j = 0; j < 6; ++j) {
      Vec6 a = xs, b = xs;
      a(j) += h;
      b(j) -= h;
      A.col(j) = (state_derivative(kC, a, 0.0) - state_derivative(kC, b, 0.0)) / (2 * h);
    }
    const Vec6 B = (state_derivative(kC, xs, h) - state_derivative(kC, xs, -h)) / (2 * h);
    CHECK((A - lin.A).norm() < 1e-6 * lin.A.norm());
    CHECK((B - lin.B).norm() < 1e-6 * lin.B.norm());
  }
}

TEST_CASE("The upright is unstable and controllable from joint 1", "[model][linear]") {
  const Linearisation lin = linearise_at_equilibrium(kC, Vec3(0, -2 * kPi, 2 * kPi));
  Eigen::EigenSolver<Mat6> es(lin.A);
  const auto ev = es.eigenvalues();
  CHECK(ev.real().maxCoeff() > 1.0);
  // An independent re-implementation (the notes) found +-18.7, +-7.0, +-3.8 1/s.
  std::vector<double> mags;
  for (int i = 0; i < 6; ++i) {
    CHECK(std::abs(ev(i).imag()) < 1e-9);
    mags.push_back(std::abs(ev(i).real()));
  }
  std::sort(mags.begin(), mags.end());
  CHECK(mags[5] == Approx(18.7).margin(0.05));
  CHECK(mags[3] == Approx(7.0).margin(0.05));
  CHECK(mags[1] == Approx(3.8).margin(0.05));
  Eigen::Matrix<double, 6, 6> ctrb;
  Vec6 col = lin.B;
  for (int i = 0; i < 6; ++i) {
    ctrb.col(i) = col;
    col = lin.A * col;
  }
  Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(ctrb);
  lu.setThreshold(1e-10);
  CHECK(lu.rank() == 6);
  // The hanging equilibrium is marginally stable (purely imaginary pairs).
  const Linearisation down = linearise_at_equilibrium(kC, Vec3(-kPi, 0, 0));
  CHECK(Eigen::EigenSolver<Mat6>(down.A).eigenvalues().real().cwiseAbs().maxCoeff() < 1e-8);
}
