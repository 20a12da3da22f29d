// Physics checks of the Lagrangian model (eq. 1-5) against the energies of the links
// themselves, computed independently of M, C and G.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "swingup/numerics/integrator.hpp"
#include "swingup/model/model.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "swingup/numerics/vector_math.hpp"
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

namespace {
// The model computed from the links themselves, independently of M, G and the
// coefficients: link i's centre of mass is at sum_{j<i} L_j u(theta_j) + l_i u(theta_i),
// u(theta) = (-sin theta, cos theta) (theta from the upward vertical, counter-clockwise
// positive), and it turns at omega_i = dtheta_i.
struct LinkPoints {
  Eigen::Matrix<double, 2, 3> p, v;  // centre-of-mass positions and velocities
  Vec3 w;                            // angular velocities
};
LinkPoints link_points(const PlantParams& P, const Vec3& q, const Vec3& dq) {
  LinkPoints r;
  Eigen::Vector2d joint = Eigen::Vector2d::Zero(), vjoint = Eigen::Vector2d::Zero();
  double th = 0.0, w = 0.0;
  for (int i = 0; i < 3; ++i) {
    th += q(i);
    w += dq(i);
    const Eigen::Vector2d u(-std::sin(th), std::cos(th)), du(-std::cos(th) * w, -std::sin(th) * w);
    r.p.col(i) = joint + P.l(i) * u;
    r.v.col(i) = vjoint + P.l(i) * du;
    r.w(i) = w;
    joint += P.L(i) * u;
    vjoint += P.L(i) * du;
  }
  return r;
}
// T = sum_i m_i |v_i|^2 / 2 + J_i omega_i^2 / 2 (J about the centre of mass).
double link_kinetic_energy(const PlantParams& P, const Vec3& q, const Vec3& dq) {
  const LinkPoints r = link_points(P, q, dq);
  double T = 0.0;
  for (int i = 0; i < 3; ++i) T += 0.5 * P.m(i) * r.v.col(i).squaredNorm() + 0.5 * P.J(i) * r.w(i) * r.w(i);
  return T;
}
// V = g sum_i m_i y_i, heights above joint 1.
double link_potential_energy(const PlantParams& P, const Vec3& q) {
  const LinkPoints r = link_points(P, q, Vec3::Zero());
  return P.g * P.m.dot(r.p.row(1).transpose());
}
// Central-difference gradient of a scalar function of a Vec3.
template <class Fn>
Vec3 central_gradient(const Fn& fn, const Vec3& x, double h) {
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 a = x, b = x;
    a(i) += h;
    b(i) -= h;
    g(i) = (fn(a) - fn(b)) / (2 * h);
  }
  return g;
}
// Plants around Table 2, each parameter scaled in [0.5, 1.5], so that a coefficient
// which happens to be right for one parameter set only is caught.
PlantParams random_plant(std::mt19937_64& rng) {
  PlantParams P;
  P.m = P.m.cwiseProduct(random_vec3(rng, 0.5, 1.5));
  P.L = P.L.cwiseProduct(random_vec3(rng, 0.5, 1.5));
  P.l = P.l.cwiseProduct(random_vec3(rng, 0.5, 1.5));
  P.J = P.J.cwiseProduct(random_vec3(rng, 0.5, 1.5));
  P.g *= std::uniform_real_distribution<double>(0.5, 1.5)(rng);
  return P;
}
}  // namespace

TEST_CASE("M(q) is the Hessian in dq of the links' kinetic energy", "[model]") {
  std::mt19937_64 rng(2);
  // T is exactly quadratic in dq, so the four-point second difference has no
  // truncation error for any h; its rounding error is about 4 eps |T| / (4 h^2) with
  // |T| < 1e3 here: below 1e-12 at h = 0.5, and 1e-10 leaves a wide margin.
  const double h = 0.5;
  for (int n = 0; n < 50; ++n) {
    const PlantParams P = n == 0 ? PlantParams{} : random_plant(rng);
    const PlantCoefficients c = coefficients(P);
    const Vec3 q = random_vec3(rng, -7, 7), dq = random_vec3(rng, -5, 5);
    const Mat3 M = mass_matrix(c, q);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        auto T = [&](double a, double b) {
          Vec3 v = dq;
          v(i) += a;
          v(j) += b;
          return link_kinetic_energy(P, q, v);
        };
        const double hess = (T(h, h) - T(h, -h) - T(-h, h) + T(-h, -h)) / (4 * h * h);
        INFO("plant " << n << " entry (" << i << ", " << j << ")");
        CHECK(hess == Approx(M(i, j)).margin(1e-10));
      }
    // And the model's own energy function is that energy (same rounding argument).
    CHECK(kinetic_energy(c, q, dq) == Approx(link_kinetic_energy(P, q, dq)).epsilon(1e-12).margin(1e-10));
  }
}

TEST_CASE("G(q) is the gradient of the links' potential energy", "[model]") {
  std::mt19937_64 rng(3);
  // Central differences: truncation h^2 |d3V| / 6 and rounding eps |V| / h, with |V| and
  // the third derivative d3V below 3e2 on these plants: about 5e-9 each at h = 1e-5;
  // the margin is 1e-7.
  const double h = 1e-5;
  for (int n = 0; n < 50; ++n) {
    const PlantParams P = n == 0 ? PlantParams{} : random_plant(rng);
    const PlantCoefficients c = coefficients(P);
    const Vec3 q = random_vec3(rng, -7, 7);
    const Vec3 G = gravity(c, q);
    const Vec3 grad = central_gradient([&](const Vec3& qq) { return link_potential_energy(P, qq); }, q, h);
    for (int i = 0; i < 3; ++i) {
      INFO("plant " << n << " entry " << i);
      CHECK(grad(i) == Approx(G(i)).margin(1e-7));
    }
    CHECK(potential_energy(c, q) == Approx(link_potential_energy(P, q)).margin(1e-10));
  }
}

TEST_CASE("The Coriolis vector C dq is the Lagrangian velocity term of the links' energy", "[model]") {
  // Eq. (1)-(2) from the links' kinetic energy: C dq = (d/dq (dT/ddq)) dq - dT/dq.
  // dT/ddq by central differences in dq (exact for a quadratic; rounding eps |T| / h
  // ~ 1e-13 at h = 0.5); the q-derivatives by central differences at h = 1e-5. With
  // |dq_i| < 2 (|dq| < 3.5): |T| < 1e2, and T's q-dependent part (b_ij cos terms,
  // below 40 J) has third derivatives below 40 |dq|^3 < 2e3, so the truncation
  // h^2 |d3T| / 6 is below 4e-8 and the rounding eps |T| / h below 3e-9. Margin 1e-6.
  std::mt19937_64 rng(6);
  const double hv = 0.5, hq = 1e-5;
  for (int n = 0; n < 30; ++n) {
    const PlantParams P = n == 0 ? PlantParams{} : random_plant(rng);
    const PlantCoefficients c = coefficients(P);
    const Vec3 q = random_vec3(rng, -7, 7), dq = random_vec3(rng, -2, 2);
    auto momentum = [&](const Vec3& qq) {  // dT/ddq at (qq, dq)
      return central_gradient([&](const Vec3& v) { return link_kinetic_energy(P, qq, v); }, dq, hv);
    };
    const Vec3 dp = (momentum(q + hq * dq) - momentum(q - hq * dq)) / (2 * hq);
    const Vec3 dTdq = central_gradient([&](const Vec3& qq) { return link_kinetic_energy(P, qq, dq); }, q, hq);
    const Vec3 want = dp - dTdq, got = coriolis(c, q, dq);
    INFO("plant " << n << ": C dq " << got.transpose() << ", Lagrangian " << want.transpose());
    CHECK((got - want).norm() <= 1e-6);
    CHECK(want.norm() > 1e-2);  // a test of something: the velocity term is not negligible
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

namespace {
// A random state with swing-up-sized velocities (the passive links reach 40 rad/s), angles
// in [-angles, angles] and a torque in [-torque, torque].
std::pair<Vec6, double> swing_up_state(std::mt19937_64& rng, double angles, double torque) {
  std::uniform_real_distribution<double> a(-angles, angles), r(-40.0, 40.0), t(-torque, torque);
  Vec6 x;
  x << a(rng), a(rng), a(rng), r(rng), r(rng), r(rng);
  return {x, t(rng)};
}
}  // namespace

TEST_CASE("The linearisation away from equilibrium matches finite differences", "[model][linear]") {
  // Random states with swing-up-sized velocities (the passive links reach 40 rad/s) and
  // torques; central differences with a step of 1e-6 are accurate to ~1e-9 relative here.
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const auto [x, u] = swing_up_state(rng, 4.0, 300.0);
    const Linearisation lin = linearise(kC, x, u);
    Mat6 A;
    for (int j = 0; j < 6; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
      Vec6 a = x, b = x;
      a(j) += h;
      b(j) -= h;
      A.col(j) = (state_derivative(kC, a, u) - state_derivative(kC, b, u)) / (2 * h);
    }
    // dx/dt is affine in the torque, so a large step has no truncation error and keeps
    // the rounding error (eps |dx/dt| / step) far below the tolerance.
    const Vec6 B = (state_derivative(kC, x, u + 1.0) - state_derivative(kC, x, u - 1.0)) / 2.0;
    INFO("state " << x.transpose() << ", torque " << u);
    CHECK((A - lin.A).norm() < 1e-7 * lin.A.norm());
    CHECK((B - lin.B).norm() < 1e-9 * lin.B.norm());
  }
  // At an equilibrium it is the equilibrium linearisation.
  const Linearisation eq = linearise_at_equilibrium(kC, Vec3(0, -2 * kPi, 2 * kPi));
  const Linearisation any = linearise(kC, (Vec6() << 0, -2 * kPi, 2 * kPi, 0, 0, 0).finished(), 0.0);
  CHECK((eq.A - any.A).norm() < 1e-12 * eq.A.norm());
}

TEST_CASE("The upright is unstable and controllable from joint 1", "[model][linear]") {
  const Linearisation lin = linearise_at_equilibrium(kC, Vec3(0, -2 * kPi, 2 * kPi));
  Eigen::EigenSolver<Mat6> es(lin.A);
  const auto ev = es.eigenvalues();
  CHECK(ev.real().maxCoeff() > 1.0);
  // docs/model.md, 'Linearisation at an upright': +-18.7, +-7.0, +-3.8 1/s.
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

TEST_CASE("The extended-precision model evaluates the same equations as the double one", "[refinement][model]") {
  // state_derivative_extended is what the extended flights integrate: on swing-up-sized
  // states it must agree with state_derivative to double's rounding of the same terms.
  std::mt19937_64 rng(11);
  for (int i = 0; i < 200; ++i) {
    const auto [x, u] = swing_up_state(rng, 7.0, 186.0);
    const Vec6 d = state_derivative(kC, x, u);
    const Vec6 e = state_derivative_extended(kC, x.cast<long double>(), u).cast<double>();
    INFO("state " << x.transpose() << ", difference " << (d - e).cwiseAbs().maxCoeff());
    CHECK((d - e).cwiseAbs().maxCoeff() <= 1e-12 * (1 + d.cwiseAbs().maxCoeff()));
  }
}

// |value - exact| in units of the last place of exact rounded to double.
static double ulp_error(double value, long double exact) {
  const double r = static_cast<double>(exact);
  const double ulp = std::nextafter(std::fabs(r), INFINITY) - std::fabs(r);
  return static_cast<double>(std::fabs(static_cast<long double>(value) - exact) / ulp);
}

TEST_CASE("sincos3 and exp4 are within 4 ulp of sin, cos and exp, whichever path the CPU takes", "[model]") {
  // The model's only transcendental calls (swingup/numerics/vector_math.hpp). The reference is
  // long double sinl/cosl rounded to double; the passive links tumble to hundreds of
  // radians, so the range reaches 1e4.
  INFO("vectorised: " << vector_math_is_vectorised());
  std::mt19937_64 rng(5);
  double worst = 0.0;
  for (const double scale : {1e-6, 1.0, kPi, 30.0, 1e4}) {
    std::uniform_real_distribution<double> u(-scale, scale);
    for (int i = 0; i < 20000; ++i) {
      const double q[3] = {u(rng), u(rng), u(rng)};
      const SinCos3 r = sincos3(q[0], q[1], q[2]);
      for (int k = 0; k < 3; ++k) {
        const long double x = q[k];
        worst = std::max({worst, ulp_error(r.s[k], std::sin(x)), ulp_error(r.c[k], std::cos(x))});
      }
    }
  }
  INFO("worst error " << worst << " ulp");
  CHECK(worst <= 4.0);
  // exp4 over eq. (6)'s exponents: Gaussian bumps (down to the underflow), the smooth
  // step's -k t, and a few positive values.
  double worst_exp = 0.0;
  std::uniform_real_distribution<double> e(-745.0, 5.0);
  for (int i = 0; i < 20000; ++i) {
    const double x[4] = {e(rng), e(rng) * 1e-3, -std::fabs(e(rng)) * 1e-6, e(rng) * 0.1};
    const Exp4 r = exp4(x[0], x[1], x[2], x[3]);
    for (int k = 0; k < 4; ++k) {
      const long double exact = std::exp(static_cast<long double>(x[k]));
      if (exact < 2.3e-308L) continue;  // subnormal results: ulp counting does not apply
      worst_exp = std::max(worst_exp, ulp_error(r.e[k], exact));
    }
  }
  INFO("worst exp error " << worst_exp << " ulp");
  CHECK(worst_exp <= 4.0);
  // sin odd and cos even, exactly: the model's mirror symmetry (q -> -q) rests on it.
  const SinCos3 p = sincos3(0.7, -0.7, 2.0), n = sincos3(-0.7, 0.7, -2.0);
  for (int k = 0; k < 3; ++k) {
    CHECK(n.s[k] == -p.s[k]);
    CHECK(n.c[k] == p.c[k]);
  }
}

TEST_CASE("tanh4 and log_cos4 are within 4 ulp, lane by lane, whichever path the CPU takes", "[model]") {
  // The friction's tanh (its argument dq / coulomb_width reaches 1e6 on a fast joint) and
  // Box-Muller's log of (0, 1) and cos of [0, 2 pi): each lane's value must not depend on
  // the other lanes, since a trial's friction is computed three joints a call alone and
  // one joint of four trials a call in lanes.
  INFO("vectorised: " << vector_math_is_vectorised());
  std::mt19937_64 rng(6);
  double worst_tanh = 0.0, worst_log = 0.0, worst_cos = 0.0;
  long lane_dependent = 0;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double scale : {1e-9, 1e-3, 0.5, 3.0, 30.0, 1e6}) {
    std::uniform_real_distribution<double> t(-scale, scale);
    for (int i = 0; i < 20000; ++i) {
      const double x[4] = {t(rng), t(rng), t(rng), t(rng)};
      const Four r = tanh4(x[0], x[1], x[2], x[3]);
      const Four alone = tanh4(x[1], 0.0, 0.0, 0.0), moved = tanh4(-7.0, x[1], 1e6, 0.25);
      lane_dependent += alone.v[0] != r.v[1] || moved.v[1] != r.v[1];
      for (int k = 0; k < 4; ++k) worst_tanh = std::max(worst_tanh, ulp_error(r.v[k], std::tanh(static_cast<long double>(x[k]))));
    }
  }
  for (int i = 0; i < 50000; ++i) {
    const double u[4] = {unit(rng), unit(rng) * 1e-12, 1.0 - unit(rng) * 1e-9, 0x1.0p-53},
                 w[4] = {6.283185307179586 * unit(rng), unit(rng), 6.28318530717958, 3.14159};
    const LogCos4 r = log_cos4(u[0], u[1], u[2], u[3], w[0], w[1], w[2], w[3]);
    const double u2[4] = {u[0], 0.5, 0.5, 0.5}, w2[4] = {w[0], 1.0, 1.0, 1.0};
    const LogCos4 r2 = log_cos4(u2[0], u2[1], u2[2], u2[3], w2[0], w2[1], w2[2], w2[3]);
    lane_dependent += r2.log.v[0] != r.log.v[0] || r2.cos.v[0] != r.cos.v[0];
    for (int k = 0; k < 4; ++k) {
      worst_log = std::max(worst_log, ulp_error(r.log.v[k], std::log(static_cast<long double>(u[k]))));
      worst_cos = std::max(worst_cos, ulp_error(r.cos.v[k], std::cos(static_cast<long double>(w[k]))));
    }
  }
  INFO("worst tanh " << worst_tanh << ", log " << worst_log << ", cos " << worst_cos << " ulp");
  CHECK(worst_tanh <= 4.0);
  CHECK(worst_log <= 4.0);
  CHECK(worst_cos <= 4.0);
  CHECK(lane_dependent == 0);
  CHECK(tanh4(0.3, -0.3, 0.0, -0.0).v[1] == -tanh4(0.3, -0.3, 0.0, -0.0).v[0]);  // odd, exactly
  // The closed loop calls no kernel where every argument has |x| >= 20 and takes +-1
  // (Loop::saturated_tanh): the kernel's own value there, so skipping it moves no bit.
  long not_one = 0;
  std::uniform_real_distribution<double> log_big(std::log(20.0), std::log(1e9));
  for (int i = 0; i < 100000; ++i) {
    const double x = std::exp(log_big(rng));
    const Four r = tanh4(x, -x, 20.0, -20.0);
    not_one += r.v[0] != 1.0 || r.v[1] != -1.0 || r.v[2] != 1.0 || r.v[3] != -1.0;
  }
  CHECK(not_one == 0);
}

TEST_CASE("CounterRng::normals are normal()'s draws to a few ulp, each a pure function of its counter", "[model]") {
  CounterRng rng{123, 456};
  const std::uint64_t channels[6] = {10, 11, 12, 13, 14, 15};
  double worst = 0.0, sum = 0.0, sum_sq = 0.0;
  long differ_by_n = 0;
  const int draws = 20000;
  for (std::uint64_t a = 0; a < draws; ++a) {
    double z[4], one[4], shifted[4];
    rng.normals(a, channels, 4, z);
    rng.normals(a, channels + 2, 1, one);      // channel 12 alone
    rng.normals(a, channels + 1, 3, shifted);  // channel 12 in another lane
    differ_by_n += one[0] != z[2] || shifted[1] != z[2];
    for (int k = 0; k < 4; ++k) {
      const double ref = rng.normal(a, channels[k]);
      worst = std::max(worst, std::fabs(z[k] - ref) / std::max(1.0, std::fabs(ref)));
      sum += z[k], sum_sq += z[k] * z[k];
    }
  }
  INFO("worst relative difference from normal(): " << worst);
  CHECK(worst < 1e-14);  // a few ulp of log and cos, through sqrt
  CHECK(differ_by_n == 0);
  const double n = 4.0 * draws, mean = sum / n, var = sum_sq / n - mean * mean;
  CHECK(std::fabs(mean) < 4.0 / std::sqrt(n));  // standard normal: mean 0, variance 1
  CHECK(std::fabs(var - 1.0) < 0.03);
}
