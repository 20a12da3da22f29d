// Monte Carlo building blocks: the interval, percentiles, the counter-based draws.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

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
  }
  // Level 0 draws nothing.
  CHECK(draw_trial(s, cells[0], 0, 1).plant.m == s.cases[0].problem.plant.m);
}

// Designs are shared by every trial of a (pipeline, case) and never depend on the trial:
// a trial run on a design made just for it gives the same bytes.
TEST_CASE("A trial's row is the same on the shared design as on a design of its own", "[montecarlo]") {
  const SweepConfig s = load_sweep_config(std::string(SWINGUP_SOURCE_DIR) + "/tests/data/tvlqr_sweep.toml");
  const std::vector<Cell> cells = enumerate_cells(s);
  for (const Cell& c : {cells.front(), cells.back()}) {
    const std::string shared_before = run_trial(s, c, 1, 3).dump();
    SweepConfig own = s;  // the same sweep, with this cell's design redone
    const Config& cc = s.cases[c.case_index];
    PipelineSpec spec = cc.pipeline;
    spec.swing_up = s.pipelines[c.pipeline];
    own.designed[static_cast<size_t>(c.pipeline) * s.cases.size() + c.case_index] = design_pipeline(cc, spec, cc.trajectory);
    CHECK(run_trial(own, c, 1, 3).dump() == shared_before);
    CHECK(run_trial(s, c, 1, 3).dump() == shared_before);  // and running it did not change the shared design
  }
}

TEST_CASE("Drawn perturbations have the configured spread", "[montecarlo]") {
  // At level p the relative masses are m_i / m_i,0 - 1 = (p / 100) spread u with u
  // uniform on [-1, 1] (sd (p/100) spread / sqrt 3) or standard normal (sd (p/100)
  // spread); viscous friction is uniform on [0, (p/100) spread]. With N = 4000 draws
  // per link, the sample sd's relative standard error is sqrt((kurtosis - 1) / (4 N)):
  // 0.7 % (uniform) and 1.1 % (normal); the mean's is sd / sqrt N = 1.6 % of sd. The
  // tolerances are 5 standard errors. A uniform sample of 4000 misses the top 1 % of
  // its range with probability 0.99^4000 ~ 4e-18.
  SweepConfig s = load_sweep_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/smoke.toml");
  const std::vector<Cell> cells = enumerate_cells(s);
  const Cell& c = cells[2];
  REQUIRE(s.levels[c.level_index] == 5.0);
  const double spread = 0.05 * s.spread.mass, fspread = 0.05 * s.spread.viscous;
  const Vec3 m0 = s.cases[0].problem.plant.m;
  const int N = 4000;
  auto sd_mean = [](const std::vector<double>& v) {
    double mean = 0, ss = 0;
    for (double x : v) mean += x / v.size();
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::make_pair(std::sqrt(ss / (v.size() - 1)), mean);
  };
  for (const Distribution dist : {Distribution::Uniform, Distribution::Normal}) {
    s.distribution = dist;
    const double sd_want = dist == Distribution::Uniform ? spread / std::sqrt(3.0) : spread;
    const double sd_tol = dist == Distribution::Uniform ? 0.035 : 0.055;
    std::vector<double> rel[3], fr;
    for (int t = 0; t < N; ++t) {
      const TrialDraw d = draw_trial(s, c, t, 11);
      for (int i = 0; i < 3; ++i) rel[i].push_back(d.plant.m(i) / m0(i) - 1.0);
      fr.push_back(d.imperfections.viscous(0));
    }
    for (int i = 0; i < 3; ++i) {
      const auto [sd, mean] = sd_mean(rel[i]);
      INFO((dist == Distribution::Uniform ? "uniform" : "normal") << " link " << i + 1 << ": sd " << sd
                                                                   << " (want " << sd_want << "), mean " << mean);
      CHECK(std::abs(sd / sd_want - 1.0) < sd_tol);
      CHECK(std::abs(mean) < 5 * 0.016 * sd_want);
      const auto [lo, hi] = std::minmax_element(rel[i].begin(), rel[i].end());
      if (dist == Distribution::Uniform) {
        CHECK(*hi <= spread * (1 + 1e-12));
        CHECK(*lo >= -spread * (1 + 1e-12));
        CHECK(*hi > 0.99 * spread);
        CHECK(*lo < -0.99 * spread);
      } else {
        CHECK(*hi > 2.5 * spread);  // a normal tail: P(max of 4000 < 2.5 sd) = 0.99379^4000 ~ 2e-11
      }
    }
    // The links draw independently: sample correlations within 5 / sqrt N = 0.08.
    const auto [sd0, m0r] = sd_mean(rel[0]);
    const auto [sd1, m1r] = sd_mean(rel[1]);
    double cov = 0;
    for (int t = 0; t < N; ++t) cov += (rel[0][t] - m0r) * (rel[1][t] - m1r) / (N - 1);
    CHECK(std::abs(cov / (sd0 * sd1)) < 0.08);
    // Friction is uniform on [0, spread]: mean spread / 2, sd spread / sqrt 12.
    const auto [fsd, fmean] = sd_mean(fr);
    CHECK(*std::min_element(fr.begin(), fr.end()) >= 0.0);
    CHECK(*std::max_element(fr.begin(), fr.end()) <= fspread);
    CHECK(std::abs(fmean / (0.5 * fspread) - 1.0) < 5 * 0.016 * (1 / std::sqrt(3.0)));
    CHECK(std::abs(fsd / (fspread / std::sqrt(12.0)) - 1.0) < 0.035);
  }
  // A cell's draws are its own: another cell at the same level draws other values.
  const Cell& other = cells[3];
  REQUIRE(other.id != c.id);
  REQUIRE(s.levels[other.level_index] == 5.0);
  CHECK(draw_trial(s, other, 3, 7).plant.m != draw_trial(s, c, 3, 7).plant.m);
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
  CHECK(rr[0]["recovered"].get<long>() == 30);  // docs/results.md, 'Region of attraction': every offset of size 0.1 recovered
  CHECK(rr[1]["recovered"].get<long>() > rr[2]["recovered"].get<long>());
  CHECK(rr[2]["recovered"].get<long>() < 30);
}
