// Sensing on a chain (sensing/, simulation/chain_flight.hpp, docs/plants.md 'Sensing'):
// the estimators generic over the plant follow a chain's true state, the observer's
// Riccati equation holds and its error dynamics are stable, the EKF's forward prediction
// undoes a sensor delay, the actuator's rate limit bounds the torque's slew, and a chain
// sweep's [[sensing]] entries run each case once per entry.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "chain_sweep.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/sensing/estimator.hpp"
#include "test_util.hpp"

using namespace swingup;
using namespace swingup::mc;

namespace {
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

// The plain test sweep's cases: the acrobot (0) and the pendubot (1), no sensing.
const ChainSweepConfig& plain_sweep() {
  static const ChainSweepConfig s = load_chain_sweep_config(src("tests/data/chain_sweep.toml"));
  return s;
}

BasicSensingParams<2> sensing(EstimatorKind k, double counts, int delay = 0) {
  BasicSensingParams<2> p;
  p.estimator = k;
  p.sensor.counts_per_rev.setConstant(counts);
  p.sensor.delay_samples = delay;
  return p;
}

struct Flown {
  ChainFlightResult r;
  std::vector<ChainTraceRow> trace;
};
// Case c's nominal flown on the nominal plant under the TVLQR, with the given sensing.
Flown fly(size_t c, const BasicSensingParams<2>& p, double rate_limit = 0) {
  const ChainSweepCase& cs = plain_sweep().cases.at(c);
  const auto& d = std::get<ChainDesign<ChainModel<2>>>(cs.design);
  const double hz = d.nominal.samples.samples() / d.nominal.samples.T;
  const auto est = design_estimator(p, ChainEstimatorPlant<2>{d.model, d.joint}, d.goal, hz, cs.plant.chain_case.torque_limit);
  ChainTrialInputs<ChainModel<2>> in = ChainTrialInputs<ChainModel<2>>::nominal(cs.plant.chain_case, d.nominal.samples);
  in.sensing = &est;
  in.rate_limit = rate_limit;
  ChainFlightOptions fo = plain_sweep().flight;
  fo.steps = d.nominal.steps;
  Flown f;
  f.r = fly_chain(d.model, d.joint, d.nominal.samples, d.tvlqr, fo, in, d.goal, &f.trace);
  return f;
}
double worst_velocity_error(const ChainFlightResult& r) { return std::max(r.estimation_error_max[2], r.estimation_error_max[3]); }
}  // namespace

TEST_CASE("Chain sensing: ideal sensors leave the flight as it was; the EKF on the nominal model pins the velocities", "[chain][sensing]") {
  for (size_t c : {0, 1}) {
    INFO("case " << plain_sweep().cases[c].name);
    const Flown truth = fly(c, sensing(EstimatorKind::None, 0));  // inactive: the state itself
    REQUIRE(truth.r.success);
    CHECK_FALSE(truth.r.sensed);
    // Ideal encoders and the EKF: exact angles (R's 1e-12 floor, a standard deviation of
    // 1e-6 rad) and the exact model, so the velocity is observed to about that over a
    // sample (1e-6 rad / 2 ms = 5e-4 rad/s), and the flight is the true-state one.
    const Flown ekf = fly(c, sensing(EstimatorKind::Ekf, 0));
    REQUIRE(ekf.r.sensed);
    CHECK(ekf.r.success);
    CHECK(ekf.r.estimation_error_max[0] < 1e-5);
    CHECK(worst_velocity_error(ekf.r) < 1e-3);
    double drift = 0;
    for (size_t k = 0; k < truth.trace.size(); ++k)
      for (int j = 0; j < 2; ++j) drift = std::max(drift, std::abs(ekf.trace[k].x[j] - truth.trace[k].x[j]));
    INFO("EKF: velocity error " << worst_velocity_error(ekf.r) << " rad/s, largest angle drift " << drift << " rad");
    CHECK(drift < 1e-5);
    // Estimator none with a 1024-count encoder: the angles are the quantised ones, no worse
    // than half a count, and the velocities pass through untouched.
    const Flown coarse = fly(c, sensing(EstimatorKind::None, 1024));
    REQUIRE(coarse.r.sensed);
    CHECK(coarse.r.estimation_error_max[0] <= 0.5 * 2 * M_PI / 1024 * (1 + 1e-9));
    CHECK(coarse.r.estimation_error_max[1] <= 0.5 * 2 * M_PI / 1024 * (1 + 1e-9));
    CHECK(worst_velocity_error(coarse.r) == 0.0);
  }
}

TEST_CASE("Chain sensing: the EKF's prediction over a sensor delay removes most of the delay's error", "[chain][sensing]") {
  // Estimator none reads the delayed velocities as they were two samples ago: its error is
  // about two samples of the swing's acceleration. The EKF predicts those samples forward
  // with the commands it held.
  const Flown raw = fly(1, sensing(EstimatorKind::None, 4096, 2));
  const Flown ekf = fly(1, sensing(EstimatorKind::Ekf, 4096, 2));
  INFO("velocity error with the delay: raw " << worst_velocity_error(raw.r) << ", EKF " << worst_velocity_error(ekf.r) << " rad/s");
  CHECK(worst_velocity_error(raw.r) > 0.5);
  CHECK(worst_velocity_error(ekf.r) < 0.3 * worst_velocity_error(raw.r));
  CHECK(ekf.r.success);
}

TEMPLATE_TEST_CASE_SIG("Chain sensing: the observer's Riccati equation holds and its error dynamics are stable", "[chain][sensing]",
                       ((int N), N), 2, 3) {
  ChainParams<N> p;
  for (int i = 0; i < N; ++i) p.m(i) = 0.5, p.L(i) = 0.3, p.r(i) = 0.15, p.I(i) = 0.01;
  p.g = 9.81, p.zero = AngleZero::Hanging, p.actuated.fill(false), p.actuated[0] = true;
  const ChainModel<N> model = make_chain_model(p);
  Eigen::Matrix<double, 2 * N, 1> goal = Eigen::Matrix<double, 2 * N, 1>::Zero();
  goal(0) = M_PI;  // q = 0 hangs: the first link up, the others straight on (relative angles)
  BasicSensingParams<N> s;
  s.estimator = EstimatorKind::Observer;
  s.sensor.counts_per_rev.setConstant(4096);
  const auto d = design_estimator(s, ChainEstimatorPlant<N>{model, 0}, goal, 500.0, 6.0);
  CHECK(dare_relative_residual<N>(d.Ad, s.balance_process_covariance, d.R, d.P_prior) < 1e-9);
  // The upright is unstable (Ad has an eigenvalue outside the unit circle); the filter's
  // error map (I - L H) Ad is a contraction.
  Eigen::Matrix<double, 2 * N, 2 * N> IKH = Eigen::Matrix<double, 2 * N, 2 * N>::Identity();
  IKH.template leftCols<N>() -= d.L;
  CHECK(d.Ad.eigenvalues().cwiseAbs().maxCoeff() > 1.0);
  CHECK((IKH * d.Ad).eigenvalues().cwiseAbs().maxCoeff() < 1.0);
}

TEST_CASE("Chain actuator: the rate limit bounds the torque's slew, and a limit far above it changes nothing", "[chain][sensing]") {
  const Flown ref = fly(1, sensing(EstimatorKind::None, 0));
  const Flown slow = fly(1, sensing(EstimatorKind::None, 0), 10.0);  // [N m/s]
  const Flown loose = fly(1, sensing(EstimatorKind::None, 0), 1e9);
  const double h = ref.trace[1].t - ref.trace[0].t;
  double slew = 0, command_slew = 0, drift = 0;
  for (size_t k = 1; k + 1 < slow.trace.size(); ++k) {
    slew = std::max(slew, std::abs(slow.trace[k].applied - slow.trace[k - 1].applied) / h);
    command_slew = std::max(command_slew, std::abs(ref.trace[k].applied - ref.trace[k - 1].applied) / h);
  }
  for (size_t k = 0; k < ref.trace.size(); ++k)
    for (int j = 0; j < 4; ++j) drift = std::max(drift, std::abs(loose.trace[k].x[j] - ref.trace[k].x[j]));
  INFO("slew: held command " << command_slew << " N m/s, rate-limited " << slew << " N m/s; loose limit's drift " << drift);
  CHECK(command_slew > 10.0);  // the limit binds
  CHECK(slew <= 10.0 * (1 + 1e-9));
  CHECK(drift < 1e-9);
}

TEST_CASE("Chain sweep: [[sensing]] entries run each case once per entry, and bad entries are refused", "[chain][sensing]") {
  const ChainSweepConfig s = load_chain_sweep_config(src("tests/data/chain_sensing.toml"));
  REQUIRE(s.cases.size() == 4);
  CHECK(s.rate_limit == 1000.0);
  CHECK(s.cases[0].name == "acrobot-ideal@ideal");
  CHECK(s.cases[1].name == "acrobot-ideal@ekf");
  CHECK(s.cases[3].name == "pendubot-ideal@ekf");
  CHECK_FALSE(std::get<ChainDesign<ChainModel<2>>>(s.cases[0].design).estimator.p.active());
  CHECK(std::get<ChainDesign<ChainModel<2>>>(s.cases[1].design).estimator.p.estimator == EstimatorKind::Ekf);
  const std::string head = "[sweep]\ntrials = 1\nlevels = [0]\n[[case]]\nplant = \"" + src("configs/plants/pendubot-ideal.toml") +
                           "\"\nnominal = \"" + src("configs/nominals/pendubot-ideal.json") + "\"\n";
  const auto refused = [&](const std::string& entry, const std::string& key) {
    const std::string f = swingup::test::write_temp("sensing.toml", head + entry);
    INFO(entry);
    try {
      load_chain_sweep_config(f);
      FAIL("accepted");
    } catch (const ConfigError& e) {
      CHECK(std::string(e.what()).find(key) != std::string::npos);
      CHECK(std::string(e.what()).find(f) != std::string::npos);
    }
    swingup::test::remove_temp(f);
  };
  refused("[[sensing]]\nname = \"a\"\ncounts_per_rev = [4096, 4096, 4096]\n", "sensing[0].counts_per_rev");  // two joints
  refused("[[sensing]]\nname = \"a\"\ncounts_per_rev = [8, 4096]\n", "counts_per_rev[0]");
  refused("[[sensing]]\nname = \"a\"\ndelay = 17\n", "sensing[0].delay");
  refused("[[sensing]]\nname = \"a@b\"\n", "sensing[0].name");
  refused("[[sensing]]\nname = \"a\"\n[[sensing]]\nname = \"a\"\n", "sensing[1].name");
  refused("[[sensing]]\nname = \"a\"\ncutoff_hz = 1e6\n", "sensing[0].cutoff_hz");
  refused("[actuator]\nrate_limit = -1\n", "actuator.rate_limit");
}

TEST_CASE("Chain sensing: the observer filters within a turn of the goal and answers on the measurement's turn", "[chain][sensing]") {
  ChainParams<2> p;
  p.m << 0.5, 0.6;
  p.L << 0.2, 0.3;
  p.r << 0.2, 0.25;
  p.I << 0.03, 0.05;
  p.zero = AngleZero::Hanging, p.actuated = {false, true};
  const ChainModel<2> model = make_chain_model(p);
  const Eigen::Vector4d goal(M_PI, 0, 0, 0);
  BasicSensingParams<2> s;
  s.estimator = EstimatorKind::Observer;
  s.sensor.counts_per_rev.setConstant(4096);
  const auto d = design_estimator(s, ChainEstimatorPlant<2>{model, 1}, goal, 500.0, 6.0);
  // The same small motion about the goal, read once as it is and once a whole turn (and
  // two turns back on the second joint) away: a chain's goal LQR wraps, so both are the
  // goal; the estimates agree up to those turns, to rounding.
  BasicEstimator<ChainEstimatorPlant<2>> a(&d), b(&d);
  const Eigen::Vector2d turns(2 * M_PI, -4 * M_PI);
  double worst = 0, velocity = 0;
  for (long k = 0; k < 400; ++k) {
    const Eigen::Vector2d y(M_PI + 0.01 * std::sin(0.02 * k), 0.005 * std::cos(0.03 * k));
    const int phase = k < 5 ? 0 : 1;  // differences first, then the observer, as after a hand-over
    const Eigen::Vector4d ea = a.update(k, y, 0.1, phase), eb = b.update(k, y + turns, 0.1, phase);
    worst = std::max(worst, (eb.head<2>() - ea.head<2>() - turns).cwiseAbs().maxCoeff());
    velocity = std::max(velocity, (eb.tail<2>() - ea.tail<2>()).cwiseAbs().maxCoeff());
    REQUIRE(ea.allFinite());
  }
  INFO("angles off the turns by " << worst << " rad, velocities by " << velocity << " rad/s");
  CHECK(worst < 1e-9);
  CHECK(velocity < 1e-6);
}
