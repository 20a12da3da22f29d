// The open-loop refinement (optimisation/open_loop_refinement.hpp): its Jacobian is the
// flight's derivative, Newton on the torques makes a disturbed nominal's open-loop flight
// arrive again, inside the torque bound, as an independent integrator confirms; and the
// extended-precision flight it drives converges where double precision scatters (the
// extended model itself: test_model.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "swingup/io/config.hpp"
#include "swingup/io/nominal_file.hpp"
#include "swingup/optimisation/open_loop_refinement.hpp"
#include "swingup/trajectory/nominal.hpp"

using namespace swingup;

namespace {
const std::string kSource = SWINGUP_SOURCE_DIR;
struct Case2 {
  Config cfg = load_config(kSource + "/configs/limited/effort/case2.toml");
  PlantCoefficients c = coefficients(cfg.problem.plant);
  collocation::Samples<6> s = read_nominal_file(kSource + "/configs/nominals/effort/case2.json").samples;
  Vec6 target = cfg.problem.target();
  double h() const { return s.T / s.samples(); }
};
}  // namespace

TEST_CASE("The open-loop terminal Jacobian matches central differences of the flight", "[refinement]") {
  // Each difference moves x(t_s) by about 1e-2: far above the flight's rounding amplified
  // to t_s (about 1e-9 here) and, as measured on case 3 with gains of 6e4 per N m, still in
  // the linear range (relative error 4e-5). The Jacobian is RK4's at 32 steps per sample,
  // the flight Fehlberg's: their maps differ by far less than the 1e-3 asked.
  const Case2 p;
  std::vector<Vec6> x, xp, xm;
  REQUIRE(fly_open_loop_fixed(p.c, p.s.u, p.h(), p.s.x.front(), 16, x));
  const Eigen::MatrixXd J = open_loop_terminal_jacobian(p.c, p.s.u, p.h(), x, 32);
  const int N = p.s.samples();
  for (int k : {10, N / 3, N / 2, N - 200, N - 1}) {
    const double eps = 1e-2 / J.col(k).norm();
    std::vector<double> up = p.s.u, um = p.s.u;
    up[k] += eps, um[k] -= eps;
    REQUIRE(fly_open_loop_fixed(p.c, up, p.h(), p.s.x.front(), 16, xp));
    REQUIRE(fly_open_loop_fixed(p.c, um, p.h(), p.s.x.front(), 16, xm));
    const Vec6 fd = (xp.back() - xm.back()) / (2 * eps);
    INFO("sample " << k << ": |J_k| " << J.col(k).norm() << ", difference " << (fd - J.col(k)).norm());
    CHECK((fd - J.col(k)).norm() <= 1e-3 * J.col(k).norm());
  }
}

TEST_CASE("Refinement makes a clipped nominal's open-loop flight arrive inside the bound", "[refinement]") {
  // The minimum-effort case-2 nominal clipped 1e-5 N m below its peak misses the target
  // open loop by far more than its own terminal error (7.6e-6); refined under that bound
  // it must arrive again, with the clipped samples held at the bound, and ARKODE (another
  // integrator than the one Newton drove) must agree to within the rounding amplified
  // over the flight (about 1e-7 on this nominal, docs/collocation.md).
  Case2 p;
  double peak = 0;
  for (double u : p.s.u) peak = std::max(peak, std::abs(u));
  const double limit = peak - 1e-5;
  std::vector<int> clipped;
  for (int k = 0; k < p.s.samples(); ++k)
    if (std::abs(p.s.u[k]) > limit) p.s.u[k] = std::copysign(limit, p.s.u[k]), clipped.push_back(k);
  REQUIRE(!clipped.empty());
  const IntegratorOptions verify{1e-12, 1e-12, ErkMethod::Fehlberg78, 100000000};
  const NominalCheck before = check_nominal(p.c, p.s, p.target, verify);
  const OpenLoopRefinementReport r = refine_open_loop(p.c, p.s, p.target, limit);
  const NominalCheck after = check_nominal(p.c, p.s, p.target, verify);
  INFO("terminal error " << before.terminal_error_l1 << " -> " << r.error_after << " (ARKODE " << after.terminal_error_l1
                         << ") in " << r.iterations << " steps; clipped samples " << clipped.size());
  CHECK(before.terminal_error_l1 > 1e-4);
  CHECK(r.applied);
  CHECK(r.error_after <= 1e-9);  // the flight's own rounding floor here: 6e-11 to 2e-10
  CHECK(after.terminal_error_l1 < 1e-6);
  CHECK(after.max_defect < 1e-8);
  CHECK(after.max_torque <= limit);
  for (int k : clipped) CHECK(std::abs(p.s.u[k]) == limit);
  CHECK(p.s.x.back() == p.target);
}

TEST_CASE("Refinement leaves a nominal it cannot make arrive untouched", "[refinement]") {
  // With one Newton step the clipped nominal cannot reach the acceptance: nothing changes.
  Case2 p;
  for (double& u : p.s.u) u = std::clamp(u, -25.0, 25.0);
  const collocation::Samples<6> before = p.s;
  OpenLoopRefinementOptions o;
  o.max_iterations = 1;
  o.acceptance = 1e-12;
  const OpenLoopRefinementReport r = refine_open_loop(p.c, p.s, p.target, 25.0, o);
  CHECK(!r.applied);
  CHECK(p.s.u == before.u);
  for (size_t k = 0; k < before.x.size(); ++k) CHECK(p.s.x[k] == before.x[k]);
}

TEST_CASE("In extended precision the fixed-step flights agree where double ones scatter by rounding", "[refinement]") {
  // Case 2's ensemble nominal amplifies a sample's error about 1e6-fold by t_s. Its flights
  // at 8, 16 and 32 fixed 8th-order steps per sample differ by truncation (which falls
  // 256-fold per halving) and by rounding amplified to t_s. In double the rounding
  // dominates, so the terminal states scatter without converging; in long double (11 more
  // bits) they must agree to within 1e-8, and the double ones must scatter far more.
  const Config cfg = load_config(kSource + "/configs/limited/case2.toml");
  const PlantCoefficients c = coefficients(cfg.problem.plant);
  const collocation::Samples<6> s = read_nominal_file(kSource + "/configs/nominals/case2.json").samples;
  const double h = s.T / s.samples();
  std::vector<Vec6> x;
  std::vector<Vec6> dbl, ext;
  for (int steps : {8, 16, 32}) {
    REQUIRE(fly_open_loop_fixed(c, s.u, h, s.x.front(), steps, x, Precision::Double));
    dbl.push_back(x.back());
    REQUIRE(fly_open_loop_fixed(c, s.u, h, s.x.front(), steps, x, Precision::Extended));
    ext.push_back(x.back());
  }
  auto spread = [](const std::vector<Vec6>& v) {
    double m = 0;
    for (const Vec6& a : v)
      for (const Vec6& b : v) m = std::max(m, (a - b).cwiseAbs().sum());
    return m;
  };
  INFO("terminal states' spread (L1): double " << spread(dbl) << ", extended " << spread(ext));
  CHECK(spread(ext) < 1e-8);
  CHECK(spread(dbl) > 100 * spread(ext));
}

TEST_CASE("Refinement stops where Newton's convergence turns linear, below what the flight resolves", "[refinement]") {
  // The shipped ensemble case-2 nominal with every seventh torque nudged by 1e-6 N m:
  // Newton removes the miss quadratically (1.7 -> 1.7e-2 -> 6.9e-6 -> 2e-8), then only
  // halves it a step. Below 1e-8, flights at 8 and 32 steps per sample no longer agree
  // (docs/collocation.md, 'Open-loop refinement'): the refinement must stop there, within
  // its acceptance, instead of taking the rest of its 20 steps; with stall_ratio 1 it would go on.
  const Config cfg = load_config(kSource + "/configs/limited/case2.toml");
  const PlantCoefficients c = coefficients(cfg.problem.plant);
  collocation::Samples<6> s = read_nominal_file(kSource + "/configs/nominals/case2.json").samples;
  for (size_t k = 0; k < s.u.size(); k += 7) s.u[k] += 1e-6;
  collocation::Samples<6> again = s;
  const double limit = cfg.closed_loop.actuator.torque_limit;
  const OpenLoopRefinementReport r = refine_open_loop(c, s, cfg.problem.target(), limit);
  INFO("terminal errors: " << Catch::Detail::stringify(r.history));
  REQUIRE(r.history.size() >= 2);
  CHECK(r.applied);
  CHECK(r.stalled);
  CHECK_FALSE(r.converged);
  CHECK(r.history.size() < 10);
  CHECK(r.history.back() > 0.5 * r.history[r.history.size() - 2]);
  CHECK(r.error_after < 1e-8);
  OpenLoopRefinementOptions on;
  on.stall_ratio = 1;
  on.max_iterations = static_cast<int>(r.history.size()) + 1;
  const OpenLoopRefinementReport m = refine_open_loop(c, again, cfg.problem.target(), limit, on);
  CHECK_FALSE(m.stalled);
  CHECK(m.history.size() == r.history.size() + 1);  // the same steps, and one more
}
