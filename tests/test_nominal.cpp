// Nominal files (io/nominal_file.hpp) and the trajectory built from them
// (trajectory/nominal.hpp): exact round trip, an interpolant consistent with the held
// torque and the plant, and the pipelines flying it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "sweep_config.hpp"
#include "trial.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/io/config.hpp"
#include "swingup/io/nominal_file.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
const std::string kSource = SWINGUP_SOURCE_DIR;
NominalFile shipped(int c) { return read_nominal_file(kSource + "/configs/nominals/case" + std::to_string(c) + ".json"); }
}  // namespace

TEST_CASE("A nominal file round-trips exactly", "[nominal]") {
  const NominalFile a = shipped(2);
  const std::string path = "nominal_roundtrip_test.json";
  write_file_atomically(path, nominal_json(a.meta, a.samples).dump() + "\n");
  const NominalFile b = read_nominal_file(path);
  std::remove(path.c_str());
  REQUIRE(b.samples.samples() == a.samples.samples());
  CHECK(b.samples.T == a.samples.T);
  CHECK(b.samples.u == a.samples.u);
  for (size_t k = 0; k < a.samples.x.size(); ++k) CHECK(b.samples.x[k] == a.samples.x[k]);
  CHECK(b.meta == a.meta);
}

TEST_CASE("The held nominal's interpolant agrees with its samples, its torque and the plant", "[nominal]") {
  const Config cfg = load_config(kSource + "/configs/limited/case2.toml");
  const NominalFile f = shipped(2);
  const PlantCoefficients c = coefficients(cfg.problem.plant);
  const NominalTrajectory n = nominal_from_samples(c, f.samples);
  const double h = n.dt;
  for (const int k : {0, 1, 777, 1500, f.samples.samples() - 1}) {
    const double t = k * h, u = f.samples.u[k];
    CHECK((n.state(t) - f.samples.x[k]).norm() < 1e-12);
    CHECK(n.torque(t + 0.3 * h) == u);
    CHECK(n.mean_torque(t, t + h) == Approx(u).epsilon(1e-9));
    // Straddling two samples: the time-weighted mean of their torques.
    if (k + 1 < f.samples.samples())
      CHECK(n.mean_torque(t + 0.75 * h, t + 1.25 * h) == Approx(0.5 * (u + f.samples.u[k + 1])).epsilon(1e-9));
    // The interpolant's slope at a sample's start is the plant's derivative under its torque.
    CHECK((n.rate(t) - state_derivative(c, f.samples.x[k], u)).norm() < 1e-9 * (1 + n.rate(t).norm()));
    // Inside the sample the slope is the derivative of the state (central differences).
    const double tm = t + 0.5 * h, e = 1e-6 * h;
    const Vec6 fd = (n.state(tm + e) - n.state(tm - e)) / (2 * e);
    CHECK((n.rate(tm) - fd).norm() < 1e-5 * (1 + fd.norm()));
    // ...and close to the plant's own: the cubic through both ends of a 1 ms sample.
    CHECK((n.rate(tm) - state_derivative(c, n.state(tm), u)).norm() < 1e-3 * (1 + fd.norm()));
  }
  // The active-link reference of NFTSMC and SMC is the nominal's q1.
  const SwingUpReference ref = reference_of(cfg, cfg.trajectory);
  REQUIRE(ref.sampled);
  CHECK(ref.ts() == f.samples.T);
  CHECK(ref(1.2345).q == n.state(1.2345)(0));
  CHECK(ref(1.2345).ddq == n.rate(1.2345)(3));
}

TEST_CASE("On the nominal plant at 1 kHz the TVLQR flies the collocation nominal to the target", "[nominal][tvlqr]") {
  // The nominal's torque is held on the control grid, so the feedforward is exact and
  // the feedback sees only the nominal's own defects (<= 1e-6 per sample, re-integrated):
  // measured 3e-8 (L1) at t_s on case 2. 1e-6 is asked; the eq. (6) nominal arrives
  // 0.017 from the target (docs/controllers.md).
  for (int k = 1; k <= 3; ++k) {
    const Config cfg = load_config(kSource + "/configs/limited/case" + std::to_string(k) + ".toml");
    const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg), cfg.problem.x0, swingup::test::traced(cfg.closed_loop));
    INFO("case " << k << ": error at the switch " << r.metrics.state_error_at_switch_l1 << ", max applied "
                 << r.metrics.max_applied_torque);
    CHECK(r.metrics.success);
    CHECK(r.metrics.state_error_at_switch_l1 < 1e-6);
    // The actuator saturates only where the nominal itself sits at the bound (an
    // ensemble nominal may use the whole actuator at its peak; the feedback then pushes
    // past it by its ~1e-8 error, and the plant clips it).
    const double limit = cfg.closed_loop.actuator.torque_limit;
    long at_bound = 0, saturated = 0;
    for (const double u : cfg.nominal->tau) at_bound += std::abs(u) >= limit - 1e-6;
    for (const TraceRow& row : r.trace) saturated += std::abs(row.applied) >= limit;
    INFO("nominal samples at the bound " << at_bound << ", saturated samples " << saturated);
    CHECK(saturated <= at_bound);
    CHECK(r.metrics.max_applied_torque <= limit);
  }
}

TEST_CASE("With the actuator limit, the TVLQR on the collocation nominal succeeds more often than on eq. (6)",
          "[nominal][tvlqr][regression]") {
  // Measured with 100 plants per nominal at +-5 % mass and inertia and the 186 N m limit
  // in the plant: collocation nominal 99/100 (Wilson 95 % [0.946, 0.998]), corrected
  // eq. (6) nominal 0/100 ([0, 0.037]): it needs 396 N m. On these 10 plants the test
  // asks for at least 7 collocation successes (probability below 0.3 % at the interval's
  // lower end) and at least 5 more than eq. (6).
  const mc::SweepConfig s = mc::load_sweep_config(kSource + "/tests/data/limited_sweep.toml");
  int successes[2] = {0, 0};
  for (const mc::Cell& c : mc::enumerate_cells(s)) {
    const int which = s.cases[c.case_index].nominal ? 1 : 0;
    for (int t = 0; t < s.trials; ++t) successes[which] += mc::run_trial(s, c, t, 1)["success"].get<bool>() ? 1 : 0;
  }
  INFO("eq. (6) " << successes[0] << "/10, collocation " << successes[1] << "/10");
  CHECK(successes[1] >= 7);
  CHECK(successes[1] >= successes[0] + 5);
}

TEST_CASE("A robust nominal's feedback round-trips and is the TVLQR's schedule", "[nominal][tvlqr]") {
  // The ensemble transcription makes a nominal robust for one feedback (the gains its
  // members flew); the file carries them and the TVLQR flies exactly those, unless
  // [tvlqr] nominal_feedback = false asks for gains designed on the nominal.
  const Config cfg = load_config(kSource + "/configs/limited/case2.toml");
  NominalFile a = read_nominal_file(kSource + "/configs/nominals/effort/case2.json");
  REQUIRE(a.samples.feedback.empty());  // a minimum-effort nominal: no feedback of its own
  for (int j = 0; j < a.samples.samples(); ++j)
    a.samples.feedback.push_back((Row6() << 10 + 1e-3 * j, -20, 30, 1, -2, 3.5).finished());
  const std::string path = "nominal_feedback_test.json";
  write_file_atomically(path, nominal_json(a.meta, a.samples).dump() + "\n");
  const NominalFile b = read_nominal_file(path);
  REQUIRE(b.samples.feedback.size() == a.samples.feedback.size());
  for (size_t j = 0; j < a.samples.feedback.size(); ++j) CHECK(b.samples.feedback[j] == a.samples.feedback[j]);
  const PlantCoefficients c = coefficients(cfg.problem.plant);
  TvlqrParams p;
  const Tvlqr own = design_tvlqr(cfg.problem.plant, cfg.problem, nominal_from_samples(c, b.samples), p);
  p.nominal_feedback = false;
  const Tvlqr designed = design_tvlqr(cfg.problem.plant, cfg.problem, nominal_from_samples(c, b.samples), p);
  const double h = b.samples.T / b.samples.samples();
  for (const int j : {0, 1, 1234, b.samples.samples() - 1}) {
    CHECK(own.schedule.gain(j * h) == b.samples.feedback[j]);
    CHECK((designed.schedule.gain(j * h) - b.samples.feedback[j]).norm() > 1.0);
  }
  // A feedback table of the wrong length names the file and the field.
  nlohmann::json j = nominal_json(a.meta, a.samples);
  j["feedback"].erase(j["feedback"].size() - 1);
  write_file_atomically(path, j.dump() + "\n");
  CHECK_THROWS_WITH(read_nominal_file(path), Catch::Contains("feedback") && Catch::Contains(path));
  std::remove(path.c_str());
}

TEST_CASE("At +-10 % the TVLQR on the ensemble nominal succeeds at least as often as on the minimum-effort one",
          "[nominal][tvlqr][regression]") {
  // Measured over 400 plants each (scripts/robust-nominal.sh 2, docs/collocation.md):
  // minimum effort 306/400 (Wilson 95 % [0.72, 0.80]), ensemble (10 members) 400/400 [0.99, 1.00]. On these
  // 40 plants per nominal the test asks for no fewer ensemble successes, and for the
  // ensemble's own feedback to matter: the same nominal under gains designed on it
  // afresh ([tvlqr] nominal_feedback = false) is measured, not asserted, in the docs.
  const mc::SweepConfig s = mc::load_sweep_config(kSource + "/tests/data/robust_sweep.toml");
  int successes[2] = {0, 0};
  for (const mc::Cell& c : mc::enumerate_cells(s)) {
    const int which = s.cases[c.case_index].name == "case2-effort" ? 0 : 1;
    for (int t = 0; t < s.trials; ++t) successes[which] += mc::run_trial(s, c, t, 1)["success"].get<bool>() ? 1 : 0;
  }
  INFO("minimum effort " << successes[0] << "/40, ensemble " << successes[1] << "/40");
  CHECK(successes[1] >= successes[0]);
  CHECK(successes[1] >= 30);
}
