// Monte Carlo building blocks: the interval, percentiles, the counter-based draws.
#include <catch2/catch.hpp>

#include "statistics.hpp"
#include "sweep_config.hpp"
#include "roa.hpp"
#include "trial.hpp"

using namespace swingup;
using namespace swingup::mc;

TEST_CASE("Wilson 95 % interval against known values", "[montecarlo]") {
  // Reference values: Wilson (1927) score interval, z = 1.959964.
  auto ci = wilson95(0, 10);
  CHECK(ci.first == Approx(0.0).margin(1e-12));
  CHECK(ci.second == Approx(0.277533).epsilon(1e-5));
  ci = wilson95(5, 10);
  CHECK(ci.first == Approx(0.236593).epsilon(1e-5));
  CHECK(ci.second == Approx(0.763407).epsilon(1e-5));
  ci = wilson95(10, 10);
  CHECK(ci.first == Approx(0.722467).epsilon(1e-5));
  CHECK(ci.second == Approx(1.0));
  // Symmetry: the interval of n - k failures mirrors that of k successes.
  const auto a = wilson95(3, 17), b = wilson95(14, 17);
  CHECK(a.first == Approx(1.0 - b.second));
  CHECK(a.second == Approx(1.0 - b.first));
}

TEST_CASE("Percentiles interpolate and skip non-finite values", "[montecarlo]") {
  CHECK(percentile({1, 2, 3, 4, 5}, 50) == 3.0);
  CHECK(percentile({1, 2, 3, 4}, 50) == 2.5);
  CHECK(percentile({10, NAN, 0, INFINITY}, 100) == 10.0);
  CHECK(std::isnan(percentile({NAN}, 50)));
}

TEST_CASE("Trial draws depend on (seed, cell id, trial) only", "[montecarlo]") {
  const SweepConfig s = load_sweep_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/smoke.toml");
  const std::vector<Cell> cells = enumerate_cells(s);
  const Cell& c = cells[2];  // a 5 % cell
  REQUIRE(s.levels[c.level_index] == 5.0);
  const TrialDraw a = draw_trial(s, c, 3, 7), b = draw_trial(s, c, 3, 7);
  CHECK(a.sampled == b.sampled);
  CHECK(a.plant.m == b.plant.m);
  CHECK(draw_trial(s, c, 4, 7).sampled != a.sampled);
  CHECK(draw_trial(s, c, 3, 8).sampled != a.sampled);
  // The same id at another grid position draws the same values.
  Cell moved = c;
  moved.index = 99;
  CHECK(draw_trial(s, moved, 3, 7).sampled == a.sampled);
  // Within the spread: masses within +-5 % of nominal, friction in [0, 0.2 x 5 %].
  for (int t = 0; t < 50; ++t) {
    const TrialDraw d = draw_trial(s, c, t, 1);
    for (int i = 0; i < 3; ++i) {
      CHECK(std::abs(d.plant.m(i) / s.cases[0].problem.plant.m(i) - 1.0) <= 0.05);
      CHECK(d.imperfections.viscous(i) >= 0.0);
      CHECK(d.imperfections.viscous(i) <= 0.01);
    }
    CHECK(d.imperfections.q_noise == Approx(0.0005));
  }
  // Level 0 draws nothing.
  CHECK(draw_trial(s, cells[0], 0, 1).plant.m == s.cases[0].problem.plant.m);
}

TEST_CASE("The LQR's region of attraction is mirror-symmetric and shrinks with the offset", "[montecarlo][roa]") {
  // The upright dynamics are odd under x -> -x (the mirror image of a motion is a
  // motion), and so is the linear controller: a recovered offset e means -e is too.
  const Config cfg = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  RoaOptions o;
  o.radii = {0.05, 0.4, 1.5};
  o.samples = 30;
  o.bisections = 8;
  o.threads = 2;
  const nlohmann::json r = region_of_attraction(cfg, o);
  for (const auto& d : r["per_direction"]) {
    CHECK(d["positive"].get<double>() == Approx(d["negative"].get<double>()).margin(o.max_offset / 256));
    CHECK(d["positive"].get<double>() > 0.0);
    CHECK(d["positive"].get<double>() < o.max_offset);
  }
  const auto& rr = r["radii"];
  CHECK(rr[0]["recovered"].get<long>() == 30);  // the notes: every offset of size 0.1 recovered
  CHECK(rr[1]["recovered"].get<long>() > rr[2]["recovered"].get<long>());
  CHECK(rr[2]["recovered"].get<long>() < 30);
}
