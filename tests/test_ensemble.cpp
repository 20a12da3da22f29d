// The ensemble transcription (optimisation/ensemble_shooting.hpp): its Jacobian against
// finite differences on the plant, and on a scaled double integrator p'' = b u (members
// with b != 1 under a fixed feedback) a convex program whose optimum must trade effort
// for the members' deviation, with member trajectories that a plain forward flight of
// the same feedback law reproduces.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>

#include "double_integrator.hpp"

#include "swingup/control/robust_nominal.hpp"
#include "swingup/io/config.hpp"
#include "swingup/optimisation/ensemble_shooting.hpp"
#include "swingup/optimisation/objective.hpp"

using namespace swingup::collocation;
using V2 = Eigen::Vector2d;
using swingup::test::DoubleIntegrator;
using swingup::test::straight_line;

namespace {
// Member `m` flown from the start under u_j - K (y - x_j) over the nominal's samples.
V2 fly(const DoubleIntegrator& m, const Samples<2>& s, const Eigen::RowVector2d& K, int steps,
       double* deviation = nullptr, int segment = 1) {
  V2 y = s.x.front();
  const double h = s.T / (s.samples() * steps);
  for (int j = 0; j < s.samples(); ++j) {
    swingup::rk4::integrate<2>(m, y, s.u[j] - K.dot(y - s.x[j]), h, steps);
    if (deviation && (j + 1) % segment == 0) *deviation += (y - s.x[j + 1]).squaredNorm();
  }
  return y;
}

// The first 30 samples of case 2's swing-up (3 segments of 10) with two members at +-10 %
// under a made-up gain schedule, T free within +-10 %: small enough to difference.
struct ShortEnsemble {
  swingup::Samples6 s;
  swingup::PlantCoefficients c;
  std::vector<swingup::PlantCoefficients> mc;
  EnsembleSetup<6> e;
  ShootingSetup setup;
  ShortEnsemble() {
    using namespace swingup;
    const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
    const Samples6 full = guess_from_trajectory(cfg.problem, cfg.trajectory, 3000);
    s.T = 30 * full.T / 3000;
    s.x.assign(full.x.begin(), full.x.begin() + 31);
    s.u.assign(full.u.begin(), full.u.begin() + 30);
    c = coefficients(cfg.problem.plant);
    for (const PlantParams& p : perturbed_plants(cfg.problem.plant, 2, 0.1, 0.1, 7)) mc.push_back(coefficients(p));
    for (int j = 0; j < 30; ++j) e.gains.push_back((Row6() << 30 + j, -40, 25, 5, -3, 2 + 0.1 * j).finished());
    setup.bounds = {186, s.T * 0.9, s.T * 1.1};
    setup.input_scale = 186;
  }
  ShortEnsemble(const ShortEnsemble&) = delete;  // the models point into it
  swingup::PlantModel nominal() const { return swingup::PlantModel{&c}; }
  std::vector<swingup::PlantModel> members() const { return {swingup::PlantModel{&mc[0]}, swingup::PlantModel{&mc[1]}}; }
};
}  // namespace

TEST_CASE("The ensemble's constraint Jacobian matches finite differences on the plant", "[collocation][ensemble]") {
  using namespace swingup;
  const ShortEnsemble f;
  EnsembleShootingNlp<6, PlantModel> nlp(f.nominal(), f.members(), f.s.x.front(), f.s.x.back(), f.setup, f.e, f.s);
  Ipopt::Index n, m, nnz, nnzh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp.get_nlp_info(n, m, nnz, nnzh, style);
  std::vector<double> z(n);
  nlp.get_starting_point(n, true, z.data(), false, nullptr, nullptr, m, false, nullptr);
  for (int i = 0; i < n; ++i) z[i] += 1e-3 * std::sin(1.0 + i);  // members off the nominal: a general point
  std::vector<Ipopt::Index> rows(nnz), cols(nnz);
  std::vector<double> val(nnz);
  nlp.eval_jac_g(n, z.data(), true, m, nnz, rows.data(), cols.data(), nullptr);
  nlp.eval_jac_g(n, z.data(), true, m, nnz, nullptr, nullptr, val.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n), fd(m, n);
  for (int e = 0; e < nnz; ++e) J(rows[e], cols[e]) += val[e];
  std::vector<double> gp(m), gm(m);
  for (int i = 0; i < n; ++i) {
    std::vector<double> zp = z, zm = z;
    const double step = 1e-6;
    zp[i] += step, zm[i] -= step;
    nlp.eval_g(n, zp.data(), true, m, gp.data());
    nlp.eval_g(n, zm.data(), true, m, gm.data());
    for (int r = 0; r < m; ++r) fd(r, i) = (gp[r] - gm[r]) / (2 * step);
  }
  const Eigen::MatrixXd members_J = J.bottomRows(m - 18), members_fd = fd.bottomRows(m - 18);
  INFO("largest difference " << (J - fd).cwiseAbs().maxCoeff() << " of " << J.cwiseAbs().maxCoeff());
  CHECK(members_J.cwiseAbs().maxCoeff() > 1.0);  // the members' rows are not empty
  CHECK((J - fd).norm() < 1e-6 * J.norm());
}

TEST_CASE("The ensemble's exact Hessian matches finite differences of its Lagrangian's gradient",
          "[collocation][ensemble][hessian]") {
  using namespace swingup;
  ShortEnsemble f;  // T free: its rows and columns are tested too
  f.setup.objective.smoothness = 0.01;
  f.e.hessian = Hessian::Exact;
  EnsembleShootingNlp<6, PlantModel> nlp(f.nominal(), f.members(), f.s.x.front(), f.s.x.back(), f.setup, f.e, f.s);
  REQUIRE(nlp.provides_hessian());
  Ipopt::Index n, m, nnz, nnzh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp.get_nlp_info(n, m, nnz, nnzh, style);
  std::vector<double> z(n), lambda(m);
  nlp.get_starting_point(n, true, z.data(), false, nullptr, nullptr, m, false, nullptr);
  for (int i = 0; i < n; ++i) z[i] += 1e-3 * std::sin(1.0 + i);  // members off the nominal: a general point
  for (int r = 0; r < m; ++r) lambda[r] = std::cos(0.7 * r + 0.3);  // multipliers of both signs
  const double sigma = 0.8;
  // The Lagrangian's gradient sigma grad f + J' lambda, from the program's own first derivatives.
  std::vector<Ipopt::Index> jr(nnz), jc(nnz);
  nlp.eval_jac_g(n, z.data(), true, m, nnz, jr.data(), jc.data(), nullptr);
  auto gradient = [&](const std::vector<double>& x) {
    std::vector<double> g(n), jv(nnz);
    nlp.eval_grad_f(n, x.data(), true, g.data());
    nlp.eval_jac_g(n, x.data(), true, m, nnz, nullptr, nullptr, jv.data());
    Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(g.data(), n);
    for (int k = 0; k < nnz; ++k) out(jc[k]) += jv[k] * lambda[jr[k]];
    return out;
  };
  Eigen::MatrixXd fd(n, n);
  for (int i = 0; i < n; ++i) {
    std::vector<double> zp = z, zm = z;
    const double step = 1e-5 * std::max(1.0, std::abs(z[i]));
    zp[i] += step, zm[i] -= step;
    fd.col(i) = (gradient(zp) - gradient(zm)) / (2 * step);
  }
  std::vector<Ipopt::Index> hr(nnzh), hc(nnzh);
  std::vector<double> hv(nnzh);
  REQUIRE(nlp.eval_h(n, z.data(), true, sigma, m, lambda.data(), true, nnzh, hr.data(), hc.data(), nullptr));
  gradient(z);  // the Jacobian at z, as Ipopt evaluates it before the Hessian
  REQUIRE(nlp.eval_h(n, z.data(), false, sigma, m, lambda.data(), true, nnzh, nullptr, nullptr, hv.data()));
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < nnzh; ++k) {
    CHECK(hr[k] >= hc[k]);  // the lower triangle, as Ipopt asks
    H(hr[k], hc[k]) += hv[k];
    if (hr[k] != hc[k]) H(hc[k], hr[k]) += hv[k];
  }
  // The members' part: the rows and columns of their states (the nominal's own Hessian
  // is tested in test_collocation.cpp), which carry the curvature of their segments.
  const int nb = n - 2 * 6 * 4;
  INFO("largest difference " << (H - fd).cwiseAbs().maxCoeff() << " of " << fd.cwiseAbs().maxCoeff());
  CHECK(H.bottomRows(n - nb).cwiseAbs().maxCoeff() > 1e-2);  // curvature, not only the deviations' constant
  CHECK((H - fd).norm() < 1e-4 * fd.norm());
  CHECK((H - fd).bottomRows(n - nb).norm() < 1e-4 * fd.bottomRows(n - nb).norm());
}

TEST_CASE("The ensemble trades effort for the members' deviation, and its members fly as the feedback law does",
          "[collocation][ensemble]") {
  // Linear dynamics and a quadratic objective: a convex program, so Ipopt's answers are
  // the optima. The plain solve minimises effort alone; the ensemble's optimum can have
  // no smaller total (effort + deviation) than the plain optimum has, hence no larger
  // deviation than the plain optimum's.
  const int N = 40, steps = 2, segment = 4;
  ShootingSetup setup;
  setup.bounds = {0, 1, 1};
  setup.steps = steps;
  setup.segment = segment;
  setup.input_scale = 6;
  SolveOptions o;
  o.tolerance = 1e-10;
  Samples<2> plain;
  REQUIRE(solve_shooting<2>(DoubleIntegrator{}, V2(0, 0), V2(1, 0), setup, straight_line(N, 1), o, plain).success);
  const std::vector<DoubleIntegrator> members{{0.6}, {1.5}};
  EnsembleSetup<2> e;
  const Eigen::RowVector2d K(9, 6);
  e.gains.assign(N, K);
  e.weight = 300;  // the effort is scaled to about 1 (ShootingNlp): a weight that matters
  e.terminal_weight = 1;
  Samples<2> robust;
  std::vector<V2> terminal;
  REQUIRE(solve_ensemble_shooting<2>(DoubleIntegrator{}, members, V2(0, 0), V2(1, 0), setup, e, plain, o, robust,
                                      terminal).success);
  double dev_plain = 0, dev_robust = 0;
  for (size_t i = 0; i < members.size(); ++i) {
    fly(members[i], plain, K, steps, &dev_plain, segment);
    const V2 end = fly(members[i], robust, K, steps, &dev_robust, segment);
    INFO("member " << i << ": transcription " << terminal[i].transpose() << ", flown " << (end - V2(1, 0)).transpose());
    CHECK((terminal[i] - (end - V2(1, 0))).norm() < 1e-7);
  }
  double effort_plain = 0, effort_robust = 0;
  for (int j = 0; j < N; ++j) effort_plain += plain.u[j] * plain.u[j] / N, effort_robust += robust.u[j] * robust.u[j] / N;
  INFO("deviation " << dev_plain << " -> " << dev_robust << ", effort " << effort_plain << " -> " << effort_robust);
  CHECK(dev_robust < 0.8 * dev_plain);
  CHECK(effort_robust > effort_plain);
  CHECK((robust.x.back() - V2(1, 0)).norm() < 1e-9);  // the nominal still arrives
}
