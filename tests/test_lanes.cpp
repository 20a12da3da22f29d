// Trials in lanes (numerics/lanes.hpp, model/model_lanes.hpp, numerics/rk4_lanes.hpp,
// simulate_closed_loop_lanes; docs/performance.md, 'Trials in lanes'): a trial's result
// does not depend on its lane, its neighbours or the width. Every comparison is bit for
// bit: the lanes are the scalar arithmetic, not an approximation of it.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include <Eigen/LU>

#include <boost/numeric/odeint/algebra/vector_space_algebra.hpp>
#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "swingup/io/closed_loop_io.hpp"
#include "swingup/io/config.hpp"
#include "swingup/model/model_lanes.hpp"
#include "swingup/numerics/rk4_lanes.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec6& a, const Vec6& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 6) == 0; }

PlantParams perturbed(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> f(1 - spread, 1 + spread);
  PlantParams p;
  for (int i = 0; i < 3; ++i) p.m(i) *= f(rng), p.J(i) *= f(rng), p.l(i) *= f(rng), p.L(i) *= f(rng);
  p.g *= f(rng);
  return p;
}
Vec6 random_state(std::mt19937_64& rng, double q_max, double dq_max) {
  std::uniform_real_distribution<double> q(-q_max, q_max), dq(-dq_max, dq_max);
  return (Vec6() << q(rng), q(rng), q(rng), dq(rng), dq(rng), dq(rng)).finished();
}
template <int W>
Vec6 lane_of(const Vec6Lanes<W>& x, int l) {
  Vec6 v;
  for (int j = 0; j < 6; ++j) v(j) = lane(x(j), l);
  return v;
}
}  // namespace

TEST_CASE("lanes: the model's derivative in 4 lanes is each plant's scalar derivative, bit for bit", "[lanes][model]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50, 50);
  long compared = 0, differing = 0;
  for (int n = 0; n < 2000; ++n) {
    // Large angles take the kernels' other argument reductions (and special-case path).
    const double q_max = n % 50 == 0 ? 1e300 : n % 20 == 0 ? 1e8 : n % 10 == 0 ? 1e4 : 7.0;
    PlantCoefficients c[4];
    Vec6 x[4];
    double tau[4];
    Vec3 d[4];
    PlantLanes<4> pl;
    Vec6Lanes<4> xl;
    Lanes<4> taul(0.0);
    Vec3Lanes<4> dl;
    for (int l = 0; l < 4; ++l) {
      c[l] = coefficients(perturbed(rng, 0.3));
      x[l] = random_state(rng, q_max, 30.0);
      tau[l] = u(rng);
      d[l] = Vec3(u(rng), u(rng), u(rng)) * 0.1;
      set_plant_lane(pl, l, c[l]);
      for (int j = 0; j < 6; ++j) set_lane(xl(j), l, x[l](j));
      for (int j = 0; j < 3; ++j) set_lane(dl(j), l, d[l](j));
      set_lane(taul, l, tau[l]);
    }
    const Vec6Lanes<4> dx = state_derivative(pl, xl, taul, dl);
    for (int l = 0; l < 4; ++l) {
      const Vec6 alone = state_derivative(c[l], x[l], tau[l], d[l]);
      ++compared;
      if (!same_bits(lane_of<4>(dx, l), alone)) ++differing;
      // W = 1 is the scalar model itself, through the same template.
      PlantLanes<1> p1;
      set_plant_lane(p1, 0, c[l]);
      const Vec6Lanes<1> one = state_derivative(p1, Vec6Lanes<1>(x[l]), tau[l], Vec3Lanes<1>(d[l]));
      if (!same_bits(Vec6(one), alone)) ++differing;
    }
  }
  CHECK(compared == 8000);
  CHECK(differing == 0);
}

// The scalar model's solve, spelled out for the lanes (model_terms.hpp), rounds as the
// Eigen inverse and product it replaced: the model did not move.
TEST_CASE("lanes: the scalar model's written-out solve is Eigen's inverse times the forces, bit for bit", "[lanes][model]") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-50, 50);
  int differing = 0;
  for (int n = 0; n < 5000; ++n) {
    const PlantCoefficients c = coefficients(perturbed(rng, 0.3));
    const Vec6 x = random_state(rng, 7.0, 30.0);
    const Vec3 q = x.head<3>(), dq = x.tail<3>(), d = Vec3(u(rng), u(rng), u(rng)) * 0.1;
    const double tau = u(rng);
    const Vec3 eigen = mass_matrix(c, q).inverse() * (Vec3(tau + d(0), d(1), d(2)) - coriolis(c, q, dq) - gravity(c, q));
    const Vec3 ours = forward_dynamics(c, q, dq, tau, d);
    differing += std::memcmp(eigen.data(), ours.data(), sizeof(double) * 3) != 0;
  }
  CHECK(differing == 0);
}

TEST_CASE("lanes: an RK4 step in lanes is odeint's runge_kutta4 step, bit for bit, each lane its own t and h", "[lanes]") {
  using Odeint = boost::numeric::odeint::runge_kutta4<Vec6, double, Vec6, double, boost::numeric::odeint::vector_space_algebra>;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const PlantCoefficients c = coefficients(PlantParams{});
  // A time-varying torque, so that a stage at the wrong time would show.
  const auto tau_at = [](double t) { return 40.0 * std::sin(7.0 * t); };
  int differing = 0;
  for (int n = 0; n < 500; ++n) {
    Vec6 x[4];
    double t[4], h[4];
    Vec6Lanes<4> xl;
    Lanes<4> tl(0.0), hl(0.0);
    for (int l = 0; l < 4; ++l) {
      x[l] = random_state(rng, 3.5, 10.0);
      t[l] = 8.0 * u(rng);
      h[l] = 1e-4 + 1e-3 * u(rng);
      for (int j = 0; j < 6; ++j) set_lane(xl(j), l, x[l](j));
      tl.set(l, t[l]), hl.set(l, h[l]);
    }
    Odeint stepper;
    for (int l = 0; l < 4; ++l)
      stepper.do_step([&](const Vec6& y, Vec6& dy, double s) { dy = state_derivative(c, y, tau_at(s)); }, x[l], t[l], h[l]);
    PlantLanes<4> pl;
    for (int l = 0; l < 4; ++l) set_plant_lane(pl, l, c);
    rk4_lanes_step(
        [&](const Vec6Lanes<4>& y, Vec6Lanes<4>& dy, Lanes<4> s) {
          Lanes<4> tau(0.0);
          for (int l = 0; l < 4; ++l) tau.set(l, tau_at(s[l]));
          dy = state_derivative(pl, y, tau, Vec3Lanes<4>::Constant(Lanes<4>(0.0)));
        },
        xl, tl, hl);
    for (int l = 0; l < 4; ++l) differing += !same_bits(lane_of<4>(xl, l), x[l]);
  }
  CHECK(differing == 0);
}

namespace {
Config load(const std::string& name) { return load_config(std::string(SWINGUP_SOURCE_DIR "/configs/") + name + ".toml"); }

// Trials as a sweep draws them, each with its own departures from the model: plants,
// starts, noise streams, delays, lags, a rate limit, disturbances off the control grid.
std::vector<LaneTrial> varied_trials(const Config& cfg, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<LaneTrial> trials;
  for (int i = 0; i < n; ++i) {
    // Every fourth trial on the model itself, from its start: those succeed.
    LaneTrial t{perturbed(rng, 0.01 * (i % 4)), cfg.problem.x0, cfg.closed_loop};
    if (i % 4) t.x0.head<3>() += Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.02;
    Imperfections& im = t.options.imperfections;
    im.noise = CounterRng{seed, static_cast<std::uint64_t>(i) + 1};
    if (i % 4 == 0) {
      trials.push_back(t);
      continue;
    }
    im.viscous = Vec3::Constant(0.001 * u(rng));
    if (i % 2) im.coulomb = Vec3::Constant(0.01 * u(rng));
    im.q_noise = i % 3 ? 1e-4 : 0.0;
    im.dq_noise = i % 5 == 1 ? 1e-3 : 0.0;
    im.torque_noise = i % 4 == 2 ? 0.2 : 0.0;
    im.delay_samples = i % 6 == 3 ? 2 : 0;
    im.lag = i % 7 == 4 ? 2e-3 : 0.0;
    if (i % 5 == 2) t.options.actuator.rate_limit = 5000.0;
    if (i % 3 == 1) t.options.disturbances = {{0, 0.5, 0.8 + 0.4 * u(rng), 1.9 + 0.3 * u(rng)}};
    trials.push_back(t);
  }
  return trials;
}

// Every trial's outcome from simulate_closed_loop alone, as the dumped metrics or the error.
std::vector<std::string> alone(const std::vector<LaneTrial>& trials, const Pipeline& p) {
  std::vector<std::string> out;
  for (const LaneTrial& t : trials) {
    try {
      out.push_back(metrics_to_json(simulate_closed_loop(t.plant, p, t.x0, t.options).metrics).dump());
    } catch (const std::exception& e) {
      out.push_back(std::string("error: ") + e.what());
    }
  }
  return out;
}
std::vector<std::string> in_lanes(const std::vector<LaneTrial>& trials, const Pipeline& p, int lanes) {
  std::vector<std::string> out;
  for (const LaneOutcome& o : simulate_closed_loop_lanes(trials, p, lanes))
    out.push_back(o.error ? "error: " + *o.error : metrics_to_json(o.result.metrics).dump());
  return out;
}
}  // namespace

TEST_CASE("lanes: a batch of trials gives each trial's result alone, whatever the width and the neighbours",
          "[lanes][closed_loop]") {
  // The paper's controller on its case (whose open-loop passive links fall: every trial
  // fails, at its own time), and the TVLQR on a torque-limited nominal (the actuator's
  // pieces matter there; its unperturbed trials succeed).
  for (const auto& [name, swing] : {std::pair<const char*, const char*>{"case2", "nftsmc"}, {"limited/case2", "tvlqr"}}) {
    const Config cfg = load(name);
    PipelineSpec spec = cfg.pipeline;
    spec.swing_up = swing;
    const Pipeline p = design_pipeline(cfg, spec, cfg.trajectory);
    std::vector<LaneTrial> trials = varied_trials(cfg, 13, 3);
    trials[5].options.plant_integrator = PlantIntegrator::Reference;  // runs alone inside the batch
    trials[8].options.t_after = -1.0;                                  // refused at set-up
    const std::vector<std::string> expected = alone(trials, p);
    INFO(name << " " << swing << ": " << expected[0]);
    CHECK(expected[8].rfind("error: ", 0) == 0);
    const long successes = std::count_if(expected.begin(), expected.end(),
                                         [](const std::string& s) { return s.find("\"success\":true") != std::string::npos; });
    CHECK(successes >= (std::string(swing) == "tvlqr" ? 3 : 0));
    CHECK(in_lanes(trials, p, 4) == expected);
    CHECK(in_lanes(trials, p, 1) == expected);
    set_lanes_in_registers(false);  // the path of a CPU without AVX2
    CHECK(in_lanes(trials, p, 4) == expected);
    set_lanes_in_registers(true);
    // The same trials in another order: other neighbours, other lanes.
    std::vector<LaneTrial> reversed(trials.rbegin(), trials.rend());
    std::vector<std::string> back = in_lanes(reversed, p, 4);
    std::reverse(back.begin(), back.end());
    CHECK(back == expected);
  }
}

TEST_CASE("lanes: the state switch rule, sensing and a trace come out of a lane as they do alone", "[lanes][closed_loop]") {
  Config cfg = load("limited/effort/case2");
  cfg.sensing.estimator = EstimatorKind::Ekf;
  cfg.sensing.sensor.counts_per_rev = Vec3::Constant(4096);
  PipelineSpec spec = cfg.pipeline;
  spec.swing_up = "tvlqr";
  const Pipeline with_sensing = design_pipeline(cfg, spec, cfg.trajectory);
  spec.rule = SwitchRule::State;
  Config plain = load("case2");
  spec.swing_up = "nftsmc";
  const Pipeline state_rule = design_pipeline(plain, spec, plain.trajectory);
  for (const auto& [c, p] : {std::pair<const Config*, const Pipeline*>{&cfg, &with_sensing}, {&plain, &state_rule}}) {
    std::vector<LaneTrial> trials = varied_trials(*c, 6, 9);
    trials[2].options.record_trace = true;
    const std::vector<std::string> expected = alone(trials, *p);
    CHECK(in_lanes(trials, *p, 4) == expected);
    const ClosedLoopResult a = simulate_closed_loop(trials[2].plant, *p, trials[2].x0, trials[2].options);
    const LaneOutcome b = simulate_closed_loop_lanes(trials, *p, 4)[2];
    REQUIRE(b.result.trace.size() == a.trace.size());
    REQUIRE(!a.trace.empty());
    int differing = 0;
    for (size_t k = 0; k < a.trace.size(); ++k)
      differing += !same_bits(a.trace[k].x, b.result.trace[k].x) || !same_bits(a.trace[k].x_seen, b.result.trace[k].x_seen) ||
                   !same_bits(a.trace[k].applied, b.result.trace[k].applied);
    CHECK(differing == 0);
  }
}

