// The chain's swing-up by shooting (optimisation/chain_collocation.hpp) on DFKI's
// acrobot and pendubot (model 1.1, 6 N m): Ipopt converges, the nominal re-integrates
// (ARKODE, Fehlberg 7(8)) to 1e-6 per sample, respects the limit and ends at the goal.
#include <catch2/catch.hpp>

#include <string>

#include "swingup/optimisation/chain_collocation.hpp"

using namespace swingup;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }
}  // namespace

TEST_CASE("Chain collocation: acrobot and pendubot swing up within 6 N m", "[chain][collocation]") {
  for (const char* name : {"acrobot-ideal", "pendubot-ideal"}) {
    INFO(name);
    const ChainPlantConfig cfg = load_chain_config(src("configs/plants/" + std::string(name) + ".toml"));
    const ChainModel<2> c = make_chain_model(std::get<ChainParams<2>>(cfg.params));
    ChainCollocationOptions o;
    o.seed = 1;  // the seeded guess `swingup collocate --seed 1` starts from
    const ChainCollocationResult<2> r = collocate_chain<2>(c, cfg.chain_case, o);
    INFO(r.solve.status << ", " << r.solve.iterations << " iterations, " << r.seconds << " s, T " << r.samples.T);
    CHECK(r.solve.success);
    CHECK(r.max_defect <= 1e-6);
    CHECK(r.peak_torque <= 6.0 + 1e-9);
    const double n = r.samples.samples();
    CHECK(std::abs(r.samples.T * o.rate_hz - n) < 1e-9);  // whole samples of 2 ms
    CHECK((r.samples.x.back() - Eigen::Vector4d(M_PI, 0, 0, 0)).norm() < 1e-8);
    CHECK((r.samples.x.front() - Eigen::Vector4d::Zero()).norm() < 1e-12);
    // The check can fail: a torque moved on one sample shows as that sample's defect.
    ChainCollocationResult<2> moved = r;
    moved.samples.u[100] += 0.01;
    check_chain_samples<2>(c, name == std::string("acrobot-ideal") ? 1 : 0, o.verify, moved);
    CHECK(moved.max_defect > 1e-7);
    CHECK(moved.worst_sample == 100);
  }
}
