// Eq. (6): boundary conditions (eq. 9) and exact derivatives.
#include <catch2/catch.hpp>

#include <random>

#include "swingup/trajectory/trajectory.hpp"

using namespace swingup;

namespace {
ActiveTrajectory random_trajectory(std::mt19937_64& rng, int n_gauss) {
  std::uniform_real_distribution<double> A(-10, 10), c(0, 3), s(0.05, 1), k(1, 10);
  ActiveTrajectory tr;
  tr.q1s = -3.14159265358979323846;
  tr.q1f = 0.0;
  tr.p.n_gauss = n_gauss;
  tr.p.ts = 2.7;
  for (int i = 0; i < n_gauss; ++i) {
    tr.p.A[i] = A(rng);
    tr.p.t[i] = c(rng);
    tr.p.s[i] = s(rng);
  }
  tr.p.k = k(rng);
  return tr;
}
}  // namespace

TEST_CASE("Eq. 9: the trajectory starts at rest at q1s and ends at rest at q1f", "[trajectory]") {
  std::mt19937_64 rng(11);
  for (int n = 0; n < 100; ++n) {
    ActiveTrajectory tr = random_trajectory(rng, 2);
    tr.q1f = std::uniform_real_distribution<double>(-20, 20)(rng);
    const ReferenceSample r0 = tr(0.0);
    CHECK(r0.q == Approx(tr.q1s).margin(1e-14));
    CHECK(r0.dq == Approx(0.0).margin(1e-14));
    const ReferenceSample rinf = tr(60.0);  // k >= 1 and Gaussians centred in [0, 3]
    CHECK(rinf.q == Approx(tr.q1f).margin(1e-9));
    CHECK(rinf.dq == Approx(0.0).margin(1e-9));
  }
}

TEST_CASE("The trajectory's derivatives match central finite differences", "[trajectory]") {
  std::mt19937_64 rng(12);
  const double h = 1e-5;
  for (int n_gauss : {2, 4}) {
    for (int n = 0; n < 100; ++n) {
      const ActiveTrajectory tr = random_trajectory(rng, n_gauss);
      const double t = std::uniform_real_distribution<double>(0.01, 3.5)(rng);
      const ReferenceSample r = tr(t), a = tr(t + h), b = tr(t - h);
      const double scale = 1.0 + std::abs(r.dq) + std::abs(r.ddq);
      CHECK((a.q - b.q) / (2 * h) == Approx(r.dq).margin(1e-5 * scale));
      CHECK((a.dq - b.dq) / (2 * h) == Approx(r.ddq).margin(1e-5 * scale));
    }
  }
}

TEST_CASE("The printed eq. 7 is not the derivative of eq. 6 (docs/paper-deviations.md, 'Derivatives of eq. (6) (eq. 7-8)')", "[trajectory]") {
  // The smooth-step term's velocity, integrated from 0 to infinity, must give
  // -(q1s - q1f). The exact derivative does; this guards against eq. 7 creeping in.
  ActiveTrajectory tr;
  tr.q1s = -3.14159265358979323846;
  tr.q1f = 0.0;
  tr.p.n_gauss = 1;
  tr.p.A[0] = 0.0;
  tr.p.s[0] = 1.0;
  tr.p.k = 4.5;
  double integral = 0.0;
  const double dt = 1e-4;
  for (double t = 0; t < 30.0; t += dt) integral += 0.5 * (tr(t).dq + tr(t + dt).dq) * dt;
  CHECK(integral == Approx(-(tr.q1s - tr.q1f)).margin(1e-6));
}

TEST_CASE("pack and unpack are inverse and names follow the paper's order", "[trajectory]") {
  std::mt19937_64 rng(13);
  const ActiveTrajectory tr = random_trajectory(rng, 3);
  double v[3 * kMaxGaussians + 2];
  pack(tr.p, v);
  const TrajectoryParams back = unpack(v, 3);
  double w[3 * kMaxGaussians + 2];
  pack(back, w);
  for (int i = 0; i < tr.p.size(); ++i) CHECK(v[i] == w[i]);
  CHECK(param_name(0, 2) == "ts");
  CHECK(param_name(1, 2) == "A1");
  CHECK(param_name(2, 2) == "A2");
  CHECK(param_name(3, 2) == "t1");
  CHECK(param_name(6, 2) == "s2");
  CHECK(param_name(7, 2) == "k");
}

TEST_CASE("The terminal correction keeps the start at rest and has exact derivatives", "[trajectory]") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> coef(-0.5, 0.5);
  const double h = 1e-5;
  for (int power : {2, 3, 4, 8}) {
    for (int n = 0; n < 50; ++n) {
      ActiveTrajectory tr = random_trajectory(rng, 2);
      const ActiveTrajectory plain = tr;
      tr.p.correction.terms = 1 + n % 24;
      tr.p.correction.power = power;
      for (int j = 0; j < tr.p.correction.terms; ++j) tr.p.correction.c[j] = coef(rng);
      // Start: the envelope (t/ts)^m, m >= 2, leaves q1(0) and dq1(0) unchanged.
      CHECK(tr(0.0).q == Approx(tr.q1s).margin(1e-14));
      CHECK(tr(0.0).dq == Approx(0.0).margin(1e-14));
      // At t_s the envelope is 1 and every T_j(1) = 1: q1 moves by sum c_j.
      double sum = 0;
      for (int j = 0; j < tr.p.correction.terms; ++j) sum += tr.p.correction.c[j];
      CHECK(tr(tr.p.ts).q - plain(tr.p.ts).q == Approx(sum).margin(1e-12));
      const double t = std::uniform_real_distribution<double>(0.01, tr.p.ts)(rng);
      const ReferenceSample r = tr(t), a = tr(t + h), b = tr(t - h);
      const double scale = 1.0 + std::abs(r.dq) + std::abs(r.ddq);
      CHECK((a.q - b.q) / (2 * h) == Approx(r.dq).margin(1e-5 * scale));
      CHECK((a.dq - b.dq) / (2 * h) == Approx(r.ddq).margin(1e-5 * scale));
    }
  }
}
