// Controllers: the NFTSMC law, sat(), SMC, and the CARE solver behind the LQR.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "swingup/control/balance_lqr.hpp"
#include "swingup/control/nftsmc.hpp"
#include "swingup/control/smc.hpp"

using namespace swingup;

TEST_CASE("sat() of eq. 21", "[controllers]") {
  CHECK(sat(0.5, 0.01) == 1.0);
  CHECK(sat(-0.5, 0.01) == -1.0);
  CHECK(sat(0.005, 0.01) == Approx(0.5));
  CHECK(sat(-0.0025, 0.01) == Approx(-0.25));
  CHECK(sat(0.0, 0.01) == 0.0);
  CHECK(sat(0.01, 0.01) == Approx(1.0));
}

TEST_CASE("The NFTSMC law is finite at zero error and for huge errors", "[controllers]") {
  const Nftsmc c{};
  for (double e : {0.0, 1e-300, -1e-12, 1e-3, 1.0, -50.0, 1e6})
    for (double de : {0.0, -1e-300, 1e-12, -1e-3, 2.0, 80.0, -1e6}) {
      const TrackingInput in{e, de, 3.0, 0.8, -1.5};
      INFO("e " << e << " de " << de);
      CHECK(std::isfinite(c.torque(in)));
      CHECK(std::isfinite(c.surface(e, de)));
    }
  // At zero error the law is the model's feed-forward: tau = -(F - ddq_ref) / B.
  const TrackingInput zero{0.0, 0.0, 3.0, 0.8, -1.5};
  CHECK(c.torque(zero) == Approx(-(3.0 + 1.5) / 0.8));
}

TEST_CASE("The NFTSMC law imposes the scaled reaching law on the surface", "[controllers]") {
  // ds/dt = de (1 + alpha r1 |e|^(r1-1)) + beta r2 |de|^(r2-1) (F + B tau - ddq_ref)
  // must equal -beta r2 |de|^(r2-1) (k s + eps sat(s)).
  const Nftsmc c{};
  const NftsmcParams& p = c.p;
  for (double e : {0.3, -0.02, 1e-4})
    for (double de : {0.5, -2.0, 1e-3}) {
      const TrackingInput in{e, de, -4.0, 1.3, 2.0};
      const double tau = c.torque(in);
      const double dde = in.F1 + in.B1 * tau - in.ddq_ref;
      const double ds = de * (1 + p.alpha * p.r1 * std::pow(std::abs(e), p.r1 - 1)) +
                        p.beta * p.r2 * std::pow(std::abs(de), p.r2 - 1) * dde;
      const double s = c.surface(e, de);
      const double want = -p.beta * p.r2 * std::pow(std::abs(de), p.r2 - 1) * (p.k * s + p.epsilon * sat(s, p.delta));
      CHECK(ds == Approx(want).epsilon(1e-10).margin(1e-12));
    }
}

TEST_CASE("The SMC law of eq. 23 gives the sliding dynamics it states", "[controllers]") {
  const Smc c{};
  const TrackingInput in{0.2, -0.7, 5.0, 0.6, 1.0};
  const double dde = in.F1 + in.B1 * c.torque(in) - in.ddq_ref;
  const double sr = in.de + c.p.c * in.e;
  CHECK(dde == Approx(-(c.p.eps1 * in.de + c.p.eps2 * sr + c.p.eps3 * sign(sr))));
}

TEST_CASE("CARE: textbook cases with known solutions", "[lqr]") {
  SECTION("scalar: p = (a + sqrt(a^2 + b^2 q / r)) r / b^2") {
    const double a = 1.5, b = 2.0, q = 3.0, r = 0.5;
    const CareSolution s = solve_care(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                      Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    CHECK(s.P(0, 0) == Approx((a + std::sqrt(a * a + b * b * q / r)) * r / (b * b)).epsilon(1e-12));
    CHECK(s.relative_residual <= 1e-10);
  }
  SECTION("double integrator, Q = I, R = 1: P = [[sqrt 3, 1], [1, sqrt 3]]") {
    Eigen::MatrixXd A(2, 2), B(2, 1);
    A << 0, 1, 0, 0;
    B << 0, 1;
    const CareSolution s = solve_care(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
    CHECK(s.P(0, 0) == Approx(std::sqrt(3.0)).epsilon(1e-12));
    CHECK(s.P(0, 1) == Approx(1.0).epsilon(1e-12));
    CHECK(s.P(1, 1) == Approx(std::sqrt(3.0)).epsilon(1e-12));
    CHECK(s.relative_residual <= 1e-10);
  }
}

TEST_CASE("CARE on the APP linearisation: residual <= 1e-10, closed loop stable", "[lqr]") {
  const PlantCoefficients c = coefficients(PlantParams{});
  constexpr double kPi = 3.14159265358979323846;
  for (const Vec3& q : {Vec3(0, 0, 0), Vec3(0, -2 * kPi, 2 * kPi), Vec3(0, -10 * kPi, 6 * kPi)}) {
    const BalanceLqr lqr = BalanceLqr::design(c, q, LqrParams{});
    CHECK(lqr.care.relative_residual <= 1e-10);
    CHECK(lqr.care.closed_loop_eigenvalues.real().maxCoeff() < 0.0);
    // P is symmetric positive definite (Q > 0 here).
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lqr.care.P).eigenvalues().minCoeff() > 0.0);
    // Independent check of K: the eigenvalues of A - B K from the linearisation itself.
    const Linearisation lin = linearise_at_equilibrium(c, q);
    const Eigen::Matrix<double, 6, 6> Acl = lin.A - lin.B * lqr.K;
    CHECK(Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>>(Acl).eigenvalues().real().maxCoeff() < 0.0);
  }
}

TEST_CASE("CARE refuses an unstabilisable pair and an undetectable one", "[lqr]") {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1, 0, 0, -1;  // the unstable mode 1 is not reached by the input
  B << 0, 1;
  CHECK_THROWS_WITH(solve_care(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)),
                    Catch::Contains("not stabilisable"));
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2, 2);
  Q(1, 1) = 1;  // the unstable mode 1 is not seen by the cost
  CHECK_THROWS_WITH(solve_care(A, Eigen::MatrixXd::Identity(2, 2), Q, Eigen::MatrixXd::Identity(2, 2)),
                    Catch::Contains("not detectable"));
  // A stable uncontrollable mode is fine.
  A(0, 0) = -2;
  CHECK_NOTHROW(solve_care(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)));
}
