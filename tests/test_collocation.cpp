// Hermite-Simpson collocation (optimisation/hermite_simpson.hpp) on the double
// integrator p'' = u, from rest at 0 to rest at 1, where minimum effort (integral of
// u^2) has closed forms: on [0, T] u = 6/T^2 - 12 t/T^3 and the effort is 12/T^3; under
// |u| <= a the optimum is u = sat_a(b (T/2 - t)) (Pontryagin: the costate of v is
// linear in t; symmetry puts its zero at T/2). The transcription represents a linear
// input and a cubic state exactly, so the unbounded answers are met to the solver's
// tolerance, not to a discretisation error.
#include <catch2/catch.hpp>

#include <cmath>

#include "swingup/optimisation/hermite_simpson.hpp"

using namespace swingup::collocation;
using V2 = Eigen::Vector2d;

namespace {
struct DoubleIntegrator {
  V2 operator()(const V2& x, double u) const { return V2(x(1), u); }
};

Knots<2> straight_line(int N, double T) {
  Knots<2> k;
  k.T = T;
  for (int i = 0; i <= N; ++i) k.x.push_back(V2(static_cast<double>(i) / N, 0.0));
  k.u.assign(N + 1, 0.0);
  k.u_mid.assign(N, 0.0);
  return k;
}

SolveReport run(const Bounds& b, int N, Knots<2>& out) {
  SolveOptions o;
  o.tolerance = 1e-10;
  return solve<2>(DoubleIntegrator{}, V2(0, 0), V2(1, 0), b, straight_line(N, b.T_max), 6.0, o, out);
}

// Effort of u = sat_a(b (1/2 - t)) on [0, 1] with b chosen so that p(1) = 1.
double bounded_effort(double a) {
  auto profile = [a](double b, double& effort) {  // returns p(1) = integral (1 - t) u dt
    double p = 0, e = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) / n, u = std::clamp(b * (0.5 - t), -a, a);
      p += (1 - t) * u / n;
      e += u * u / n;
    }
    effort = e;
    return p;
  };
  double lo = 0, hi = 1e4, e = 0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (profile(mid, e) < 1.0 ? lo : hi) = mid;
  }
  profile(0.5 * (lo + hi), e);
  return e;
}
}  // namespace

TEST_CASE("Collocation meets the minimum-effort double integrator's closed form", "[collocation]") {
  Knots<2> k;
  const SolveReport r = run({0.0, 1.0, 1.0}, 20, k);
  INFO(r.status << ", effort " << r.objective);
  REQUIRE(r.success);
  CHECK(r.objective == Approx(12.0).epsilon(1e-6));
  for (int i = 0; i <= 20; ++i) CHECK(k.u[i] == Approx(6.0 - 12.0 * i / 20.0).margin(1e-5));
  CHECK(r.max_defect < 1e-9);
}

TEST_CASE("Collocation chooses the free final time: effort 12 / T^3 is least at the window's end", "[collocation]") {
  Knots<2> k;
  const SolveReport r = run({0.0, 1.0, 2.0}, 20, k);
  REQUIRE(r.success);
  CHECK(k.T == Approx(2.0).epsilon(1e-6));
  CHECK(r.objective == Approx(1.5).epsilon(1e-5));
}

TEST_CASE("Under an input bound collocation meets the saturated optimum and never exceeds the bound",
          "[collocation]") {
  // a = 4.5 < 6: the bound is active near both ends. The transcription's quadratic input
  // cannot follow the kink of sat() exactly, an O(h^2) error in the effort: at 200
  // intervals about 1e-4 relative; 1e-3 is asked.
  Knots<2> k;
  const double a = 4.5;
  const SolveReport r = run({a, 1.0, 1.0}, 200, k);
  REQUIRE(r.success);
  const double exact = bounded_effort(a);
  INFO("effort " << r.objective << ", closed form " << exact);
  CHECK(r.objective == Approx(exact).epsilon(1e-3));
  CHECK(r.objective > 12.0);  // the bound costs effort
  for (double u : k.u) CHECK(std::abs(u) <= a + 1e-9);
  for (double u : k.u_mid) CHECK(std::abs(u) <= a + 1e-9);
}

TEST_CASE("An infeasible bound is reported, not returned as a solution", "[collocation]") {
  // From rest to rest over distance 1 under |u| <= a takes at least 2 / sqrt(a): with
  // a = 1 and T = 1 there is no solution.
  Knots<2> k;
  const SolveReport r = run({1.0, 1.0, 1.0}, 20, k);
  INFO(r.status << ", defect " << r.max_defect);
  CHECK_FALSE(r.success);
  CHECK(r.max_defect > 1e-3);
}

#include "swingup/io/config.hpp"
#include "swingup/optimisation/collocation.hpp"

TEST_CASE("The re-integration check finds a corrupted knot", "[collocation]") {
  // Knots sampled from the shipped case-2 trajectory (a dynamically consistent motion:
  // eq. 6 with its eq. 10 prediction and inverse-dynamics torque) have small interval
  // defects; one knot's dq2 moved by 1e-3 rad/s shows up in the interval that starts
  // there, at about that size (one interval of 3 ms barely amplifies it).
  const swingup::Config cfg = swingup::load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  const int N = 1000;
  Knots<6> k = swingup::guess_from_trajectory(cfg.problem, cfg.trajectory, N);
  const swingup::PlantCoefficients c = swingup::coefficients(cfg.problem.plant);
  swingup::Vec6 target;
  target << cfg.problem.q_target, swingup::Vec3::Zero();
  const swingup::IntegratorOptions verify{1e-12, 1e-12, swingup::ErkMethod::Fehlberg78, 10000000};
  const swingup::CollocationCheck clean = swingup::check_knots(c, k, target, verify);
  k.x[400](4) += 1e-3;
  const swingup::CollocationCheck bad = swingup::check_knots(c, k, target, verify);
  INFO("clean " << clean.max_defect << " at " << clean.worst_interval << ", corrupted " << bad.max_defect << " at "
                << bad.worst_interval);
  CHECK(clean.max_defect < 1e-4);
  CHECK((bad.worst_interval == 399 || bad.worst_interval == 400));
  CHECK(bad.max_defect > 5e-4);
  CHECK(bad.max_defect < 5e-3);
}
