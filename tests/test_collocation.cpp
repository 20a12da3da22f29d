// Direct multiple shooting (optimisation/multiple_shooting.hpp) on the double
// integrator p'' = u, from rest at 0 to rest at 1. RK4 is exact for it (the motion
// under a held input is a quadratic), so the transcription's optimum is the optimum of
// the discrete problem, which has a closed form: the end state is linear in the knots,
// x_N = G v, and minimum effort h |L v|^2 subject to G v = x_f is a least-norm problem.
// As the grid refines it tends to the continuous optimum u = 6 - 12 t (effort 12).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>

#include "double_integrator.hpp"

#include "swingup/optimisation/multiple_shooting.hpp"

using namespace swingup::collocation;
using V2 = Eigen::Vector2d;
using swingup::test::DoubleIntegrator;
using swingup::test::straight_line;

namespace {
SolveReport run(const ShootingSetup& setup, int N, Samples<2>& out, double objective_scaling = 1.0) {
  SolveOptions o;
  o.tolerance = 1e-10;
  o.objective_scaling = objective_scaling;
  return solve_shooting<2>(DoubleIntegrator{}, V2(0, 0), V2(1, 0), setup, straight_line(N, setup.bounds.T_max), o, out);
}
ShootingSetup with_hessian(ShootingSetup s, Hessian h) {
  s.hessian = h;
  return s;
}

ShootingSetup setup_of(double limit, double T_min, double T_max, int segment) {
  ShootingSetup s;
  s.bounds = {limit, T_min, T_max};
  s.segment = segment;
  s.steps = 1;
  s.input_scale = 6.0;
  return s;
}

// The discrete optimum: held inputs u = L v (knots v at segment ends, each sample the
// knot interpolant at its midpoint), end state G L v.
double discrete_optimum(int N, int M, double T, Eigen::VectorXd& v) {
  const int K = (N + M - 1) / M;
  const double h = T / N;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(N, K + 1), G(2, N);
  for (int j = 0; j < N; ++j) {
    const int k = j / M, len = std::min(M, N - k * M);
    const double c = (j - k * M + 0.5) / len;
    L(j, k) = 1 - c, L(j, k + 1) = c;
    const double rest = T - (j + 1) * h;  // time from the sample's end to T
    G(0, j) = h * h / 2 + h * rest, G(1, j) = h;
  }
  const Eigen::MatrixXd A = G * L, W = L.transpose() * L;
  const Eigen::MatrixXd Winv_At = W.ldlt().solve(A.transpose());
  v = Winv_At * (A * Winv_At).ldlt().solve(V2(1, 0));
  return h * (L * v).squaredNorm();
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

TEST_CASE("Shooting meets the discrete minimum-effort optimum of the double integrator", "[collocation]") {
  const Hessian hessian = GENERATE(Hessian::LimitedMemory, Hessian::Exact);
  // Ipopt's objective scaling (collocate's default is 100) moves the path, not the optimum.
  const double scaling = GENERATE(1.0, 100.0);
  for (const int M : {1, 4, 7}) {  // 7 does not divide 40: a shorter last segment
    Samples<2> s;
    const SolveReport r = run(with_hessian(setup_of(0.0, 1.0, 1.0, M), hessian), 40, s, scaling);
    Eigen::VectorXd v;
    const double exact = discrete_optimum(40, M, 1.0, v);
    INFO(swingup::name_of(kHessianNames, hessian) << " Hessian, objective scaling " << scaling << ", segment " << M
                                                 << ": " << r.status << ", effort " << r.effort << ", closed form "
                                                 << exact);
    REQUIRE(r.success);
    CHECK(r.effort == Approx(exact).epsilon(1e-7));
    CHECK(r.max_defect < 1e-9);
    CHECK((s.x.back() - V2(1, 0)).norm() < 1e-12);
    // The first sample holds the knot interpolant at its midpoint.
    const double c = 0.5 / std::min(M, 40);
    CHECK(s.u[0] == Approx((1 - c) * v(0) + c * v(1)).epsilon(1e-6));
  }
}

TEST_CASE("As the grid refines, shooting tends to the continuous optimum", "[collocation]") {
  // Held midpoint values of a linear input lose (h^2 / 12) of the integral of u'^2 =
  // 144 h^2 / 12 in effort: at N = 200, 3e-4 of 12. 1e-3 is asked.
  Samples<2> s;
  const SolveReport r = run(setup_of(0.0, 1.0, 1.0, 5), 200, s);
  REQUIRE(r.success);
  CHECK(r.effort == Approx(12.0).epsilon(1e-3));
  CHECK(s.u[100] == Approx(6.0 - 12.0 * 100.5 / 200).margin(1e-2));
}

TEST_CASE("Shooting chooses the free final time: effort 12 / T^3 is least at the window's end", "[collocation]") {
  // With T free the defects are nonlinear in T (h = T / N): the segments' blocks act.
  const Hessian hessian = GENERATE(Hessian::LimitedMemory, Hessian::Exact);
  INFO(swingup::name_of(kHessianNames, hessian) << " Hessian");
  Samples<2> s;
  const SolveReport r = run(with_hessian(setup_of(0.0, 1.0, 2.0, 4), hessian), 100, s);
  REQUIRE(r.success);
  CHECK(s.T == Approx(2.0).epsilon(1e-6));
  CHECK(r.effort == Approx(1.5).epsilon(1e-3));
}

TEST_CASE("Under an input bound shooting meets the saturated optimum and never exceeds the bound",
          "[collocation]") {
  // a = 4.5 < 6: the bound is active near both ends. The piecewise-linear input with
  // knots every 4 of 400 samples rounds the kink of sat() within one knot interval
  // (0.01 s): about 1e-4 relative in effort; 1e-3 is asked.
  const Hessian hessian = GENERATE(Hessian::LimitedMemory, Hessian::Exact);
  const double scaling = GENERATE(1.0, 100.0);  // the bound's multipliers scale with it
  INFO(swingup::name_of(kHessianNames, hessian) << " Hessian, objective scaling " << scaling);
  Samples<2> s;
  const double a = 4.5;
  const SolveReport r = run(with_hessian(setup_of(a, 1.0, 1.0, 4), hessian), 400, s, scaling);
  REQUIRE(r.success);
  const double exact = bounded_effort(a);
  INFO("effort " << r.effort << ", closed form " << exact);
  CHECK(r.effort == Approx(exact).epsilon(1e-3));
  CHECK(r.effort > 12.0);  // the bound costs effort
  for (double u : s.u) CHECK(std::abs(u) <= a + 1e-9);
}

TEST_CASE("The peak objective finds the bang-bang minimum of max |u|", "[collocation]") {
  // Rest to rest over distance 1 in time 1 needs |u| >= 4 (bang-bang, switching at 1/2).
  // A linear knot interval (0.02 s here) has to cross from +4 to -4, which costs at most
  // about 2 % of the peak.
  ShootingSetup setup = setup_of(0.0, 1.0, 1.0, 4);
  setup.objective.kind = Objective::Peak;
  Samples<2> s;
  const SolveReport r = run(setup, 200, s);
  INFO(r.status << ", peak " << r.peak);
  REQUIRE(r.success);
  CHECK(r.peak >= 4.0 - 1e-9);
  CHECK(r.peak < 4.0 * 1.02);
  Samples<2> e;
  const SolveReport effort = run(setup_of(0.0, 1.0, 1.0, 4), 200, e);
  CHECK(effort.peak > 5.5);  // minimum effort peaks near 6: the objectives differ
}

TEST_CASE("With the exact Hessian a fixed-time double integrator solves as the QP it is", "[collocation]") {
  // RK4 is exact and linear for it, so the segments' second derivatives vanish: the
  // Hessian is the objective's own and Ipopt takes Newton steps on a QP; the limited-
  // memory approximation has to learn the same curvature from 6 pairs.
  Samples<2> a, b;
  const SolveReport lm = run(setup_of(0.0, 1.0, 1.0, 2), 200, a);
  const SolveReport exact = run(with_hessian(setup_of(0.0, 1.0, 1.0, 2), Hessian::Exact), 200, b);
  INFO("iterations: limited-memory " << lm.iterations << ", exact " << exact.iterations);
  REQUIRE(lm.success);
  REQUIRE(exact.success);
  CHECK(exact.effort == Approx(lm.effort).epsilon(1e-8));
  CHECK(exact.iterations < lm.iterations);
}

TEST_CASE("An infeasible bound is reported, not returned as a solution", "[collocation]") {
  // From rest to rest over distance 1 under |u| <= a takes at least 2 / sqrt(a): with
  // a = 1 and T = 1 there is no solution.
  Samples<2> s;
  const SolveReport r = run(setup_of(1.0, 1.0, 1.0, 4), 40, s);
  INFO(r.status << ", defect " << r.max_defect);
  CHECK_FALSE(r.success);
  CHECK(r.max_defect > 1e-3);
}

#include "swingup/io/config.hpp"
#include "swingup/optimisation/collocation.hpp"
#include "swingup/numerics/rk4.hpp"

TEST_CASE("The RK4 map's propagated derivatives match finite differences on the plant", "[collocation]") {
  // The shooting Jacobian: d x_end / d [x, u, h] through one step, from the analytic
  // linearisation, against central differences of the step itself.
  using namespace swingup;
  const PlantCoefficients c = coefficients(PlantParams{});
  const PlantModel plant{&c};
  Vec6 x0;
  x0 << -2.0, 1.5, -0.7, 8.0, -25.0, 30.0;
  const double u0 = 40.0, h0 = 2.5e-4;
  using Row = Eigen::Matrix<double, 1, 8>;
  Row du = Row::Zero(), dh = Row::Zero();
  du(6) = 1, dh(7) = 1;
  auto step = [&](const Vec6& x, double u, double h) {
    Vec6 y = x;
    Eigen::Matrix<double, 6, 8> S = Eigen::Matrix<double, 6, 8>::Zero();
    S.leftCols<6>().setIdentity();
    rk4::step_with_sensitivity<6, 8>(plant, y, u, h, du, dh, S);
    return std::make_pair(y, S);
  };
  const auto [y, S] = step(x0, u0, h0);
  Eigen::Matrix<double, 6, 8> fd;
  for (int j = 0; j < 8; ++j) {
    Vec6 xp = x0, xm = x0;
    double up = u0, um = u0, hp = h0, hm = h0;
    const double e = j < 6 ? 1e-6 : (j == 6 ? 1e-4 : 1e-9);
    if (j < 6) xp(j) += e, xm(j) -= e;
    if (j == 6) up += e, um -= e;
    if (j == 7) hp += e, hm -= e;
    fd.col(j) = (step(xp, up, hp).first - step(xm, um, hm).first) / (2 * e);
  }
  INFO("propagated\n" << S << "\ndifferenced\n" << fd);
  CHECK((S - fd).norm() < 1e-6 * S.norm());
  Vec6 plain = x0;
  rk4::integrate<6>(plant, plain, u0, h0, 1);
  CHECK((plain - y).norm() == 0.0);  // the same arithmetic as the plain step
}

TEST_CASE("The re-integration check finds a corrupted sample", "[collocation]") {
  // Samples of the shipped case-2 trajectory (a dynamically consistent motion: eq. 6
  // with its eq. 10 prediction and the inverse-dynamics torque averaged over each
  // sample) have small defects; one state's dq2 moved by 1e-3 rad/s shows up in the
  // sample that starts there, at about that size (one 0.7 ms sample barely amplifies it).
  const swingup::Config cfg = swingup::load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  const int N = 4000;
  swingup::Samples6 s = swingup::guess_from_trajectory(cfg.problem, cfg.trajectory, N);
  const swingup::PlantCoefficients c = swingup::coefficients(cfg.problem.plant);
  swingup::Vec6 target;
  target << cfg.problem.q_target, swingup::Vec3::Zero();
  const swingup::IntegratorOptions verify{1e-12, 1e-12, swingup::ErkMethod::Fehlberg78, 10000000};
  const swingup::NominalCheck clean = swingup::check_nominal(c, s, target, verify);
  s.x[1600](4) += 1e-3;
  const swingup::NominalCheck bad = swingup::check_nominal(c, s, target, verify);
  INFO("clean " << clean.max_defect << " at " << clean.worst_sample << ", corrupted " << bad.max_defect << " at "
                << bad.worst_sample);
  CHECK(clean.max_defect < 1e-4);
  CHECK((bad.worst_sample == 1599 || bad.worst_sample == 1600));
  CHECK(bad.max_defect > 5e-4);
  CHECK(bad.max_defect < 5e-3);
}

TEST_CASE("The exact Hessian is the derivative of the Lagrangian's gradient", "[collocation]") {
  // eval_h(sigma, lambda) against central differences of sigma grad f + J' lambda from
  // eval_grad_f and eval_jac_g, on the plant: the smoothness term on, a torque that varies
  // from sample to sample, multipliers of both signs; once with lambda = 0 (the
  // objective's part alone) and once with them (the segments' blocks and the T coupling).
  using namespace swingup;
  const PlantCoefficients c = coefficients(PlantParams{});
  const int N = 37;  // segments of 5 and a shorter last one, on a 1 ms grid as in use
  Samples<6> guess;
  guess.T = 0.037;
  for (int k = 0; k <= N; ++k) guess.x.push_back(Vec6::Constant(0.05 * k) + 3.0 * Vec6::Unit(k % 6));
  for (int k = 0; k < N; ++k) guess.u.push_back(30 * std::sin(0.7 * k) + 5.0 * k);
  ShootingSetup setup;
  setup.bounds = {0.0, 0.03, 0.05};
  setup.segment = 5;
  setup.input_scale = 100;
  setup.objective.smoothness = 0.05;
  setup.hessian = Hessian::Exact;
  Ipopt::SmartPtr<ShootingNlp<6, PlantModel>> nlp =
      new ShootingNlp<6, PlantModel>(PlantModel{&c}, guess.x.front(), guess.x.back(), setup, guess);
  Ipopt::Index n, m, nnz, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nnz, nh, style);
  std::vector<double> z(n), val(nh), jac(nnz);
  std::vector<Ipopt::Index> row(nh), col(nh), jr(nnz), jc(nnz);
  nlp->get_starting_point(n, true, z.data(), false, nullptr, nullptr, m, false, nullptr);
  nlp->eval_h(n, z.data(), true, 1.0, m, nullptr, true, nh, row.data(), col.data(), nullptr);
  nlp->eval_jac_g(n, z.data(), true, m, nnz, jr.data(), jc.data(), nullptr);
  const double sigma = 0.7;
  auto lagrangian_gradient = [&](const std::vector<double>& x, const std::vector<double>& lambda) {
    std::vector<double> g(n);
    nlp->eval_grad_f(n, x.data(), true, g.data());
    nlp->eval_jac_g(n, x.data(), true, m, nnz, nullptr, nullptr, jac.data());
    Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(g.data(), n);
    for (Ipopt::Index e = 0; e < nnz; ++e) out(jc[e]) += jac[e] * lambda[jr[e]];
    return out;
  };
  // Each part against its own differences, relative to its own largest entry: the
  // objective's (T, T) entry is far larger than the segments' blocks.
  auto hessian_and_differences = [&](const std::vector<double>& lambda, Eigen::MatrixXd& H, Eigen::MatrixXd& fd) {
    nlp->eval_h(n, z.data(), true, sigma, m, lambda.data(), true, nh, nullptr, nullptr, val.data());
    H = Eigen::MatrixXd::Zero(n, n), fd.resize(n, n);
    for (Ipopt::Index e = 0; e < nh; ++e) {
      REQUIRE(row[e] >= col[e]);  // the lower triangle
      H(row[e], col[e]) += val[e];
      if (row[e] != col[e]) H(col[e], row[e]) += val[e];
    }
    for (Ipopt::Index j = 0; j < n; ++j) {
      std::vector<double> zp = z, zm = z;
      const double e = 1e-5 * std::max(1.0, std::abs(z[j]));
      zp[j] += e, zm[j] -= e;
      fd.col(j) = (lagrangian_gradient(zp, lambda) - lagrangian_gradient(zm, lambda)) / (2 * e);
    }
  };
  std::vector<double> lambda(m);
  for (Ipopt::Index r = 0; r < m; ++r) lambda[r] = std::cos(1.3 * r);  // both signs
  Eigen::MatrixXd H0, fd0, H1, fd1;
  hessian_and_differences(std::vector<double>(m, 0.0), H0, fd0);
  hessian_and_differences(lambda, H1, fd1);
  const Eigen::MatrixXd Hc = H1 - H0, fdc = fd1 - fd0;  // the segments' part
  INFO("objective part: largest " << H0.cwiseAbs().maxCoeff() << ", difference " << (H0 - fd0).cwiseAbs().maxCoeff());
  INFO("segments' part: largest " << Hc.cwiseAbs().maxCoeff() << ", difference " << (Hc - fdc).cwiseAbs().maxCoeff());
  // The Hessian differences forward at 1e-6, the test centrally at 1e-5: each near 1e-6
  // of the largest entry in truncation and rounding; 1e-4 leaves room, while a wrong sign
  // or a missing block is O(1) of it.
  CHECK(H0.cwiseAbs().maxCoeff() > 0);
  CHECK(Hc.cwiseAbs().maxCoeff() > 0);
  CHECK((H0 - fd0).cwiseAbs().maxCoeff() < 1e-4 * H0.cwiseAbs().maxCoeff());
  CHECK((Hc - fdc).cwiseAbs().maxCoeff() < 1e-4 * Hc.cwiseAbs().maxCoeff());
  CHECK(Hc.topLeftCorner(6 * 9, 6 * 9).cwiseAbs().maxCoeff() > 0);  // state curvature, not T's alone
}

TEST_CASE("Only the free-time solve's Ipopt skips the search direction's refinement", "[collocation]") {
  // --free-step-computation fast (docs/collocation.md, 'Solve time'): the option must
  // reach Ipopt as fast_step_computation for the free solve, and the snapped re-solve's
  // options (o.solver) must keep Ipopt's refined default.
  auto ipopt_value = [](const swingup::collocation::SolveOptions& s) {
    std::string v;
    swingup::collocation::shooting_application(s)->Options()->GetStringValue("fast_step_computation", v, "");
    return v;
  };
  swingup::CollocationOptions o;
  o.free_fast_directions = true;
  CHECK(ipopt_value(swingup::free_solve_options(o)) == "yes");
  CHECK(ipopt_value(o.solver) == "no");
  o.rate_hz = 0;  // no snap: the free solve is the nominal and keeps the refinement
  CHECK(ipopt_value(swingup::free_solve_options(o)) == "no");
}

TEST_CASE("A free solve on a coarser RK4 leaves the nominal on the snapped re-solve's own map", "[collocation]") {
  // --free-steps 1 (docs/collocation.md, 'Solve time'): the free-time solve flies one RK4
  // step per sample, the snapped re-solve the nominal's four. The nominal must be the
  // four-step map's solution to the defect tolerance; on the one-step map its samples
  // miss by the truncation error (the passive links move at tens of rad/s), which shows
  // the re-solve did not keep the coarse transcription. The same holds when the free
  // solve's search directions skip their iterative refinement (--free-step-computation
  // fast, the CLI's default): the snapped re-solve refines its own.
  const swingup::Config cfg = swingup::load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  swingup::CollocationOptions o;
  o.free_steps = 1;
  o.free_fast_directions = GENERATE(false, true);
  CAPTURE(o.free_fast_directions);
  REQUIRE(swingup::free_solve_options(o).fast_step_computation == o.free_fast_directions);
  o.refine.max_iterations = 0;
  o.solver.objective_scaling = 100;
  const swingup::Samples6 guess = swingup::guess_from_trajectory(cfg.problem, cfg.trajectory, 3000);
  const swingup::CollocationResult r = swingup::collocate_swing_up(cfg.problem, guess, o);
  REQUIRE(r.solve.success);
  const swingup::PlantCoefficients c = swingup::coefficients(cfg.problem.plant);
  const swingup::PlantModel f{&c};
  const int N = r.samples.samples();
  const double h = r.samples.T / N;
  CHECK(std::abs(h - 1e-3) < 1e-12);  // snapped to the control grid
  auto worst_defect = [&](int steps) {
    double worst = 0;
    for (int k = 0; k < N; ++k) {
      swingup::Vec6 x = r.samples.x[k];
      swingup::rk4::integrate<6>(f, x, r.samples.u[k], h / steps, steps);
      worst = std::max(worst, (x - r.samples.x[k + 1]).cwiseAbs().maxCoeff());
    }
    return worst;
  };
  const double on_four = worst_defect(4), on_one = worst_defect(1);
  INFO("free iterations " << r.free_iterations << ", all " << r.solve.iterations << "; worst sample defect on the "
                          << "4-step map " << on_four << ", on the 1-step map " << on_one);
  CHECK(r.free_iterations < r.solve.iterations);
  CHECK(on_four < 1e-8);
  CHECK(on_one > 100 * on_four);
}
