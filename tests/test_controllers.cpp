// Controllers: the NFTSMC law, sat(), SMC (checked in closed loop on the nominal plant),
// and the CARE solver behind the LQR.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "swingup/control/balance_lqr.hpp"
#include "swingup/control/nftsmc.hpp"
#include "swingup/control/smc.hpp"
#include "swingup/control/tracking.hpp"
#include "test_util.hpp"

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

namespace {
// The closed loop of the nominal plant (eq. 4) under a tracking law evaluated
// continuously, and the reference it tracks: eq. (6) on the smooth test vector from
// hanging (q1s = -pi) to upright (q1f = 0).
const PlantCoefficients kPlant = coefficients(PlantParams{});
const ActiveTrajectory kRef{swingup::test::smooth_vector(), -3.14159265358979323846, 0.0};

template <class Law>
Vec6 closed_loop_rhs(const Law& law, double t, const Vec6& x) {
  return state_derivative(kPlant, x, law.torque(tracking_input(kPlant, x, kRef(t))));
}
// One classical RK4 step of size h (negative: backwards). Its local error is
// O(h^5 |d5x|): at |h| <= 1e-6 s it is far below what the tests resolve.
template <class Law>
Vec6 rk4_step(const Law& law, double t, const Vec6& x, double h) {
  const Vec6 k1 = closed_loop_rhs(law, t, x), k2 = closed_loop_rhs(law, t + h / 2, x + h / 2 * k1),
             k3 = closed_loop_rhs(law, t + h / 2, x + h / 2 * k2), k4 = closed_loop_rhs(law, t + h, x + h * k3);
  return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}
// The tracking errors of eq. (15), written out here: e = q1 - q1_ref, de = dq1 - dq1_ref.
std::pair<double, double> errors(double t, const Vec6& x) {
  const ReferenceSample r = kRef(t);
  return {x(0) - r.q, x(3) - r.dq};
}
// A state at time t with tracking errors (e, de) and the passive links swinging.
Vec6 state_with_errors(double t, double e, double de) {
  const ReferenceSample r = kRef(t);
  return (Vec6() << r.q + e, 0.4, -0.7, r.dq + de, 1.1, -0.6).finished();
}
// Eq. (17), written out here.
double nftsmc_surface(const NftsmcParams& p, double e, double de) {
  return e + p.alpha * std::pow(std::abs(e), p.r1) * sign(e) + p.beta * std::pow(std::abs(de), p.r2) * sign(de);
}
}  // namespace

TEST_CASE("NFTSMC in closed loop: ds/dt by finite differences is the scaled reaching law", "[controllers]") {
  // Along the closed loop of the nominal plant, the derivation in nftsmc.hpp gives
  //   ds/dt = -beta r2 |de|^(r2-1) (k s + eps sat(s))     (reaching law 19, scaled).
  // ds/dt here is a central difference of s(e(t), de(t)) over one RK4 step forward and
  // one backward of h = 1e-7 s. Its truncation error is h^2 |d3s| / 6 ~ h^2 lambda^2 / 6
  // relative, lambda the decay rate of s: beta r2 (k + eps / delta) |de|^(r2-1), below
  // 1e4 1/s inside the boundary layer (2e2 outside), so below 2e-7. Rounding: eps |q1|
  // / h ~ 1e-8 on e and de, times ds/de and ds/d(de) < 20: ~1e-7 absolute against
  // |ds/dt| > 10 here. Tolerance 1e-6 relative. (States are chosen with s outside a
  // 1e-3 band around +-delta and de away from 0, where s(t) is smooth.)
  const Nftsmc law{};
  const NftsmcParams& p = law.p;
  const double h = 1e-7;
  // (e, de) outside the boundary layer, and one (e found by bisection) inside it.
  std::vector<std::pair<double, double>> points = {{0.3, 0.5}, {-0.05, 0.5}, {0.2, -1.2}, {-0.4, -0.3}};
  {
    const double de = 0.2, target = 0.004;  // s = 0.004, inside |s| < delta = 0.01
    double lo = -1, hi = 1;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (nftsmc_surface(p, mid, de) < target ? lo : hi) = mid;
    }
    points.push_back({0.5 * (lo + hi), de});
  }
  for (const double t0 : {0.4, 1.3, 2.1})
    for (const auto& [e0, de0] : points) {
      const Vec6 x0 = state_with_errors(t0, e0, de0);
      auto s_at = [&](double t, const Vec6& x) {
        const auto [e, de] = errors(t, x);
        return nftsmc_surface(p, e, de);
      };
      const double s0 = s_at(t0, x0);
      REQUIRE(std::abs(std::abs(s0) - p.delta) > 1e-3);
      const double ds = (s_at(t0 + h, rk4_step(law, t0, x0, h)) - s_at(t0 - h, rk4_step(law, t0, x0, -h))) / (2 * h);
      const double sat_s = std::clamp(s0 / p.delta, -1.0, 1.0);  // eq. (21)
      const double want = -p.beta * p.r2 * std::pow(std::abs(de0), p.r2 - 1) * (p.k * s0 + p.epsilon * sat_s);
      INFO("t " << t0 << " e " << e0 << " de " << de0 << ": s " << s0 << ", ds/dt " << ds << ", reaching law " << want);
      CHECK(std::abs(ds - want) <= 1e-6 * std::abs(want));
      // The law's eq. (17): the terms are below 3 in size, so a few roundings are 1e-15.
      CHECK(std::abs(law.surface(e0, de0) - s0) <= 1e-14);
    }
}

TEST_CASE("SMC in closed loop: s_r = de + c e and dde/dt follows eq. (23)", "[controllers]") {
  // With tau of eq. (23) on the nominal plant, dde = -(eps1 de + eps2 s_r + eps3 sign(s_r)).
  // dde by central differences of de(t) over RK4 steps of h = 1e-6 s: the closed-loop
  // rates are O(1) 1/s, so the truncation error h^2 |d3de| / 6 is ~1e-11 relative to
  // the O(1e2) reference terms; rounding eps |dq1| / h ~ 1e-9. Tolerance 1e-6 (1 + |dde|).
  Smc law{};
  law.p.c = 2.5;  // not 1, so that e and de cannot be swapped unnoticed
  CHECK(law.surface(0.2, -0.7) == Approx(-0.7 + 2.5 * 0.2));
  CHECK(law.surface(-0.1, 0.0) == Approx(-0.25));
  const double h = 1e-6;
  for (const double t0 : {0.4, 1.3, 2.1})
    for (const auto& [e0, de0] : std::vector<std::pair<double, double>>{{0.2, -0.7}, {-0.3, 0.2}, {0.05, 0.4}}) {
      const Vec6 x0 = state_with_errors(t0, e0, de0);
      const double sr = de0 + law.p.c * e0;
      REQUIRE(std::abs(sr) > 1e-3);  // sign(s_r) is constant over the step
      const double dde = (errors(t0 + h, rk4_step(law, t0, x0, h)).second -
                          errors(t0 - h, rk4_step(law, t0, x0, -h)).second) / (2 * h);
      const double want = -(law.p.eps1 * de0 + law.p.eps2 * sr + law.p.eps3 * sign(sr));
      INFO("t " << t0 << " e " << e0 << " de " << de0 << ": dde " << dde << ", eq. (23) " << want);
      CHECK(std::abs(dde - want) <= 1e-6 * (1 + std::abs(want)));
    }
}

TEST_CASE("Sign conventions: a positive error is driven back down by both laws", "[controllers]") {
  // e = q1 - q1_ref (eq. 15a): link 1 ahead of the reference gives e > 0, and the
  // closed loop brings it back. Over 0.5 s of closed loop (RK4, 1e-4 s steps) from
  // e = +-0.1, de = 0, |e| must shrink by 10 % at least for both laws and either sign
  // (the SMC's, the slower: e'' = -(c eps2 e + eps3) at de = 0 takes off 25 % in 0.5 s;
  // a flipped sign anywhere in a law makes |e| grow instead).
  const Vec6 probe = state_with_errors(1.0, 0.1, -0.2);
  const auto [e, de] = errors(1.0, probe);
  const TrackingInput in = tracking_input(kPlant, probe, kRef(1.0));
  CHECK(in.e == Approx(e));
  CHECK(in.de == Approx(de));
  CHECK(in.e > 0);
  CHECK(in.de < 0);
  auto shrinks = [](const auto& law, double e0) {
    double t = 1.0;
    Vec6 x = state_with_errors(t, e0, 0.0);
    for (int k = 0; k < 5000; ++k, t += 1e-4) x = rk4_step(law, t, x, 1e-4);
    const double e1 = errors(t, x).first;
    INFO("e from " << e0 << " to " << e1);
    return std::abs(e1) < 0.9 * std::abs(e0);
  };
  for (const double e0 : {0.1, -0.1}) {
    CHECK(shrinks(Nftsmc{}, e0));
    CHECK(shrinks(Smc{}, e0));
  }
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
