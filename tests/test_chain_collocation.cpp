// The chain's swing-up by shooting (optimisation/chain_collocation.hpp) on DFKI's
// acrobot and pendubot (model 1.1, 6 N m): Ipopt converges, the nominal re-integrates
// (ARKODE, Fehlberg 7(8)) to 1e-6 per sample, respects the limit and ends at the goal.
#include <catch2/catch.hpp>

#include <string>

#include <Eigen/Eigenvalues>

#include "swingup/control/chain_tvlqr.hpp"
#include "swingup/numerics/rk4.hpp"
#include "swingup/optimisation/chain_collocation.hpp"
#include "swingup/simulation/chain_flight.hpp"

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
    const ChainCollocationResult<2> r = collocate_chain(c, cfg.chain_case, o);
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
    check_chain_samples(c, name == std::string("acrobot-ideal") ? 1 : 0, o.verify, moved);
    CHECK(moved.max_defect > 1e-7);
    CHECK(moved.worst_sample == 100);
  }
}

TEST_CASE("Chain TVLQR: the goal's discrete LQR is stable and the nominal plant arrives", "[chain][collocation]") {
  const ChainPlantConfig cfg = load_chain_config(src("configs/plants/pendubot-ideal.toml"));
  const ChainModel<2> c = make_chain_model(std::get<ChainParams<2>>(cfg.params));
  ChainCollocationOptions o;
  o.seed = 2;
  const ChainCollocationResult<2> r = collocate_chain(c, cfg.chain_case, o);
  REQUIRE(r.solve.success);
  const ChainTvlqr<2> K = design_chain_tvlqr(c, 0, r.samples, o.steps, ChainLqrWeights{});
  REQUIRE(static_cast<int>(K.K.size()) == r.samples.samples());
  // The sample map at the goal, closed by K_goal: every eigenvalue inside the unit circle.
  const ChainInputModel<2> m{&c, 0};
  const double h = r.samples.T / r.samples.samples();
  Eigen::Matrix4d A;
  for (int j = 0; j < 4; ++j) {  // central differences of the map, independent of the sensitivities
    Eigen::Vector4d xp = r.samples.x.back() + 1e-6 * Eigen::Vector4d::Unit(j), xm = r.samples.x.back() - 1e-6 * Eigen::Vector4d::Unit(j);
    rk4::integrate<4>(m, xp, 0.0, h / o.steps, o.steps);
    rk4::integrate<4>(m, xm, 0.0, h / o.steps, o.steps);
    A.col(j) = (xp - xm) / 2e-6;
  }
  Eigen::Vector4d up = r.samples.x.back(), um = r.samples.x.back();
  rk4::integrate<4>(m, up, 1e-6, h / o.steps, o.steps);
  rk4::integrate<4>(m, um, -1e-6, h / o.steps, o.steps);
  const Eigen::Vector4d B = (up - um) / 2e-6;
  const Eigen::Matrix4d closed = A - B * K.K_goal;
  CHECK(Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues().cwiseAbs().maxCoeff() > 1.0);  // open loop unstable
  CHECK(Eigen::EigenSolver<Eigen::Matrix4d>(closed).eigenvalues().cwiseAbs().maxCoeff() < 1.0);
  // On the nominal plant the flight arrives; with the gains zeroed it does not (the
  // open-loop nominal diverges at the unstable upright), so the test sees the feedback.
  ChainFlightOptions fo;
  fo.spread = 0;
  const ChainFlightResult f = fly_chain_nominal(c, 0, cfg.chain_case, r.samples, K, fo);
  CHECK(f.success);
  CHECK(f.final_angle_error < 1e-6);
  ChainTvlqr<2> none = K;
  for (auto& k : none.K) k.setZero();
  none.K_goal.setZero();
  CHECK_FALSE(fly_chain_nominal(c, 0, cfg.chain_case, r.samples, none, fo).success);
}
