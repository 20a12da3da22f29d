// Robust chain nominals (control/chain_robust_nominal.hpp, docs/plants.md 'Robust
// nominals'): the flights that judge them reproduce the nominal on the nominal plant, the
// ensemble solve lowers its members' deviations as its objective says, the result is
// verified and never flies the held-out chains worse than its start, and bad options are
// refused naming the field.
#include <catch2/catch.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "swingup/control/chain_robust_nominal.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/model/chain_config.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

struct Solved {
  ChainPlantConfig cfg;
  ChainModel<2> model;
  ChainCollocationOptions o;
  ChainCollocationResult<2> plain;
};
// The pendubot's plain nominal on one 100 Hz grid (a fifth of the samples: the test's budget).
const Solved& pendubot() {
  static const Solved s = [] {
    Solved x{load_chain_config(src("configs/plants/pendubot-ideal.toml")), {}, {}, {}};
    x.model = make_chain_model(std::get<ChainParams<2>>(x.cfg.params));
    x.o.rate_hz = 100, x.o.coarse = 1, x.o.steps = 8, x.o.free_steps = 2, x.o.seed = 1;
    x.plain = collocate_chain(x.model, x.cfg.chain_case, x.o);
    return x;
  }();
  return s;
}
}  // namespace

TEST_CASE("Chain robust nominal: the judging flight is the nominal on the nominal plant", "[chain][robust]") {
  const Solved& s = pendubot();
  REQUIRE(s.plain.solve.success);
  REQUIRE(s.plain.max_defect <= 1e-6);
  const ChainTvlqr<2> K = design_chain_tvlqr(s.model, 0, s.plain.samples, s.o.steps, ChainLqrWeights{});
  // The same RK4 map as the transcription's: the flight ends where the samples do.
  const std::vector<double> e = chain_flight_errors(std::vector<ChainModel<2>>{s.model}, 0, s.plain.samples, K.K, s.o.steps, 6.0);
  CHECK(e[0] < 1e-8);
}

TEST_CASE("Chain robust nominal: the ensemble lowers its members' deviations, and the result is verified", "[chain][robust]") {
  const Solved& s = pendubot();
  REQUIRE(s.plain.solve.success);
  ChainRobustOptions ro;
  ro.members = 3, ro.validation = 30, ro.rounds = 1;
  const ChainRobustResult<2> r = robust_chain_nominal(s.model, s.cfg.chain_case, s.plain.samples, s.o, ro);
  REQUIRE(r.rounds.size() == 1);
  INFO(r.rounds[0].solve.status << ": members " << r.rounds[0].member_error_before << " -> " << r.rounds[0].member_error_after
                                << "; held out " << r.start_validation << " -> " << r.rounds[0].validation_median << ", kept "
                                << r.kept_round);
  CHECK(r.rounds[0].solve.success);
  CHECK(r.rounds[0].member_error_after < r.rounds[0].member_error_before);
  CHECK(r.result.max_defect <= 1e-6);
  CHECK(r.result.peak_torque <= 6.0 + 1e-9);
  CHECK((r.result.samples.x.front() - s.plain.samples.x.front()).norm() < 1e-12);
  CHECK((r.result.samples.x.back() - s.plain.samples.x.back()).norm() < 1e-8);
  // Kept: the start unless a round flies the held-out chains better.
  if (r.kept_round == 0) CHECK(r.result.samples.u == s.plain.samples.u);
  else CHECK(r.rounds[0].validation_median < r.start_validation);
}

TEST_CASE("Chain robust nominal: bad options are refused naming the field", "[chain][robust][options]") {
  CHECK_NOTHROW(ChainRobustOptions{}.validate());
  using swingup::test::refused;
  refused<ChainRobustOptions>({}, "members", [](ChainRobustOptions& o) { o.members = 0; });
  refused<ChainRobustOptions>({}, "margin", [](ChainRobustOptions& o) { o.margin = 1.0; });
  refused<ChainRobustOptions>({}, "spread", [](ChainRobustOptions& o) { o.spread = 0.6; });
  refused<ChainRobustOptions>({}, "rounds", [](ChainRobustOptions& o) { o.rounds = 0; });
}
