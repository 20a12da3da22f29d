// Config loading: the shipped configs load; malformed ones name the file, the key
// and the allowed range.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "swingup/io/config.hpp"
#include "swingup/io/params_json.hpp"
#include "sweep_config.hpp"

using namespace swingup;

namespace {
constexpr double kPi = 3.14159265358979323846;
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }
}  // namespace

TEST_CASE("The shipped case configs load with the paper's cases", "[config]") {
  const Config c1 = load_config(src("configs/case1.toml"));
  const Config c2 = load_config(src("configs/case2.toml"));
  const Config c3 = load_config(src("configs/case3.toml"));
  CHECK(c1.problem.q_target.isApprox(Vec3(0, -2 * kPi, 2 * kPi)));
  CHECK(c2.problem.q_target.norm() == 0.0);
  CHECK(c3.problem.q_target.isApprox(Vec3(0, -10 * kPi, 6 * kPi)));
  CHECK(c1.problem.ts_min == 2.0);
  CHECK(c2.problem.ts_max == 3.0);
  CHECK(c3.problem.ts_min == 3.0);
  CHECK(c2.problem.x0(0) == Approx(-kPi));
  CHECK(c2.problem.plant.m(1) == 5.686);
  CHECK(c2.trajectory.n_gauss == 2);
  // The shipped nominals end at the upright, inside their t_s windows.
  for (const Config* c : {&c1, &c2, &c3}) {
    CHECK(c->trajectory.ts >= c->problem.ts_min);
    CHECK(c->trajectory.ts <= c->problem.ts_max);
  }
  // An including config drops an inherited terminal correction with "correction = []".
  CHECK(c2.trajectory.correction.terms > 0);
  CHECK(load_config(src("configs/balance.toml")).trajectory.correction.terms == 0);
}

TEST_CASE("Every bad config in tests/data/bad is refused with its key named", "[config]") {
  // file -> key the message must name
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"missing_key.toml", "plant.J"},       {"wrong_type.toml", "plant.m"},
      {"unknown_key.toml", "plant.mass"},    {"negative_mass.toml", "plant.m[1]"},
      {"reversed_ts.toml", "case.ts_interval"}, {"nonfinite.toml", "trajectory.A1"},
      {"bad_target.toml", "case.target_q[1]"},  {"bad_method.toml", "integrator.method"},
      {"bad_disturbance.toml", "disturbance[0].joint"}, {"bad_nftsmc.toml", "nftsmc.r1"},
      {"bad_correction.toml", "trajectory.correction_power"},
      {"negative_torque_limit.toml", "actuator.torque_limit"}, {"negative_rate_limit.toml", "actuator.rate_limit"},
      {"simulation_torque_limit.toml", "simulation.torque_limit"}, {"missing_actuator.toml", "actuator"},
      {"rate_limit_continuous.toml", "actuator.rate_limit"},
      {"sensing_coarse.toml", "sensing.counts_per_rev[1]"}, {"sensing_delay.toml", "sensing.delay"},
      {"sensing_covariance.toml", "sensing.measurement_covariance"}, {"sensing_continuous.toml", "sensing.estimator"},
      {"sensing_balance_covariance.toml", "sensing.balance_process_covariance"},
      {"sensing_fractional.toml", "sensing.counts_per_rev[0]"},
      {"sensing_start_std.toml", "sensing.observer_start_dq_std"},
  };
  for (const auto& [file, key] : cases) {
    const std::string path = src("tests/data/bad/" + file);
    INFO(path);
    try {
      load_config(path);
      FAIL("accepted " << path);
    } catch (const ConfigError& e) {
      CHECK(e.file == path);
      CHECK(e.key == key);
      CHECK(std::string(e.what()).find(path) != std::string::npos);
    }
  }
}

TEST_CASE("The old [simulation] torque_limit says where the limit went", "[config][actuator]") {
  CHECK_THROWS_WITH(load_config(src("tests/data/bad/simulation_torque_limit.toml")),
                    Catch::Contains("moved to [actuator] torque_limit"));
  // Every shipped case carries the paper's 186 N m; the Fig. 8 study turns it off.
  for (const char* f : {"case1", "case2", "case3", "balance", "robust/case1", "robust/case2"})
    CHECK(load_config(src(std::string("configs/") + f + ".toml")).closed_loop.actuator.torque_limit == 186.0);
  CHECK(load_config(src("configs/studies/fig8-disturbance.toml")).closed_loop.actuator.torque_limit == 0.0);
}

TEST_CASE("Angles in configs accept multiples of pi", "[config]") {
  double v = 0;
  CHECK(parse_angle("pi", v));
  CHECK(v == Approx(kPi));
  CHECK(parse_angle("-10pi", v));
  CHECK(v == Approx(-10 * kPi));
  CHECK(parse_angle("0.5 * pi", v));
  CHECK(v == Approx(0.5 * kPi));
  CHECK_FALSE(parse_angle("tau", v));
  CHECK_FALSE(parse_angle("2x pi", v));
}

TEST_CASE("params JSON round-trips and rejects bad entries", "[config]") {
  TrajectoryParams p;
  p.n_gauss = 3;
  p.ts = 2.75;
  p.A = {1.5, -2.5, 0.25};
  p.t = {0.1, 0.7, 1.3};
  p.s = {0.2, 0.3, 0.4};
  p.k = 4.25;
  const nlohmann::json j = params_to_json(p);
  const TrajectoryParams q = params_from_json(j, "x.json");
  CHECK(q.n_gauss == 3);
  CHECK(q.ts == p.ts);
  CHECK(q.A == p.A);
  CHECK(q.s == p.s);
  CHECK(q.k == p.k);
  nlohmann::json bad = j;
  bad["s2"] = -1.0;
  CHECK_THROWS_AS(params_from_json(bad, "x.json"), ConfigError);
  bad = j;
  bad.erase("k");
  CHECK_THROWS_WITH(params_from_json(bad, "x.json"), Catch::Contains("params.k"));
  bad = j;
  bad["extra"] = 1.0;
  CHECK_THROWS_WITH(params_from_json(bad, "x.json"), Catch::Contains("params.extra"));
}

TEST_CASE("params JSON carries the terminal correction and rejects a bad one", "[config][correction]") {
  TrajectoryParams p;
  p.ts = 2.5;
  p.A = {1.5, -2.5};
  p.t = {0.1, 0.7};
  p.s = {0.2, 0.3};
  p.k = 4.25;
  p.correction.terms = 3;
  p.correction.power = 6;
  p.correction.c = {0.125, -0.5, 0.03125};
  const nlohmann::json j = params_to_json(p);
  const TrajectoryParams q = params_from_json(j, "x.json");
  CHECK(q.correction.terms == 3);
  CHECK(q.correction.power == 6);
  CHECK(q.correction.c == p.correction.c);
  // The reference itself is the same function of time after the round trip.
  const ActiveTrajectory a{p, -kPi, 0.0}, b{q, -kPi, 0.0};
  CHECK(a(2.0).ddq == b(2.0).ddq);
  TrajectoryParams plain = p;
  plain.correction.terms = 0;
  CHECK_FALSE(params_to_json(plain).contains("correction"));
  CHECK(params_from_json(params_to_json(plain), "x.json").correction.terms == 0);
  nlohmann::json bad = j;
  bad["correction"] = nlohmann::json::array();
  CHECK_THROWS_WITH(params_from_json(bad, "x.json"), Catch::Contains("params.correction"));
  bad = j;
  bad["correction"][1] = "x";
  CHECK_THROWS_WITH(params_from_json(bad, "x.json"), Catch::Contains("params.correction[1]"));
  bad = j;
  bad["correction_power"] = 1;
  CHECK_THROWS_WITH(params_from_json(bad, "x.json"), Catch::Contains("params.correction_power"));
}

TEST_CASE("A study config includes a case config and overrides or adds tables", "[config]") {
  const Config base = load_config(src("configs/case2.toml"));
  const Config c = load_config(src("configs/studies/fig8-disturbance.toml"));
  CHECK(c.problem.q_target == base.problem.q_target);
  CHECK(c.trajectory.ts == base.trajectory.ts);
  REQUIRE(c.closed_loop.disturbances.size() == 1);
  CHECK(c.closed_loop.disturbances[0].joint == 0);
  CHECK(c.closed_loop.disturbances[0].amplitude == 0.5);
  CHECK(base.closed_loop.disturbances.empty());
}

TEST_CASE("A file name in a config is relative to the file that writes it, through includes", "[config]") {
  // tmp/a/case.toml includes configs/limited/case2.toml, whose nominal is "../nominals/case2.json":
  // that name must mean configs/nominals/case2.json, not tmp/nominals/case2.json.
  char tmpl[] = "/tmp/swingup_paths_XXXXXX";
  REQUIRE(mkdtemp(tmpl) != nullptr);
  const std::string dir = tmpl;
  REQUIRE(std::system(("mkdir -p " + dir + "/a " + dir + "/b " + dir + "/c").c_str()) == 0);
  std::ofstream(dir + "/a/case.toml") << "include = \"" << src("configs/limited/case2.toml") << "\"\n";
  const Config inherited = load_config(dir + "/a/case.toml");
  CHECK(inherited.nominal_path == src("configs/limited/../nominals/case2.json"));
  REQUIRE(inherited.nominal);

  // The including file's own name is relative to the including file (c/n.json, a copy).
  REQUIRE(std::system(("cp " + src("configs/nominals/case2.json") + " " + dir + "/c/n.json").c_str()) == 0);
  std::ofstream(dir + "/b/case.toml") << "include = \"../a/case.toml\"\n[trajectory]\nnominal = \"../c/n.json\"\n";
  CHECK(load_config(dir + "/b/case.toml").nominal_path == dir + "/b/../c/n.json");

  // A sweep's cases, written in an included sweep file, are relative to that file.
  std::ofstream(dir + "/b/base.toml") << "[sweep]\ncases = [\"case.toml\"]\ntrials = 1\nlevels = [0]\n";
  std::ofstream(dir + "/a/sweep.toml") << "include = \"../b/base.toml\"\n";
  const mc::SweepConfig s = mc::load_sweep_config(dir + "/a/sweep.toml");
  REQUIRE(s.cases.size() == 1);
  CHECK(s.cases[0].nominal_path == dir + "/a/../b/../c/n.json");  // via b/base.toml, then b/case.toml
  CHECK(s.case_paths[0] == "case.toml");  // the manifest keeps the name as written
  std::system(("rm -rf " + dir).c_str());
}
