// Physics checks of the N-link chain (model/chain.hpp): it is the APP model for the APP's
// parameters, DFKI's double pendulum for theirs (their formulas written out here), it
// conserves energy without friction and input, its power balance holds with them, its
// analytic linearisation matches finite differences, and its plant files are validated.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <type_traits>
#include <unistd.h>
#include <string>

#include "swingup/files/config_reader.hpp"
#include "swingup/model/chain_config.hpp"
#include "swingup/model/model.hpp"
#include "swingup/numerics/riccati.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

template <int N>
ChainParams<N> plant_file(const std::string& name) {
  return std::get<ChainParams<N>>(load_chain_config(src("configs/plants/" + name + ".toml")).params);
}

template <int N>
Eigen::Matrix<double, N, 1> uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = u(rng);
  return v;
}

// A four-link chain with unequal links, friction in the tanh form and rotor inertia.
ChainParams<4> four_links() {
  ChainParams<4> p;
  p.m << 1.0, 0.8, 0.6, 0.4;
  p.L << 0.5, 0.4, 0.3, 0.3;
  p.r << 0.25, 0.22, 0.1, 0.2;
  p.I << 0.02, 0.015, 0.01, 0.005;
  p.rotor_inertia << 1e-4, 2e-4, 0, 1e-4;
  p.gear_ratio << 6, 10, 1, 3;
  p.viscous << 0.01, 0.02, 0.0, 0.01;
  p.coulomb << 0.05, 0.0, 0.1, 0.02;
  p.actuated = {false, true, false, false};
  return p;
}

template <int N>
double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

// One RK4 step under held joint torques.
template <int N>
Eigen::Matrix<double, 2 * N, 1> rk4(const ChainModel<N>& c, const Eigen::Matrix<double, 2 * N, 1>& x,
                                    const Eigen::Matrix<double, N, 1>& tau, double h) {
  const auto f = [&](const Eigen::Matrix<double, 2 * N, 1>& y) { return state_derivative<N>(c, y, tau); };
  const auto k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
  return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}
}  // namespace

TEST_CASE("Chain: the APP's chain is the APP model", "[chain]") {
  const ChainModel<3> chain = make_chain_model(plant_file<3>("app"));
  PlantParams app;  // Table 2, the defaults of model.hpp
  const PlantCoefficients c = coefficients(app);
  std::mt19937_64 rng(7);
  for (int n = 0; n < 100; ++n) {
    const Vec3 q = uniform<3>(rng, -4, 4), dq = uniform<3>(rng, -6, 6);
    const double tau = std::uniform_real_distribution<double>(-200, 200)(rng);
    CHECK(rel<3>(mass_matrix<3>(chain, q), swingup::mass_matrix(c, q)) < 1e-14);
    CHECK(rel<3>(bias<3>(chain, q, dq), swingup::bias(c, q, dq)) < 1e-13);
    const Vec3 ddq = forward_dynamics<3>(chain, q, dq, Vec3(tau, 0, 0));
    CHECK(rel<3>(ddq, swingup::forward_dynamics(c, q, dq, tau)) < 1e-12);
    CHECK(std::abs(total_energy<3>(chain, q, dq) - swingup::total_energy(c, q, dq)) < 1e-12 * (1 + std::abs(swingup::total_energy(c, q, dq))));
    Vec6 x;
    x << q, dq;
    const Linearisation lin = swingup::linearise(c, x, tau);
    const ChainLinearisation<3> cl = linearise<3>(chain, x, Vec3(tau, 0, 0));
    CHECK(rel<6>(cl.A, lin.A) < 1e-11);
    CHECK(rel<6>(cl.B.col(0), lin.B) < 1e-12);
  }
}

TEST_CASE("Chain: DFKI's double pendulum, their formulas", "[chain]") {
  // M, h, G and friction as their plant writes them (inertias about the pivots, q = 0
  // hanging, motor inertia Ir with gear ratio gr on both joints).
  const ChainParams<2> p = plant_file<2>("acrobot");
  const ChainModel<2> c = make_chain_model(p);
  const double m1 = p.m(0), m2 = p.m(1), l1 = p.L(0), r1 = p.r(0), r2 = p.r(1), I1 = p.I(0), I2 = p.I(1);
  const double Ir = p.rotor_inertia(0), gr = p.gear_ratio(0), g = p.g, h = m2 * l1 * r2;
  std::mt19937_64 rng(3);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector2d q = uniform<2>(rng, -4, 4), dq = uniform<2>(rng, -8, 8);
    Eigen::Matrix2d M;
    M << I1 + I2 + m2 * l1 * l1 + 2 * h * std::cos(q(1)) + gr * gr * Ir + Ir, I2 + h * std::cos(q(1)) - gr * Ir,
        I2 + h * std::cos(q(1)) - gr * Ir, I2 + gr * gr * Ir;
    CHECK(rel<2>(mass_matrix<2>(c, q), M) < 1e-14);
    const double s2 = std::sin(q(1));
    const Eigen::Vector2d Cdq(-h * s2 * (2 * dq(0) * dq(1) + dq(1) * dq(1)), h * s2 * dq(0) * dq(0));
    const Eigen::Vector2d G(-m1 * g * r1 * std::sin(q(0)) - m2 * g * (l1 * std::sin(q(0)) + r2 * std::sin(q(0) + q(1))),
                            -m2 * g * r2 * std::sin(q(0) + q(1)));  // theirs: -dV/dq, on the right-hand side
    CHECK(rel<2>(bias<2>(c, q, dq), Cdq - G) < 1e-13);
    const Eigen::Vector2d F(p.viscous(0) * dq(0) + p.coulomb(0) * std::atan(100 * dq(0)),
                            p.viscous(1) * dq(1) + p.coulomb(1) * std::atan(100 * dq(1)));
    CHECK(rel<2>(friction<2>(c, dq), F) < 1e-15);
    const double V = -m1 * g * r1 * std::cos(q(0)) - m2 * g * (l1 * std::cos(q(0)) + r2 * std::cos(q(0) + q(1)));
    CHECK(potential_energy<2>(c, q) == Approx(V).epsilon(1e-13));
  }
  // The acrobot drives joint 2 only, the pendubot joint 1 only.
  const Eigen::Vector2d q(0.3, -0.2), dq(0, 0), tau(1.0, 1.0);
  const ChainModel<2> pendubot = make_chain_model(plant_file<2>("pendubot"));
  const Eigen::Matrix2d Mi = mass_matrix<2>(c, q).inverse();
  CHECK(rel<2>(forward_dynamics<2>(c, q, dq, tau) - forward_dynamics<2>(c, q, dq, Eigen::Vector2d::Zero()), Mi.col(1)) < 1e-12);
  CHECK(rel<2>(forward_dynamics<2>(pendubot, q, dq, tau) - forward_dynamics<2>(pendubot, q, dq, Eigen::Vector2d::Zero()),
               Mi.col(0)) < 1e-12);
}

TEMPLATE_TEST_CASE_SIG("Chain: energy is conserved without friction and input", "[chain]", ((int N), N), 2, 3, 4) {
  ChainParams<4> p4 = four_links();
  ChainParams<N> p;
  p.m = p4.m.template head<N>();
  p.L = p4.L.template head<N>();
  p.r = p4.r.template head<N>();
  p.I = p4.I.template head<N>();
  p.rotor_inertia = p4.rotor_inertia.template head<N>();
  p.gear_ratio = p4.gear_ratio.template head<N>();
  p.actuated[0] = true;
  const ChainModel<N> c = make_chain_model(p);
  Eigen::Matrix<double, 2 * N, 1> x;
  x.setZero();
  x(0) = 2.5;  // released near the top: a chaotic flight
  x(N) = 1.0;
  const double E0 = total_energy<N>(c, x.template head<N>(), x.template tail<N>());
  const Eigen::Matrix<double, N, 1> zero = Eigen::Matrix<double, N, 1>::Zero();
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {  // 2 s at h = 1e-4
    x = rk4<N>(c, x, zero, 1e-4);
    worst = std::max(worst, std::abs(total_energy<N>(c, x.template head<N>(), x.template tail<N>()) - E0));
  }
  const double scale = c.params.g * c.a.sum();  // the potential energy's amplitude
  CHECK(worst / scale < 1e-9);
  CHECK(x.template tail<N>().norm() > 0.5);  // it did move
}

TEST_CASE("Chain: power balance dE/dt = dq . (S tau - F) with friction and rotors", "[chain]") {
  const ChainModel<4> c = make_chain_model(four_links());
  ChainParams<2> pa = plant_file<2>("acrobot");
  const ChainModel<2> acro = make_chain_model(pa);
  std::mt19937_64 rng(11);
  for (int n = 0; n < 50; ++n) {
    Eigen::Matrix<double, 8, 1> x;
    x << uniform<4>(rng, -3, 3), uniform<4>(rng, -2, 2);
    const Eigen::Vector4d tau = uniform<4>(rng, -1, 1);
    const Eigen::Matrix<double, 8, 1> dx = state_derivative<4>(c, x, tau);
    const double h = 1e-6;
    auto E = [&](const Eigen::Matrix<double, 8, 1>& y) { return total_energy<4>(c, y.head<4>(), y.tail<4>()); };
    const double dE = (E(x + h * dx) - E(x - h * dx)) / (2 * h);
    const Eigen::Vector4d dq = x.tail<4>();
    const double power = dq.dot(c.select.cwiseProduct(tau) - friction<4>(c, dq));
    CHECK(dE == Approx(power).margin(1e-6).epsilon(1e-6));

    Eigen::Vector4d y;
    y << uniform<2>(rng, -3, 3), uniform<2>(rng, -2, 2);
    const Eigen::Vector2d t2 = uniform<2>(rng, -3, 3);
    const Eigen::Vector4d dy = state_derivative<2>(acro, y, t2);
    auto E2 = [&](const Eigen::Vector4d& z) { return total_energy<2>(acro, z.head<2>(), z.tail<2>()); };
    const double dE2 = (E2(y + h * dy) - E2(y - h * dy)) / (2 * h);
    const Eigen::Vector2d dq2 = y.tail<2>();
    CHECK(dE2 == Approx(dq2.dot(acro.select.cwiseProduct(t2) - friction<2>(acro, dq2))).margin(1e-7).epsilon(1e-6));
  }
}

TEST_CASE("Chain: the analytic linearisation matches central differences", "[chain]") {
  const ChainModel<4> c = make_chain_model(four_links());
  ChainParams<2> pa = plant_file<2>("pendubot");
  pa.coulomb_form = CoulombForm::Tanh;  // both friction forms
  pa.coulomb_scale = 5;                 // smooth enough for differences at these velocities
  const ChainModel<2> pend = make_chain_model(pa);
  std::mt19937_64 rng(5);
  auto check = [](const auto& model, const auto& x, const auto& tau) {
    constexpr int N = std::decay_t<decltype(model)>::kLinks;
    const ChainLinearisation<N> lin = linearise<N>(model, x, tau);
    Eigen::Matrix<double, 2 * N, 2 * N> A;
    Eigen::Matrix<double, 2 * N, N> B;
    const double h = 1e-6;
    for (int j = 0; j < 2 * N; ++j) {
      auto e = std::decay_t<decltype(x)>::Unit(j);
      A.col(j) = (state_derivative<N>(model, x + h * e, tau) - state_derivative<N>(model, x - h * e, tau)) / (2 * h);
    }
    for (int j = 0; j < N; ++j) {
      auto e = std::decay_t<decltype(tau)>::Unit(j);
      B.col(j) = (state_derivative<N>(model, x, tau + h * e) - state_derivative<N>(model, x, tau - h * e)) / (2 * h);
    }
    CHECK((lin.A - A).norm() < 1e-6 * (1 + A.norm()));
    CHECK((lin.B - B).norm() < 1e-6 * (1 + B.norm()));
    CHECK((lin.dx - state_derivative<N>(model, x, tau)).norm() < 1e-12 * (1 + lin.dx.norm()));
  };
  for (int n = 0; n < 30; ++n) {
    Eigen::Matrix<double, 8, 1> x;
    x << uniform<4>(rng, -3, 3), uniform<4>(rng, -2, 2);
    check(c, x, Eigen::Vector4d(uniform<4>(rng, -1, 1)));
    Eigen::Vector4d y;
    y << uniform<2>(rng, -3, 3), uniform<2>(rng, -2, 2);
    check(pend, y, Eigen::Vector2d(uniform<2>(rng, -3, 3)));
  }
}

TEST_CASE("Chain: mirror symmetry, and rest at both equilibria", "[chain]") {
  const ChainModel<4> c = make_chain_model(four_links());
  const ChainModel<2> acro = make_chain_model(plant_file<2>("acrobot"));
  std::mt19937_64 rng(9);
  for (int n = 0; n < 50; ++n) {  // q -> -q, dq -> -dq, tau -> -tau mirrors the motion
    Eigen::Matrix<double, 8, 1> x;
    x << uniform<4>(rng, -3, 3), uniform<4>(rng, -2, 2);
    const Eigen::Vector4d tau = uniform<4>(rng, -1, 1);
    CHECK((state_derivative<4>(c, x, tau) + state_derivative<4>(c, Eigen::Matrix<double, 8, 1>(-x), Eigen::Vector4d(-tau)))
              .norm() < 1e-12);
  }
  for (double top : {0.0, M_PI}) {
    const Eigen::Vector4d x(top, 0, 0, 0);
    CHECK(state_derivative<2>(acro, x, Eigen::Vector2d::Zero()).norm() < 1e-14);
  }
}

TEST_CASE("Chain: an LQR balances each plant at its goal", "[chain]") {
  // The upright is unstable, controllable from the one actuated joint, and the Riccati
  // solution stabilises it (closed-loop eigenvalues in the left half plane, small residual).
  // The design model leaves Coulomb friction out: its smoothed slope at rest, cf k, would
  // enter the linearisation as a damping of 16 and 12 N m s/rad on DFKI's plant (16,000
  // times its viscous b), and that model is not stabilisable from the elbow.
  auto balance = [](const std::string& name, auto tag) {
    constexpr int N = decltype(tag)::value;
    INFO(name);
    const ChainPlantConfig cfg = load_chain_config(src("configs/plants/" + name + ".toml"));
    ChainParams<N> design = std::get<ChainParams<N>>(cfg.params);
    design.coulomb.setZero();
    const ChainModel<N> c = make_chain_model(design);
    Eigen::Matrix<double, 2 * N, 1> goal;
    for (int i = 0; i < 2 * N; ++i) goal(i) = cfg.chain_case.target[i];
    const ChainLinearisation<N> lin = linearise<N>(c, goal, Eigen::Matrix<double, N, 1>::Zero());
    CHECK(lin.dx.norm() < 1e-12);
    Eigen::EigenSolver<Eigen::MatrixXd> open(lin.A);
    CHECK(open.eigenvalues().real().maxCoeff() > 1.0);
    int j = 0;
    while (c.select(j) == 0) ++j;
    const Eigen::MatrixXd B = lin.B.col(j);
    const CareSolution s = solve_care(lin.A, B, Eigen::MatrixXd::Identity(2 * N, 2 * N), Eigen::MatrixXd::Identity(1, 1));
    CHECK(s.relative_residual < 1e-10);
    CHECK(s.closed_loop_eigenvalues.real().maxCoeff() < 0);
  };
  balance("app", std::integral_constant<int, 3>{});
  balance("acrobot", std::integral_constant<int, 2>{});
  balance("pendubot", std::integral_constant<int, 2>{});
  balance("acrobot-ideal", std::integral_constant<int, 2>{});
  // With the smoothed Coulomb slope linearised, the acrobot's upright is refused.
  ChainParams<2> with_coulomb = plant_file<2>("acrobot");
  const ChainModel<2> wc = make_chain_model(with_coulomb);
  const ChainLinearisation<2> lin = linearise<2>(wc, Eigen::Vector4d(M_PI, 0, 0, 0), Eigen::Vector2d::Zero());
  CHECK_THROWS_AS(solve_care(lin.A, Eigen::MatrixXd(lin.B.col(1)), Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(1, 1)),
                  RiccatiError);
}

namespace {
std::string write_plant(const std::string& plant, const std::string& cs = "start = [0, 0, 0, 0]\ntarget = [\"pi\", 0, 0, 0]\n") {
  static int k = 0;
  const std::string path = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/swingup_chain_" +
                           std::to_string(::getpid()) + "_" + std::to_string(k++) + ".toml";
  std::ofstream(path) << "[plant]\nname = \"t\"\n" << plant << "\n[case]\n" << cs;
  return path;
}
const std::string kTwo = "length = [0.2, 0.3]\ninertia = [0.03, 0.05]\ninertia_about = \"pivot\"\n";
}  // namespace

TEST_CASE("Chain: inconsistent plant files are refused naming file, key and range", "[chain]") {
  struct Bad {
    std::string plant, key, range;
  };
  const Bad bad[] = {
      {"mass = [-0.5, 0.6]\ncom = [0.2, 0.25]\nactuated = [2]\n" + kTwo, "plant.mass[0]", "(0, inf)"},
      {"mass = [0.5, 0.6]\ncom = [0.2, 0.25]\nactuated = [3]\n" + kTwo, "plant.actuated", "[1, 2]"},
      {"mass = [0.5, 0.6]\ncom = [0.2, 0.25]\nactuated = []\n" + kTwo, "plant.actuated", "is empty"},
      {"mass = [0.5, 0.6]\ncom = [0.2, 0.35]\nactuated = [2]\n" + kTwo, "plant.com[1]", "[0, L[1]"},
      {"mass = [0.5, 0.6]\ncom = [0.2, 0.25]\nactuated = [2]\nlength = [0.2, 0.3]\ninertia = [0.01, 0.05]\ninertia_about = \"pivot\"\n",
       "plant.inertia[0]", "m r^2"},
      {"mass = [0.5, 0.6, 1, 1, 1]\ncom = [0.2, 0.25]\nactuated = [2]\n" + kTwo, "plant.mass", "2 to 4"},
      {"mass = [0.5, 0.6]\ncom = [0.2]\nactuated = [2]\n" + kTwo, "plant.com", "expected 2"},
  };
  for (const Bad& b : bad) {
    const std::string path = write_plant(b.plant);
    try {
      load_chain_config(path);
      FAIL("accepted: " << b.plant);
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      CHECK_THAT(what, Catch::Contains(path));
      CHECK_THAT(what, Catch::Contains(b.key));
      CHECK_THAT(what, Catch::Contains(b.range));
    }
    std::remove(path.c_str());
  }
  // A start of the wrong length is refused too.
  const std::string path = write_plant("mass = [0.5, 0.6]\ncom = [0.2, 0.25]\nactuated = [2]\n" + kTwo, "start = [0, 0]\ntarget = [0, 0, 0, 0]\n");
  CHECK_THROWS_WITH(load_chain_config(path), Catch::Contains("case.start"));
  std::remove(path.c_str());
  // The library entry point refuses what the reader refuses.
  ChainParams<2> p;
  p.actuated[1] = true;
  p.r(1) = 2 * p.L(1);
  CHECK_THROWS_AS(make_chain_model(p), InvalidParameter);
  p.r(1) = 0.5;
  CHECK_NOTHROW(make_chain_model(p));
  p.actuated[1] = false;
  CHECK_THROWS_WITH(make_chain_model(p), Catch::Contains("ChainParams.actuated"));
}
