// Chain sweeps (montecarlo/chain_sweep.hpp, docs/plants.md 'Sweeps'): the perturbation
// table draws what it says, a trial at level 0 is the nominal flight, the nominal's own
// torques reproduce its samples on the nominal plant, the limit holds under torque noise,
// rows do not depend on the thread count, and bad sweeps are refused before any trial.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "chain_sweep.hpp"
#include "sweep_config.hpp"
#include "roa.hpp"
#include "sweep_runner.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/numerics/parallel.hpp"
#include "test_util.hpp"

using namespace swingup;
using namespace swingup::mc;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

const ChainSweepConfig& test_sweep() {
  static const ChainSweepConfig s = load_chain_sweep_config(src("tests/data/chain_sweep.toml"));
  return s;
}

int cell_of(const SweepPlan& p, const std::string& id) {
  for (size_t i = 0; i < p.cells.size(); ++i)
    if (p.cells[i].id == id) return static_cast<int>(i);
  FAIL("no cell " << id);
  return -1;
}

std::string write_sweep(const std::string& text) { return swingup::test::write_temp("sweep.toml", text); }
std::string entry(const std::string& plant, const std::string& nominal) {
  return "[[case]]\nplant = \"" + src("configs/plants/" + plant + ".toml") + "\"\nnominal = \"" +
         src("configs/nominals/" + nominal + ".json") + "\"\n";
}
const std::string kCase = entry("pendubot-ideal", "pendubot-ideal");
}  // namespace

TEST_CASE("Chain sweep: a cell at level 0 flies the nominal plant, as swingup plant does", "[chain][chain_sweep]") {
  const ChainSweepConfig& s = test_sweep();
  const SweepPlan p = sweep_plan(s);
  for (size_t c = 0; c < s.cases.size(); ++c) {
    const std::string plant = s.cases[c].plant.name;
    INFO(plant);
    const auto& d = std::get<ChainDesign<ChainModel<2>>>(s.cases[c].design);
    ChainFlightOptions fo = s.flight;
    fo.steps = d.nominal.steps;
    const ChainFlightResult ref = fly_chain_nominal(d.model, d.joint, s.cases[c].plant.chain_case, d.nominal.samples, d.tvlqr, fo);
    REQUIRE(ref.success);
    for (int t = 0; t < 3; ++t) {
      const nlohmann::json row = p.run(cell_of(p, "tvlqr/" + plant + "/mass/0/none"), t, 7);
      CHECK(row["success"].get<bool>());
      CHECK(row["sampled"].empty());  // nothing drawn at level 0
      CHECK(row["metrics"]["final_error_l1"].get<double>() == Approx(ref.final_error_l1).epsilon(1e-12));
      CHECK(row["metrics"]["max_applied_torque"].get<double>() == Approx(ref.max_torque).epsilon(1e-12));
    }
  }
}

// Open loop, the plant's instability grows the nominal's 1e-10 sample defects (the acrobot's
// by about 1e7 over its 4 s); the TVLQR holds the flight on the nominal.
TEST_CASE("Chain sweep: on the nominal plant the TVLQR holds the nominal, its torques alone drift", "[chain][chain_sweep]") {
  const ChainSweepConfig& s = test_sweep();
  for (size_t c = 0; c < s.cases.size(); ++c) {
    const auto& d = std::get<ChainDesign<ChainModel<2>>>(s.cases[c].design);
    const int n = d.nominal.samples.samples();
    auto drift = [&](const ChainExample& ex, int upto) {
      REQUIRE(ex.trace.size() > static_cast<size_t>(n));
      double worst = 0;
      for (int k = 0; k <= upto; ++k)
        for (int j = 0; j < 4; ++j) worst = std::max(worst, std::abs(ex.trace[k].x[j] - d.nominal.samples.x[k](j)));
      return worst;
    };
    const ChainExample ff = chain_example(s, c, "feedforward"), tv = chain_example(s, c, "tvlqr");
    INFO(ff.plant << ": feedforward drift " << drift(ff, n) << " (first 10 samples " << drift(ff, 10) << "), TVLQR "
                  << drift(tv, n));
    CHECK(drift(ff, 10) < 1e-9);  // one sample of the same RK4 under the same held torque
    CHECK(drift(tv, n) < 1e-6);
    CHECK(drift(tv, n) < drift(ff, n));
    CHECK(ff.result.success);
    CHECK(tv.result.success);
  }
}

TEST_CASE("Chain sweep: each group draws within its spread and touches only its own parameters", "[chain][chain_sweep]") {
  const ChainSweepConfig& s = test_sweep();
  const SweepPlan p = sweep_plan(s);
  const auto& d = std::get<ChainDesign<ChainModel<2>>>(s.cases[1].design);  // pendubot
  const ChainParams<2>& q = d.model.params;
  std::set<double> masses;
  for (int t = 0; t < 6; ++t) {
    const nlohmann::json mass = p.run(cell_of(p, "tvlqr/pendubot-ideal/mass/10/none"), t, 3)["sampled"];
    REQUIRE(mass.size() == 2);  // mass1, mass2 and nothing else
    for (int i = 0; i < 2; ++i) {
      const double m = mass["mass" + std::to_string(i + 1)].get<double>();
      CHECK(std::abs(m / q.m(i) - 1) <= 0.1 + 1e-12);  // spread 1.0 at level 10 %: +-10 %
      masses.insert(m);
    }
    const nlohmann::json delay = p.run(cell_of(p, "tvlqr/pendubot-ideal/delay/10/none"), t, 3)["sampled"];
    REQUIRE(delay.size() == 1);
    const double hz = d.nominal.samples.samples() / d.nominal.samples.T;
    CHECK(delay["delay"].get<double>() * hz == Approx(std::round(delay["delay"].get<double>() * hz)));  // whole samples
    CHECK(delay["delay"].get<double>() <= 0.02 + 0.5 / hz);
    const nlohmann::json q0 = p.run(cell_of(p, "tvlqr/pendubot-ideal/initial_error/10/none"), t, 3)["sampled"];
    REQUIRE(q0.size() == 2);
    CHECK(std::abs(q0["q0_offset1"].get<double>()) <= 0.05);
  }
  CHECK(masses.size() == 12);  // every draw its own
  // Another seed, other draws; the same seed, the same row.
  const int cell = cell_of(p, "tvlqr/pendubot-ideal/mass/10/none");
  CHECK(p.run(cell, 0, 3).dump() == p.run(cell, 0, 3).dump());
  CHECK(p.run(cell, 0, 3)["sampled"] != p.run(cell, 0, 4)["sampled"]);
}

TEST_CASE("Chain sweep: the torque limit holds in the plant under torque noise and a lowered limit", "[chain][chain_sweep]") {
  const ChainSweepConfig& s = test_sweep();
  const SweepPlan p = sweep_plan(s);
  for (const char* group : {"torque_noise", "torque_limit"})
    for (const char* plant : {"acrobot-ideal", "pendubot-ideal"})
      for (int t = 0; t < 6; ++t) {
        const nlohmann::json row = p.run(cell_of(p, std::string("tvlqr/") + plant + "/" + group + "/10/none"), t, 5);
        const double limit = row["sampled"].contains("torque_limit") ? row["sampled"]["torque_limit"].get<double>() : 6.0;
        INFO(row.dump());
        CHECK(row["metrics"]["max_applied_torque"].get<double>() <= limit + 1e-12);
        CHECK(row["metrics"]["saturated_fraction"].get<double>() >= 0);
      }
}

TEST_CASE("Chain sweep: rows do not depend on the thread count or the order trials run in", "[chain][chain_sweep]") {
  const SweepPlan p = sweep_plan(test_sweep());
  std::vector<std::pair<int, int>> pending;
  for (int c = 0; c < static_cast<int>(p.cells.size()); c += 7)
    for (int t = 0; t < p.trials; ++t) pending.emplace_back(c, t);
  auto run = [&](int threads, bool reversed) {
    std::vector<std::pair<int, int>> order = pending;
    if (reversed) std::reverse(order.begin(), order.end());
    std::map<std::pair<int, int>, std::string> rows;
    std::mutex mu;
    run_trials_locally(p, order, 11, threads, [&](int c, int t, nlohmann::json row) {
      std::lock_guard<std::mutex> lock(mu);
      rows[{c, t}] = row.dump();
    });
    return rows;
  };
  const auto one = run(1, false);
  CHECK(one.size() == pending.size());
  CHECK(one == run(2, true));
}

TEST_CASE("Chain sweep: inconsistent sweeps are refused naming file, key and range", "[chain][chain_sweep]") {
  const std::string head = "[sweep]\ntrials = 2\nlevels = [0, 10]\n";
  struct Bad {
    const char* why;
    std::string text, key;
  };
  const std::vector<Bad> bad = {
      {"com beyond link 1 (r1 = L1)", head + kCase + "[perturbations]\ncom = 0.5\n", "perturbations.com"},
      {"a delay longer than the flight holds", head + kCase + "[perturbations]\ndelay = 1.0\n", "perturbations.delay"},
      {"an unknown group", head + kCase + "[perturbations]\ncoulomb_width = 0.1\n", "perturbations.coulomb_width"},
      {"a relative spread that can zero a mass", head + kCase + "[perturbations]\nmass = 10\n", "perturbations.mass"},
      {"an unknown pipeline", "[sweep]\ntrials = 2\nlevels = [0]\npipelines = [\"nftsmc\"]\n" + kCase, "sweep.pipelines"},
      {"no nominal", head + "[[case]]\nplant = \"" + src("configs/plants/pendubot-ideal.toml") + "\"\n", "case[0].nominal"},
      {"the nominal of another plant", head + entry("acrobot-ideal", "pendubot-ideal"), "plant"},
      {"the same plant twice", head + kCase + kCase, "case[1].plant"},
      {"too many trials", "[sweep]\ntrials = 400000\nlevels = [0, 10]\n" + kCase, "sweep.trials"},
  };
  for (const Bad& b : bad) {
    INFO(b.why);
    const std::string path = write_sweep(b.text);
    try {
      load_chain_sweep_config(path);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find(b.key) != std::string::npos);
    }
    swingup::test::remove_temp(path);
  }
  // The APP's sweep reader says what a chain sweep is, rather than a missing key.
  try {
    load_sweep_config(src("tests/data/chain_sweep.toml"), false);
    FAIL("accepted");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("chain sweep") != std::string::npos);
  }
}

TEST_CASE("Chain sweep: joint mode records the flown centre of mass; no balance still reports the hand-over", "[chain][chain_sweep]") {
  // The acrobot's link 2 has its centre of mass inside the link (r2 < L2): com can move.
  const std::string text = "[sweep]\ntrials = 4\nlevels = [10]\nbalance = 0\n" + entry("acrobot-ideal", "acrobot-ideal") +
                           "[perturbations]\nlength = 1.0\n";
  const std::string path = write_sweep(text);
  const ChainSweepConfig s = load_chain_sweep_config(path);
  const SweepPlan p = sweep_plan(s);
  REQUIRE(p.cells.size() == 1);  // joint mode: one cell
  for (int t = 0; t < 4; ++t) {
    const nlohmann::json row = p.run(0, t, 9);
    INFO(row.dump());
    CHECK(row["metrics"]["state_error_at_switch_l1"].is_number());  // the nominal's end is the flight's end
    CHECK(row["metrics"]["final_error_l1"].get<double>() == Approx(row["metrics"]["state_error_at_switch_l1"].get<double>()));
    CHECK(!row["sampled"].contains("com1"));
  }
  swingup::test::remove_temp(path);
  // The table's com row records r as flown: the nominal's, stretched with its link, times its own factor.
  ChainTrialDraw draw;
  draw.nominal.com[1] = 0.25, draw.nominal.length[1] = 0.3;
  const auto row = [](const char* name) {
    for (const ChainGroup& g : chain_groups())
      if (std::string(g.name) == name) return g;
    FAIL(name);
    return chain_groups().front();
  };
  row("length").apply(draw, 1, 1.1);
  row("com").apply(draw, 1, 0.9);
  CHECK(draw.sampled["com2"].get<double>() == Approx(0.25 * 1.1 * 0.9).epsilon(1e-15));
  CHECK(draw.sampled["length2"].get<double>() == Approx(0.3 * 1.1).epsilon(1e-15));
  CHECK(draw.variation.com[1] == 0.9);
}

// The chain's region of attraction (montecarlo/roa.hpp) on the same machinery as the APP's.
TEST_CASE("Chain region of attraction: mirror-symmetric, non-empty ideally, empty against Coulomb friction", "[chain][roa]") {
  RoaOptions o;
  o.samples = 40;
  o.radii = {0.02, 0.1};
  o.threads = 2;
  const ChainPlantConfig ideal = load_chain_config(src("configs/plants/pendubot-ideal.toml"));
  const nlohmann::json r = region_of_attraction(ideal, ChainLqrWeights{}, ChainBalanceOptions{}, o);
  REQUIRE(r["per_direction"].size() == 4);  // q1, q2, dq1, dq2
  for (const auto& d : r["per_direction"]) {
    INFO(d.dump());
    // The plant is its own mirror image about the upright: +e and -e recover alike, to the
    // bisection's resolution (4 / 2^12).
    CHECK(std::abs(d["positive"].get<double>() - d["negative"].get<double>()) <= 4.0 / 4096 + 1e-12);
    CHECK(d["positive"].get<double>() > 0.05);
  }
  CHECK(r["radii"][0]["recovered"].get<long>() == 40);
  // Model 1.0 (Coulomb friction 0.16 / 0.12 N m, left out of the LQR's design): the LQR
  // never settles within 0.1 rad and 1 rad/s (docs/plants.md, 'Measured').
  const nlohmann::json f = region_of_attraction(load_chain_config(src("configs/plants/pendubot.toml")), ChainLqrWeights{},
                                                ChainBalanceOptions{}, o);
  INFO(f.dump());
  CHECK(f["radii"][0]["recovered"].get<long>() < 40);
}

TEST_CASE("Chain sweep: a torque step on a passive joint acts from its onset, and its scenario is swept", "[chain][chain_sweep]") {
  const ChainSweepConfig& s = test_sweep();
  const auto& d = std::get<ChainDesign<ChainModel<2>>>(s.cases[0].design);  // the acrobot: joint 1 passive
  ChainFlightOptions fo = s.flight;
  fo.steps = d.nominal.steps;
  const ChainTrialInputs<ChainModel<2>> calm = ChainTrialInputs<ChainModel<2>>::nominal(s.cases[0].plant.chain_case, d.nominal.samples);
  ChainTrialInputs<ChainModel<2>> pushed = calm;
  pushed.n_steps = 1;
  pushed.steps[0] = {0, 0.5, 1.0, 1.2};  // 0.5 N m on the passive joint over 0.2 s
  std::vector<ChainTraceRow> a, b;
  fly_chain(d.model, d.joint, d.nominal.samples, d.tvlqr, fo, calm, d.goal, &a);
  fly_chain(d.model, d.joint, d.nominal.samples, d.tvlqr, fo, pushed, d.goal, &b);
  REQUIRE(a.size() == b.size());
  const double h = d.nominal.samples.T / d.nominal.samples.samples();
  bool same_before = true, moved_after = false;
  for (size_t k = 0; k < a.size(); ++k) {
    const bool differs = a[k].x != b[k].x;
    if (a[k].t <= 1.0 + 1e-12) same_before = same_before && !differs;  // the state at the start of the first pushed sample
    if (a[k].t >= 1.0 + h) moved_after = moved_after || differs;
  }
  CHECK(same_before);
  CHECK(moved_after);
  // As a sweep's scenario: its draws are recorded, a step on a joint a plant lacks is refused.
  const std::string text = "[sweep]\ntrials = 3\nlevels = [0]\n" + entry("pendubot-ideal", "pendubot-ideal") +
                           "[[scenario]]\nname = \"push\"\n[[scenario.step]]\njoint = 2\namplitude = [0.2, 0.4]\n"
                           "onset = [1.0, 2.0]\nduration = [0.1, 0.1]\n";
  const std::string path = write_sweep(text);
  const ChainSweepConfig sc = load_chain_sweep_config(path);
  const SweepPlan p = sweep_plan(sc);
  REQUIRE(p.cells.size() == 1);
  CHECK(p.cells[0].id == "tvlqr/pendubot-ideal/all/0/push");
  const nlohmann::json row = p.run(0, 0, 1);
  INFO(row.dump());
  CHECK(row["sampled"]["step1_joint"].get<int>() == 2);
  CHECK(row["sampled"]["step1_amplitude"].get<double>() >= 0.2);
  CHECK(row["sampled"]["step1_amplitude"].get<double>() <= 0.4);
  swingup::test::remove_temp(path);
  const std::string bad = write_sweep("[sweep]\ntrials = 3\nlevels = [0]\n" + entry("pendubot-ideal", "pendubot-ideal") +
                                      "[[scenario]]\nname = \"push\"\n[[scenario.step]]\njoint = 3\namplitude = [0.2, 0.4]\n"
                                      "onset = [1.0, 2.0]\nduration = [0.1, 0.1]\n");
  try {
    load_chain_sweep_config(bad);
    FAIL("accepted a step on joint 3 of a 2-link plant");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("scenario[0].step[0].joint") != std::string::npos);
  }
  swingup::test::remove_temp(bad);
}

TEST_CASE("Chain flight: the actuator's lag delays the torque, saturates at the limit and vanishes as it shrinks", "[chain][chain_sweep]") {
  const ChainSweepConfig& s = test_sweep();
  const auto& d = std::get<ChainDesign<ChainModel<2>>>(s.cases[1].design);  // the pendubot
  ChainFlightOptions fo = s.flight;
  fo.steps = d.nominal.steps;
  const ChainTrialInputs<ChainModel<2>> plain = ChainTrialInputs<ChainModel<2>>::nominal(s.cases[1].plant.chain_case, d.nominal.samples);
  std::vector<ChainTraceRow> ref, lagged, tiny;
  fly_chain(d.model, d.joint, d.nominal.samples, d.tvlqr, fo, plain, d.goal, &ref);
  ChainTrialInputs<ChainModel<2>> slow = plain, fast = plain;
  slow.lag = 0.02;
  fast.lag = 1e-9;
  const ChainFlightResult r = fly_chain(d.model, d.joint, d.nominal.samples, d.tvlqr, fo, slow, d.goal, &lagged);
  fly_chain(d.model, d.joint, d.nominal.samples, d.tvlqr, fo, fast, d.goal, &tiny);
  // The output is the command's first-order response: it differs from the command where
  // the command changes, and never exceeds the limit.
  double gap = 0, worst = 0, drift = 0;
  for (size_t k = 0; k + 1 < lagged.size(); ++k) {
    gap = std::max(gap, std::abs(lagged[k].applied - std::clamp(lagged[k].command, -6.0, 6.0)));
    worst = std::max(worst, std::abs(lagged[k].applied));
  }
  for (size_t k = 0; k < ref.size(); ++k)
    for (int j = 0; j < 4; ++j) drift = std::max(drift, std::abs(tiny[k].x[j] - ref[k].x[j]));
  INFO("lag 20 ms: largest command - output " << gap << " N m; lag 1 ns: worst state difference " << drift);
  CHECK(gap > 0.01);
  CHECK(worst <= 6.0 + 1e-12);
  CHECK(r.max_torque <= 6.0 + 1e-12);
  CHECK(drift < 1e-6);  // a lag of 1 ns is the held command, to the RK4's rounding
}
