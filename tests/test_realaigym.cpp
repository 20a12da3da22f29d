// The RealAIGym protocol (montecarlo/realaigym.hpp, simulation/realaigym_flight.hpp,
// docs/realaigym.md): their scoring rule recomputes their published scores from their
// published runs; a delay shows the controller the state of d steps ago; noise touches
// the velocities alone and is keyed by the seed; the model variations have their
// semantics; the whole protocol gives the same runs on 1 and 2 threads.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "realaigym.hpp"
#include "swingup/io/dfki_trajectory_file.hpp"
#include "test_util.hpp"

using namespace swingup;
using namespace swingup::mc;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }
std::vector<std::vector<bool>> singles(const nlohmann::json& successes) {
  std::vector<std::vector<bool>> out;
  for (const auto& s : successes) out.push_back({s.get<bool>()});
  return out;
}
}  // namespace

TEST_CASE("RealAIGym: their scoring rule gives their published scores from their runs", "[realaigym]") {
  for (const char* f : {"acrobot-tvlqr-v2", "pendubot-tvlqr-v2"}) {
    INFO(f);
    std::ifstream in(src(std::string("tests/data/realaigym/") + f + ".json"));
    const nlohmann::json d = nlohmann::json::parse(in);
    const nlohmann::json& r = d["results"];
    std::vector<std::vector<bool>> model;
    for (const auto& [name, p] : r["model_robustness"].items())
      for (const auto& s : p["successes"]) model.push_back({s.get<bool>()});
    CHECK(realaigym_score(model) == Approx(d["scores"]["model"].get<double>()).epsilon(1e-12));
    std::vector<std::vector<bool>> noise;
    for (const auto& level : r["meas_noise_robustness"]["None"]["successes"]) noise.push_back(level.get<std::vector<bool>>());
    CHECK(noise.size() == 21);
    CHECK(realaigym_score(noise) == Approx(d["scores"]["measurement_noise"].get<double>()).epsilon(1e-12));
    CHECK(realaigym_score(singles(r["delay_robustness"]["successes"])) == Approx(d["scores"]["delay"].get<double>()).epsilon(1e-12));
    CHECK(realaigym_score(singles(r["perturbation_robustness"]["successes"])) ==
          Approx(d["scores"]["perturbation"].get<double>()).epsilon(1e-12));
  }
  CHECK(realaigym_score({{true, true, true, true, true, true, false, false, false, false}}) == 1.0);  // 6 of 10
  CHECK(realaigym_score({{true, true, true, true, true, false, false, false, false, false}}) == 0.0);  // 5 of 10: not more than half
}

TEST_CASE("RealAIGym flight: a delay shows the state of d steps ago; noise only on velocities, keyed by its seed", "[realaigym]") {
  const RealAiGymConfig c = load_realaigym_config(src("configs/realaigym/pendubot-v2.toml"));
  const ChainModel<2> plant = make_chain_model(std::get<ChainParams<2>>(c.plant.params));
  RealAiGymOptions o = c.run;
  o.t_final = 0.5;
  const auto fly = [&](const RealAiGymConditions& cond, std::vector<Eigen::Vector4d>& seen) {
    seen.clear();
    const auto ctrl = [&](long, double t, const Eigen::Vector4d& y) {
      seen.push_back(y);
      return 3.0 * std::sin(10 * t);
    };
    return fly_realaigym(plant, 0, Eigen::Vector4d::Zero().eval(), ctrl, cond, o);
  };
  std::vector<Eigen::Vector4d> now, late, noisy, again, other;
  RealAiGymConditions base, delayed, n1, n2;
  delayed.delay_steps = 7;
  const Eigen::Vector4d x0 = fly(base, now), x7 = fly(delayed, late);
  REQUIRE(now.size() == 250);
  CHECK(x0 == x7);  // the command is a function of time here: the delay changes what is seen, not the flight
  for (size_t k = 0; k < now.size(); ++k) CHECK(late[k] == now[k < 7 ? 0 : k - 7]);
  n1.velocity_sigma = n2.velocity_sigma = 0.3;
  n2.noise = CounterRng{2, 0};
  fly(n1, noisy), fly(n1, again), fly(n2, other);
  CHECK(noisy == again);
  CHECK(noisy != other);
  for (size_t k = 0; k < now.size(); ++k) {
    CHECK(noisy[k].head<2>() == now[k].head<2>());
    CHECK(noisy[k].tail<2>() != now[k].tail<2>());
  }
}

TEST_CASE("RealAIGym: the model variations keep their semantics", "[realaigym]") {
  const ChainParams<2> p = std::get<ChainParams<2>>(load_chain_config(src("configs/plants/acrobot-ideal.toml")).params);
  const ChainModel<2> c = make_chain_model(p);
  const Eigen::Vector2d q(0.7, -0.4);
  // m1r1 moves r1 at fixed m1 and pivot inertia: the mass matrix stays, link 1's gravity scales.
  const ChainModel<2> m1r1 = make_chain_model(realaigym_varied(p, "m1r1", 1.25));
  CHECK((mass_matrix<2>(m1r1, q) - mass_matrix<2>(c, q)).norm() < 1e-15);
  CHECK(m1r1.a(0) == Approx(c.a(0) + 0.25 * p.m(0) * p.r(0)).epsilon(1e-14));
  // Ir on both motors at gear ratio gr: M11 += (gr^2 + 1) Ir, M12 -= gr Ir, M22 += gr^2 Ir (theirs).
  const double Ir = 1e-4, gr = p.gear_ratio(0);
  const Eigen::Matrix2d dM = mass_matrix<2>(make_chain_model(realaigym_varied(p, "Ir", Ir)), q) - mass_matrix<2>(c, q);
  CHECK(dM(0, 0) == Approx((gr * gr + 1) * Ir).epsilon(1e-9));
  CHECK(dM(0, 1) == Approx(-gr * Ir).epsilon(1e-9));
  CHECK(dM(1, 1) == Approx(gr * gr * Ir).epsilon(1e-9));
  // Anti-damping is a plant here (their b in [-0.1, 0.1]), and a plant file still refuses it.
  CHECK(realaigym_varied(p, "b1", -0.1).viscous(0) == -0.1);
  ChainParams<2> bad = p;
  bad.viscous(0) = -0.1;
  CHECK_THROWS_AS(validate(bad), InvalidParameter);
}

TEST_CASE("RealAIGym: the whole protocol gives the same runs on 1 and 2 threads", "[realaigym]") {
  const RealAiGymConfig c = load_realaigym_config(src("configs/realaigym/acrobot-v2.toml"));
  const nlohmann::json a = run_realaigym(c, 1, 1), b = run_realaigym(c, 1, 2), d = run_realaigym(c, 2, 2);
  CHECK(a == b);
  CHECK(a["runs"] == 722);
  CHECK(a["successes"]["model"] == d["successes"]["model"]);  // deterministic categories ignore the seed
  CHECK(a["successes"]["velocity_noise"] != d["successes"]["velocity_noise"]);
}

TEST_CASE("RealAIGym: the port of their TVLQR agrees with their published runs in the deterministic categories and the replayed pulses", "[realaigym][dfki]") {
  for (const char* robot : {"acrobot", "pendubot"}) {
    INFO(robot);
    const RealAiGymConfig c = load_realaigym_config(src(std::string("configs/realaigym/") + robot + "-v2-dfki-tvlqr.toml"));
    const nlohmann::json ours = run_realaigym(c, 1, 2);
    std::ifstream in(src(std::string("tests/data/realaigym/") + robot + "-tvlqr-v2.json"));
    const nlohmann::json theirs = nlohmann::json::parse(in)["results"];
    long same = 0, runs = 0;
    for (const auto& [name, p] : theirs["model_robustness"].items()) {
      const std::vector<bool> a = ours["model_runs"][name].get<std::vector<bool>>(), b = p["successes"].get<std::vector<bool>>();
      REQUIRE(a.size() == b.size());
      for (size_t i = 0; i < a.size(); ++i) same += a[i] == b[i], ++runs;
    }
    const auto flat = [](const nlohmann::json& levels) {
      std::vector<bool> v;
      for (const auto& l : levels) v.push_back(l[0].get<bool>());
      return v;
    };
    for (const auto& [mine, key] : {std::pair<const char*, const char*>{"response", "u_responsiveness_robustness"}, {"delay", "delay_robustness"}}) {
      const std::vector<bool> a = flat(ours["successes"][mine]), b = theirs[key]["successes"].get<std::vector<bool>>();
      REQUIRE(a.size() == b.size());
      for (size_t i = 0; i < a.size(); ++i) same += a[i] == b[i], ++runs;
    }
    CHECK(runs == 252);
    INFO(same << " of " << runs << " runs as theirs");
    CHECK(same >= 0.98 * runs);
    // Their perturbation runs' pulses, replayed (configs/realaigym/pulses/): run for run too.
    const std::vector<bool> a = flat(ours["successes"]["perturbation"]), b = theirs["perturbation_robustness"]["successes"].get<std::vector<bool>>();
    REQUIRE(a.size() == 50);
    long pulses = 0;
    for (size_t i = 0; i < a.size(); ++i) pulses += a[i] == b[i];
    CHECK(pulses >= 49);
  }
}

TEST_CASE("RealAIGym: a trajectory CSV that is not one is refused naming the file and the line", "[realaigym][dfki]") {
  const auto refused = [](const std::string& text, const std::string& where, const std::string& what) {
    test::refused_file("traj.csv", text, [](const std::string& path) { read_dfki_trajectory(path); }, where, what);
  };
  const std::string head = "time,pos1,pos2,vel1,vel2,tau1,tau2,K11\n";
  refused("time,pos1,pos2,vel1,vel2,tau1\n0,0,0,0,0,0\n", "line 1", "tau2");
  refused(head + "0,0,0,0,0,0,0,0\n0.001,0,nan,0,0,0,0,0\n", "line 3", "pos2");
  refused(head + "0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0\n0.003,0,0,0,0,0,0,0\n", "line 3", "even spacing");
  refused(head + "0,0,0,0,0,0,0,0\n", "", "at least 2");
  const std::string ok = test::write_temp("traj.csv", head + "0, 1, 2, 3, 4, 5, 6, 7\n0.001, 1, 2, 3, 4, 5, 6, 7\n");
  const DfkiTrajectory t = read_dfki_trajectory(ok);
  test::remove_temp(ok);
  CHECK(t.t.size() == 2);
  CHECK(t.x[1] == Eigen::Vector4d(1, 2, 3, 4));
  CHECK(t.u[1] == Eigen::Vector2d(5, 6));
  // The fit: a cubic is reproduced exactly on every piece; a series of zeros stays zero.
  std::vector<double> ts, ys, zs(400, 0.0);
  for (int k = 0; k < 400; ++k) ts.push_back(k * 0.01), ys.push_back(1 - 2 * ts.back() + 0.5 * std::pow(ts.back(), 3));
  const PiecewiseCubic f = fit_piecewise_cubic(ts, ys, 7), z = fit_piecewise_cubic(ts, zs, 7);
  CHECK(f.t_last.size() == 7);
  for (double x : {0.0, 0.555, 1.7, 3.99}) CHECK(f(x) == Approx(1 - 2 * x + 0.5 * x * x * x).margin(1e-9));
  CHECK(z(2.0) == 0.0);
}

TEST_CASE("RealAIGym: an EKF on the angles alone makes the runs blind to the velocities' noise, which fells the TVLQR without it", "[realaigym]") {
  // The velocity-noise category alone, at no noise and at their largest sigma: the
  // estimator never reads a measured velocity, so every noisy run flies as the clean one.
  const auto noise_only = [](RealAiGymConfig c) {
    c.model.clear(), c.torque_sigmas = {0.0}, c.responses = {1.0}, c.delays = {0.0}, c.perturbation_runs = 0;
    c.velocity_sigmas = {0.0, 0.5}, c.repetitions = 6;
    return c;
  };
  const RealAiGymConfig ekf = noise_only(load_realaigym_config(src("configs/realaigym/acrobot-v2-ekf.toml")));
  RealAiGymConfig raw = ekf;
  raw.sensing.estimator = EstimatorKind::None;
  const nlohmann::json a = run_realaigym(ekf, 3, 2), b = run_realaigym(raw, 3, 2);
  const nlohmann::json& g = a["successes"]["velocity_noise"];
  REQUIRE(g.size() == 2);
  CHECK(g[0] == std::vector<bool>(6, true));
  CHECK(g[1] == g[0]);
  const auto& h = b["successes"]["velocity_noise"];
  CHECK(h[0] == std::vector<bool>(6, true));
  CHECK(std::count(h[1].begin(), h[1].end(), true) < 3);  // the same controller on the raw measurement
}
