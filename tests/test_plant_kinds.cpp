// Every registered plant kind (model/plant_kinds.hpp), through the concept of
// model/plant.hpp only: energy conserved without friction and input, the analytic
// linearisation against central differences, the goal's LQR (Riccati residual, stable
// closed loop, the nonlinear balance), the perturbed draws; then the cart-pole's own
// physics against the textbook's equations, its position never wrapped, and its plant
// file read and refused like a chain's, and its sweep flown by the chains' machinery.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>

#include "swingup/control/chain_lqr.hpp"
#include "swingup/model/chain_config.hpp"
#include "swingup/model/plant_kinds.hpp"
#include "swingup/simulation/chain_balance.hpp"
#include "chain_sweep.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

// One test instance of each kind, with its goal (a new kind adds its own here).
template <int N>
ChainParams<N> example(PlantTag<ChainModel<N>>, bool friction) {
  ChainParams<N> p;
  const double m[] = {1.0, 0.8, 0.6, 0.4}, L[] = {0.5, 0.4, 0.3, 0.3}, r[] = {0.25, 0.22, 0.1, 0.2}, I[] = {0.02, 0.015, 0.01, 0.005};
  for (int i = 0; i < N; ++i) {
    p.m(i) = m[i], p.L(i) = L[i], p.r(i) = r[i], p.I(i) = I[i];
    if (friction) p.viscous(i) = 0.01 * (i + 1), p.coulomb(i) = 0.02;
  }
  p.coulomb_scale = 5;  // smooth enough for differences
  p.actuated[0] = true;
  return p;
}
CartPoleParams example(PlantTag<CartPoleModel>, bool friction) {
  CartPoleParams p;
  p.cart_mass = 1.2, p.pole_mass = 0.4, p.length = 0.7, p.com = 0.3, p.inertia = 0.02;
  if (friction) p.viscous << 0.2, 0.01, p.coulomb << 0.1, 0.01;
  p.coulomb_scale = 5;
  return p;
}
template <class M>
Eigen::Matrix<double, 2 * M::kDof, 1> goal_of(const M& m) {
  Eigen::Matrix<double, 2 * M::kDof, 1> g = Eigen::Matrix<double, 2 * M::kDof, 1>::Zero();
  if constexpr (std::is_same_v<M, CartPoleModel>) g(1) = m.params.zero == AngleZero::Hanging ? M_PI : 0.0;
  return g;  // a chain's default zero is upright
}

template <class M>
Eigen::Matrix<double, 2 * M::kDof, 1> derivative(const M& m, const Eigen::Matrix<double, 2 * M::kDof, 1>& x,
                                                 const Eigen::Matrix<double, M::kDof, 1>& u) {
  constexpr int N = M::kDof;
  Eigen::Matrix<double, 2 * N, 1> d;
  d << x.template tail<N>(), forward_dynamics(m, x.template head<N>(), x.template tail<N>(), u);
  return d;
}
}  // namespace

TEMPLATE_LIST_TEST_CASE("Every plant kind: energy is conserved without friction and input", "[plant]", AnyPlantModel) {
  using M = TestType;
  constexpr int N = M::kDof;
  const M m = make_model(example(PlantTag<M>{}, false));
  Eigen::Matrix<double, 2 * N, 1> x = Eigen::Matrix<double, 2 * N, 1>::Zero();
  x(N - 1) = 2.0, x(N) = 1.5;  // a swinging, moving start
  const Eigen::Matrix<double, N, 1> u = Eigen::Matrix<double, N, 1>::Zero();
  const auto E = [&](const auto& y) { return total_energy(m, y.template head<N>(), y.template tail<N>()); };
  const double E0 = E(x), h = 1e-4;
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {  // 2 s of RK4
    const auto k1 = derivative(m, x, u), k2 = derivative<M>(m, x + h / 2 * k1, u);
    const auto k3 = derivative<M>(m, x + h / 2 * k2, u), k4 = derivative<M>(m, x + h * k3, u);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    worst = std::max(worst, std::abs(E(x) - E0));
  }
  CHECK(worst < 1e-9 * (1 + std::abs(E0)));
  CHECK(x.template tail<N>().norm() > 0.1);  // it did move
}

TEMPLATE_LIST_TEST_CASE("Every plant kind: the analytic linearisation matches central differences", "[plant]", AnyPlantModel) {
  using M = TestType;
  constexpr int N = M::kDof;
  const M m = make_model(example(PlantTag<M>{}, true));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> q(-3, 3), v(-2, 2), f(-1, 1);
  for (int n = 0; n < 20; ++n) {
    Eigen::Matrix<double, 2 * N, 1> x;
    Eigen::Matrix<double, N, 1> u;
    for (int i = 0; i < N; ++i) x(i) = q(rng), x(N + i) = v(rng), u(i) = f(rng);
    const PlantLinearisation<N> lin = linearise(m, x, u);
    const double h = 1e-6;
    Eigen::Matrix<double, 2 * N, 2 * N> A;
    Eigen::Matrix<double, 2 * N, N> B;
    for (int j = 0; j < 2 * N; ++j) {
      const Eigen::Matrix<double, 2 * N, 1> e = Eigen::Matrix<double, 2 * N, 1>::Unit(j) * h;
      A.col(j) = (derivative(m, Eigen::Matrix<double, 2 * N, 1>(x + e), u) - derivative(m, Eigen::Matrix<double, 2 * N, 1>(x - e), u)) / (2 * h);
    }
    for (int j = 0; j < N; ++j) {
      const Eigen::Matrix<double, N, 1> e = Eigen::Matrix<double, N, 1>::Unit(j) * h;
      B.col(j) = (derivative(m, x, Eigen::Matrix<double, N, 1>(u + e)) - derivative(m, x, Eigen::Matrix<double, N, 1>(u - e))) / (2 * h);
    }
    CHECK((lin.A - A).norm() < 1e-6 * (1 + A.norm()));
    CHECK((lin.B - B).norm() < 1e-6 * (1 + B.norm()));
    CHECK((lin.dx - derivative(m, x, u)).norm() < 1e-12 * (1 + lin.dx.norm()));
    for (int j = 0; j < N; ++j)
      if (m.select(j) == 0) CHECK(lin.B.col(j).norm() == 0.0);  // a passive coordinate takes no input
  }
}

TEMPLATE_LIST_TEST_CASE("Every plant kind: the goal's LQR solves its Riccati equation and balances the plant", "[plant]", AnyPlantModel) {
  using M = TestType;
  constexpr int N = M::kDof;
  const M m = make_model(example(PlantTag<M>{}, false));
  const Eigen::Matrix<double, 2 * N, 1> goal = goal_of(m);
  const ChainLqr lqr = design_chain_lqr(m, goal, ChainLqrWeights{});
  CHECK(lqr.riccati_relative_residual < 1e-9);
  CHECK(lqr.open_loop_eigenvalues.real().maxCoeff() > 0);  // the goal is unstable
  CHECK(lqr.closed_loop_eigenvalues.real().maxCoeff() < 0);
  ChainCase cs;
  cs.target.assign(goal.data(), goal.data() + 2 * N);
  cs.start = cs.target;
  ChainBalanceOptions o;
  o.offset = 0.02, o.duration = 8.0;
  const ChainBalanceResult b = fly_chain_balance(AnyPlantModel{m}, cs, lqr, o);
  CHECK(b.success);
  CHECK(b.final_angle_error < 1e-3);
}

TEMPLATE_LIST_TEST_CASE("Every plant kind: a perturbed draw is keyed by (seed, trial) and spread 0 is the plant", "[plant]", AnyPlantModel) {
  using M = TestType;
  constexpr int N = M::kDof;
  const typename M::Params p = example(PlantTag<M>{}, true);
  Eigen::Matrix<double, 2 * N, 1> x = Eigen::Matrix<double, 2 * N, 1>::Constant(0.3);
  const Eigen::Matrix<double, N, 1> u = Eigen::Matrix<double, N, 1>::Constant(0.5);
  const auto f = [&](const typename M::Params& q) { return derivative(make_model(q), x, u); };
  CHECK(f(perturbed_plant(p, 0.0, 1, 7)) == f(p));
  CHECK(f(perturbed_plant(p, 0.1, 1, 7)) == f(perturbed_plant(p, 0.1, 1, 7)));
  CHECK(f(perturbed_plant(p, 0.1, 1, 7)) != f(perturbed_plant(p, 0.1, 1, 8)));
  CHECK(f(perturbed_plant(p, 0.1, 1, 7)) != f(perturbed_plant(p, 0.1, 2, 7)));
  // Friction added by a variation is friction the plant has: it takes energy out.
  PlantVariation v;
  v.viscous = {0.5, 0.5, 0.5, 0.5};
  const M damped = make_model(varied(p, v)), plain = make_model(p);
  const Eigen::Matrix<double, N, 1> dq = x.template tail<N>(), zero = Eigen::Matrix<double, N, 1>::Zero();
  const auto power = [&](const M& c) {  // dE/dt by differences along the flow
    const double h = 1e-6;
    Eigen::Matrix<double, 2 * N, 1> d = derivative(c, x, zero);
    const Eigen::Matrix<double, 2 * N, 1> a = x + h * d, b = x - h * d;
    return (total_energy(c, a.template head<N>(), a.template tail<N>()) - total_energy(c, b.template head<N>(), b.template tail<N>())) / (2 * h);
  };
  CHECK(power(damped) < power(plain) - 0.1 * dq.squaredNorm());
}

TEST_CASE("Cart-pole: its dynamics are the textbook's, the goal unstable and stabilisable", "[plant][cart_pole]") {
  // A point mass at the tip (I -> 0, r = L) on a cart: Tedrake, Underactuated Robotics,
  // ch. 3: x'' = (f + m_p s (l th'^2 + g c)) / (m_c + m_p s^2),
  //        th'' = (-f c - m_p l th'^2 c s - (m_c + m_p) g s) / (l (m_c + m_p s^2)).
  CartPoleParams p;
  p.cart_mass = 1.3, p.pole_mass = 0.7, p.length = 0.9, p.com = 0.9, p.inertia = 1e-12;
  const CartPoleModel m = make_model(p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> a(-3, 3);
  for (int n = 0; n < 50; ++n) {
    const double th = a(rng), w = a(rng), f = a(rng), s = std::sin(th), c = std::cos(th), l = p.length, g = p.g;
    const double den = p.cart_mass + p.pole_mass * s * s;
    const Eigen::Vector2d ddq = forward_dynamics(m, Eigen::Vector2d(a(rng), th), Eigen::Vector2d(a(rng), w), Eigen::Vector2d(f, 0));
    CHECK(ddq(0) == Approx((f + p.pole_mass * s * (l * w * w + g * c)) / den).epsilon(1e-9));
    CHECK(ddq(1) == Approx((-f * c - p.pole_mass * l * w * w * c * s - (p.cart_mass + p.pole_mass) * g * s) / (l * den)).epsilon(1e-9).margin(1e-9));
  }
  // The upright convention is the hanging one turned by pi.
  CartPoleParams up = p;
  up.zero = AngleZero::Upright;
  const CartPoleModel mu = make_model(up);
  const Eigen::Vector2d q(0.4, 0.3), dq(-0.2, 1.1), u(2.0, 0);
  CHECK((forward_dynamics(mu, q, dq, u) - forward_dynamics(m, Eigen::Vector2d(q(0), q(1) + M_PI), dq, u)).norm() < 1e-12);
}

TEST_CASE("Cart-pole: the cart's position is never wrapped, its angle is", "[plant][cart_pole]") {
  const ChainPlantConfig cfg = load_chain_config(src("configs/plants/cart-pole.toml"));
  const AnyPlantModel model = make_any_plant_model(cfg.params);
  REQUIRE(kind_of(model) == "cart_pole");
  const CartPoleModel& m = std::get<CartPoleModel>(model);
  const Eigen::Vector4d goal = Eigen::Map<const Eigen::Vector4d>(cfg.chain_case.target.data());
  ChainLqrWeights w;
  const ChainLqr lqr = design_chain_lqr(m, goal, w);
  ChainBalanceOptions o;
  o.duration = 30.0;
  // A whole turn off in the pole's angle is the goal; 2 pi metres off in the cart's
  // position is not: the LQR drives the cart home (wrapped, it would see no error and stay).
  std::vector<double> start = cfg.chain_case.target;
  start[1] += 2 * M_PI;
  const ChainBalanceResult turned = fly_chain_balance_from(model, cfg.chain_case, lqr, o, start);
  CHECK(turned.success);
  CHECK(turned.max_torque == Approx(0).margin(1e-9));  // at the goal from the start: nothing to do
  start = cfg.chain_case.target;
  start[0] += 2 * M_PI;
  const ChainBalanceResult moved = fly_chain_balance_from(model, cfg.chain_case, lqr, o, start);
  CHECK(moved.max_torque > 0.5);
  CHECK(std::abs(moved.final_state[0]) < 0.05);
  CHECK(moved.success);
  CHECK(PlantEstimatorModel<CartPoleModel>::wraps(1));
  CHECK_FALSE(PlantEstimatorModel<CartPoleModel>::wraps(0));
}

TEST_CASE("Plant files: the kind picks the model; bad kinds and keys are refused naming file, key and range", "[plant]") {
  for (const char* f : {"app", "acrobot", "pendubot", "cart-pole"}) {
    const ChainPlantConfig cfg = load_chain_config(src(std::string("configs/plants/") + f + ".toml"));
    INFO(f);
    CHECK(kind_of(make_any_plant_model(cfg.params)) == (std::string(f) == "cart-pole" ? "cart_pole" : "chain"));
  }
  const std::string base = "[plant]\nname = \"c\"\nkind = \"cart_pole\"\nactuated = [1]\n";
  const std::string cs = "[case]\nstart = [0, 0, 0, 0]\ntarget = [0, \"pi\", 0, 0]\n";
  const auto refused_with = [&](const std::string& plant, const std::string& key, const std::string& range) {
    test::refused_file("kind.toml", plant + cs, [](const std::string& path) { load_chain_config(path); }, key, range);
  };
  refused_with("[plant]\nname = \"c\"\nkind = \"cartpole\"\nactuated = [1]\n", "plant.kind", "\"chain\", \"cart_pole\"");
  refused_with(base + "pole_length = 0.5\npole_com = 0.6\n", "plant.pole_com", "[0, length = 0.5");
  refused_with(base + "cart_mass = -1\n", "plant.cart_mass", "(0, inf)");
  refused_with(base + "mass = [1, 1]\n", "plant.mass", "");  // a chain's key: unknown to this kind
  refused_with("[plant]\nname = \"c\"\nkind = \"cart_pole\"\nactuated = [3]\n", "plant.actuated", "[1, 2]");
  refused_with("[plant]\nname = \"c\"\nmass = [1, 1, 1, 1, 1]\nactuated = [1]\n", "plant.mass", "2 to 4");
}

TEST_CASE("Cart-pole sweep: the chains' sweep flies a plant kind of its own", "[plant][cart_pole]") {
  const mc::ChainSweepConfig s = mc::load_chain_sweep_config(src("configs/sweeps/cart-pole.toml"));
  const mc::SweepPlan plan = mc::sweep_plan(s);
  REQUIRE(s.cases.size() == 1);
  CHECK(plan.config["cases"][0]["kind"] == "cart_pole");
  const auto& d = std::get<mc::ChainDesign<CartPoleModel>>(s.cases[0].design);
  ChainFlightOptions fo = s.flight;
  fo.steps = d.nominal.steps;
  const ChainFlightResult ref = fly_chain_nominal(d.model, d.joint, s.cases[0].plant.chain_case, d.nominal.samples, d.tvlqr, fo);
  REQUIRE(ref.success);
  int checked = 0;
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    const mc::PlanCell& cell = plan.cells[c];
    if (cell.pipeline != "tvlqr" || (cell.level != 0 && cell.level != 20)) continue;
    const nlohmann::json a = plan.run(static_cast<int>(c), 3, 1), b = plan.run(static_cast<int>(c), 3, 1);
    INFO(cell.id);
    CHECK(a == b);  // the same draws, the same row
    if (cell.level == 0) {  // level 0: the nominal plant and inputs, as the flight above
      CHECK(a["success"] == true);
      CHECK(a["metrics"]["final_angle_error"].get<double>() == Approx(ref.final_angle_error).margin(1e-12));
    }
    if (cell.parameter == "mass" && cell.level == 20) {  // both bodies drawn, the cart's mass too
      CHECK(a["sampled"].contains("mass1"));
      CHECK(a["sampled"].contains("mass2"));
    }
    ++checked;
  }
  CHECK(checked >= 18);
}
