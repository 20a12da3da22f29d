// Sensors and estimators (sensing/sensor.hpp, sensing/estimator.hpp, docs/sensing.md):
// the encoder's quantiser, the delay line, each estimator against the true state, the
// EKF's covariance, the observer's Riccati equation, and a sweep's [[sensing]] entries.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "swingup/io/config.hpp"
#include "swingup/sensing/estimator.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "sweep_config.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
std::string src(const std::string& rel) { return std::string(SWINGUP_SOURCE_DIR) + "/" + rel; }

// Case 2's minimum-effort torque-limited nominal (the one the sensing study flies,
// docs/sensing.md) by the TVLQR, with the given sensing. The ensemble nominal of
// configs/limited/ does not reach the upright on the differences even with ideal
// encoders, so the observer's convergence there could not be checked on it.
ClosedLoopResult fly(const SensingParams& s, const std::string& file = "configs/limited/effort/case2.toml") {
  Config cfg = load_config(src(file));
  cfg.sensing = s;
  return simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg), cfg.problem.x0, swingup::test::traced(cfg.closed_loop));
}
SensingParams with(EstimatorKind k, double counts = 0, int delay = 0) {
  SensingParams s;
  s.estimator = k;
  s.sensor.counts_per_rev = Vec3::Constant(counts);
  s.sensor.delay_samples = delay;
  return s;
}
// max over the trace (from index `from`) of |x_seen - x| in state i.
double max_error(const std::vector<TraceRow>& tr, int i, size_t from = 0) {
  double m = 0;
  for (size_t k = from; k < tr.size(); ++k) m = std::max(m, std::abs(tr[k].x_seen(i) - tr[k].x(i)));
  return m;
}
}  // namespace

TEST_CASE("The encoder rounds to the nearest count, and rounding twice changes nothing", "[sensing]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-40.0, 40.0);  // the links wind several turns
  for (const double counts : {16.0, 1000.0, 1024.0, 4096.0, 16384.0}) {
    const double step = kTwoPi / counts;
    for (int i = 0; i < 2000; ++i) {
      const double a = angle(rng), y = quantise(a, counts);
      INFO("counts " << counts << ", angle " << a);
      CHECK(std::abs(y - a) <= 0.5 * step * (1 + 1e-12));            // the nearest count
      CHECK(std::abs(y / step - std::round(y / step)) < 1e-9);        // a whole number of counts
      CHECK(quantise(y, counts) == y);                                // idempotent
    }
    CHECK(quantisation_variance(counts) == Approx(step * step / 12));
  }
  CHECK(quantise(1.2345, 0) == 1.2345);  // 0: an ideal sensor
}

TEST_CASE("The delay line returns the reading of exactly d samples earlier", "[sensing]") {
  for (int d : {0, 1, 2, kMaxSensorDelay}) {
    DelayLine line(d);
    for (long k = 0; k < 100; ++k) {
      const Vec3 y = line.push(k, Vec3::Constant(std::sin(0.1 * k)));
      CHECK(y(0) == std::sin(0.1 * std::max(0L, k - d)));  // before d samples: the first reading
    }
  }
}

TEST_CASE("With ideal encoders every estimator follows the true state of a swing-up", "[sensing]") {
  const ClosedLoopResult truth = fly(with(EstimatorKind::None));
  REQUIRE(truth.metrics.success);
  const std::vector<TraceRow>& tr = truth.trace;
  const double h = tr[1].t - tr[0].t;

  SECTION("ekf: the nominal model and exact angles pin the velocities down") {
    const ClosedLoopResult r = fly(with(EstimatorKind::Ekf));
    CHECK(r.metrics.success);
    // The EKF sees exact angles (R = 1e-12) and propagates the exact model, one RK4 step
    // per sample: after the first samples (P0 = 1e-4) its error is the RK4 step's, far
    // below a millirad per second.
    size_t from = 50;
    for (int i = 0; i < 3; ++i) CHECK(max_error(r.trace, i, from) < 1e-6);
    for (int i = 3; i < 6; ++i) CHECK(max_error(r.trace, i, from) < 1e-3);
  }
  SECTION("differences: the error is the filter's lag and half a sample, times the acceleration") {
    SensingParams s = with(EstimatorKind::Differences);
    const ClosedLoopResult r = fly(s);
    // First-order filter y_k = a y_(k-1) + (1 - a) x_k lags a ramp by a / (1 - a) samples;
    // the backward difference lags by half a sample. For dq that is
    // (a / (1 - a) + 1/2) h |ddq|; the acceleration changes over the lag, hence 1.5 x.
    const double a = std::exp(-kTwoPi * s.cutoff_hz * h);
    for (int j = 0; j < 3; ++j) {
      double ddq_max = 0;
      for (size_t k = 1; k < tr.size(); ++k) ddq_max = std::max(ddq_max, std::abs(r.trace[k].x(3 + j) - r.trace[k - 1].x(3 + j)) / h);
      const double bound = 1.5 * (a / (1 - a) + 0.5) * h * ddq_max;
      INFO("joint " << j + 1 << ": max |ddq| " << ddq_max << ", bound " << bound);
      CHECK(max_error(r.trace, j) == 0.0);  // the angles are the measurement
      CHECK(max_error(r.trace, 3 + j, 1) < bound);
    }
  }
  SECTION("observer: the steady-state filter converges as the arm reaches the upright") {
    const ClosedLoopResult r = fly(with(EstimatorKind::Observer));
    CHECK(r.metrics.success);
    // The swing-up on the differences arrives several radians (L1) off, where the upright's
    // linear model is wrong; the filter's error shrinks with the arm's distance from the
    // upright. Over the last second (the arm within the success tolerance) it is exact.
    size_t from = 0;
    while (from < r.trace.size() && r.trace[from].t < r.trace.back().t - 1.0) ++from;
    for (int i = 0; i < 6; ++i) CHECK(max_error(r.trace, i, from) < 1e-6);
  }
}

TEST_CASE("The EKF's covariance stays symmetric positive definite over a swing-up", "[sensing]") {
  Config cfg = load_config(src("configs/limited/case2.toml"));
  cfg.sensing = with(EstimatorKind::Ekf, 4096, 1);
  const Pipeline p = design_pipeline(cfg);
  const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, p, cfg.problem.x0, swingup::test::traced(cfg.closed_loop));
  // Replay the run's readings through a fresh estimator and inspect P at every sample.
  Estimator e(&p.estimator);
  DelayLine line(1);
  double worst_asym = 0, least_eig = INFINITY;
  for (size_t k = 0; k < r.trace.size(); ++k) {
    const TraceRow& row = r.trace[k];
    const Vec3 q = encoder_reading(cfg.sensing.sensor, row.x.head<3>());
    e.update(static_cast<long>(k), line.push(static_cast<long>(k), q), k ? r.trace[k - 1].tau : 0.0, row.phase);
    const Mat6& P = e.covariance();
    worst_asym = std::max(worst_asym, (P - P.transpose()).cwiseAbs().maxCoeff() / P.cwiseAbs().maxCoeff());
    least_eig = std::min(least_eig, Eigen::SelfAdjointEigenSolver<Mat6>(P).eigenvalues().minCoeff());
  }
  CHECK(worst_asym < 1e-12);
  CHECK(least_eig > 0);
}

TEST_CASE("The EKF uses the swing-up's process covariance before the switch and the balance's after", "[sensing]") {
  // At rest under 4096-count encoders the filter's velocity variance settles where the
  // process noise it adds per sample balances what the angle readings remove: larger
  // with the swing-up's 1e-4 than with the balance's 1e-6, and for the same readings
  // only the phase decides which.
  const Config cfg = load_config(src("configs/limited/case2.toml"));
  const SensingParams sp = with(EstimatorKind::Ekf, 4096);
  const EstimatorDesign d = design_estimator(sp, coefficients(cfg.problem.plant), cfg.problem.x0, 1000.0, 186.0);
  REQUIRE(sp.process_covariance(3, 3) > sp.balance_process_covariance(3, 3));
  auto settled_velocity_variance = [&](int phase) {
    Estimator e(&d);
    const Vec3 q = encoder_reading(sp.sensor, cfg.problem.x0.head<3>());
    for (long k = 0; k < 400; ++k) e.update(k, q, 0.0, phase);
    return e.covariance()(3, 3);
  };
  const double swing = settled_velocity_variance(0), balance = settled_velocity_variance(1);
  INFO("settled var(dq1): swing-up " << swing << ", balance " << balance);
  // A scalar position-velocity filter's steady variance grows as Q^(3/4) with the
  // velocity noise Q: 100 times the noise gives about 30 times the variance.
  CHECK(swing > 10 * balance);
  CHECK(swing < 100 * balance);
}

TEST_CASE("The observer's gain solves the filter's discrete Riccati equation and is stable", "[sensing]") {
  const Config cfg = load_config(src("configs/balance.toml"));
  const Vec6 x_star = (Vec6() << cfg.problem.q_target, Vec3::Zero()).finished();
  const EstimatorDesign d =
      design_estimator(with(EstimatorKind::Observer, 1024), coefficients(cfg.problem.plant), x_star, 1000.0, 186.0);
  CHECK(dare_relative_residual(d.Ad, d.p.balance_process_covariance, d.R, d.P_prior) < 1e-10);
  Eigen::Matrix<double, 6, 6> H0 = Mat6::Identity();  // the error dynamics (I - L H) A
  H0.leftCols<3>() -= d.L;
  const Mat6 E = H0 * d.Ad;
  CHECK(E.eigenvalues().cwiseAbs().maxCoeff() < 1.0);
  CHECK(d.Ad.eigenvalues().cwiseAbs().maxCoeff() > 1.0);  // the upright itself is unstable
}

TEST_CASE("The observer's start: its covariance stays above the steady state and converges to it, then the fixed gain runs",
          "[sensing]") {
  // The filter's Riccati map is monotone in the Loewner order, so from P0 >= P* every
  // P_k >= P* (not P_k+1 <= P_k: the velocities' variance first feeds the angles'), and
  // P_k -> P*; the estimator switches to the fixed gain L once P is within 1e-9 of the
  // steady state's a-posteriori covariance, and stays there.
  const Config cfg = load_config(src("configs/balance.toml"));
  const Vec6 x_star = (Vec6() << cfg.problem.q_target, Vec3::Zero()).finished();
  for (const double v : {0.0, 0.3, 3.0}) {
    SensingParams sp = with(EstimatorKind::Observer, 1024);
    sp.observer_start_dq_std = v;
    const EstimatorDesign d = design_estimator(sp, coefficients(cfg.problem.plant), x_star, 1000.0, 186.0);
    Estimator e(&d);
    const Vec3 y = encoder_reading(sp.sensor, cfg.problem.x0.head<3>());
    e.update(0, y, 0.0, 0);
    e.update(1, y, 0.0, 1);  // the switch: the observer starts
    CHECK(e.covariance()(3, 3) == Approx(d.P_posterior(3, 3) + v * v).epsilon(1e-12));
    double least_excess = INFINITY;
    long converged_at = -1;
    for (long k = 2; k < 3000; ++k) {
      e.update(k, y, 0.0, 1);
      const Mat6& P = e.covariance();
      least_excess =
          std::min(least_excess, Eigen::SelfAdjointEigenSolver<Mat6>(P - d.P_posterior).eigenvalues().minCoeff());
      const double gap = (P - d.P_posterior).cwiseAbs().maxCoeff() / d.P_posterior.cwiseAbs().maxCoeff();
      if (converged_at < 0 && gap <= 1e-9) converged_at = k;
      if (converged_at >= 0) CHECK(gap <= 1e-9);  // the fixed gain keeps P where it is
    }
    INFO("start std " << v << " rad/s: converged at sample " << converged_at << ", least eigenvalue of P_k - P* "
                      << least_excess);
    CHECK(converged_at >= 0);
    CHECK(least_excess > -1e-9 * d.P_posterior.cwiseAbs().maxCoeff());
    if (v == 0) CHECK(converged_at == 2);
  }
}

TEST_CASE("Started with its start's velocity error, the observer loses far fewer arms from a count's edge", "[sensing]") {
  // docs/sensing.md, 'The observer's start': on the nominal plant, at 1024 counts/rev,
  // from 400 starts within 0.01 rad of the canary's, a count that changes in the first
  // samples reads as a velocity of 1-2 rad/s; the steady-state gain trusts it as if
  // converged, the LQR saturates and the arm falls. Started from P* plus the differences'
  // velocity error (0.3 rad/s), the filter corrects it within a few samples.
  Config cfg = load_config(src("configs/balance-damped.toml"));
  auto falls = [&](double start_std) {
    cfg.sensing = with(EstimatorKind::Observer, 1024);
    cfg.sensing.observer_start_dq_std = start_std;
    const Pipeline p = design_pipeline(cfg);
    std::mt19937_64 rng(20261215);
    auto u = [&] { return 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0; };
    int n = 0;
    for (int i = 0; i < 400; ++i) {
      Vec6 x0 = cfg.problem.x0;
      for (int j = 0; j < 3; ++j) x0(j) += 0.01 * u();
      n += simulate_closed_loop(cfg.problem.plant, p, x0, cfg.closed_loop).metrics.residual_q > 0.5;
    }
    return n;
  };
  const int steady = falls(0.0), started = falls(0.3);
  INFO("falls of 400: steady-state gain from the switch " << steady << ", time-varying start " << started);
  CHECK(steady >= 8);
  CHECK(3 * started < steady);
}

TEST_CASE("With a sensor delay the differences lag by exactly the delay; the EKF predicts it away", "[sensing]") {
  const ClosedLoopResult late = fly(with(EstimatorKind::Differences, 0, 2));
  // The delayed run's seen angle at k is its own true angle at k - 2 (ideal encoders).
  for (size_t k = 2; k < late.trace.size(); ++k)
    for (int j = 0; j < 3; ++j) REQUIRE(late.trace[k].x_seen(j) == late.trace[k - 2].x(j));
  const ClosedLoopResult ekf = fly(with(EstimatorKind::Ekf, 0, 2));
  CHECK(ekf.metrics.success);
  // The lagged angles are wrong by ~2 h |dq| (dq up to 40 rad/s: 0.08 rad); the EKF's
  // forward prediction removes that to within its model's one-step error.
  double lag = 0;
  for (size_t k = 2; k < late.trace.size(); ++k) lag = std::max(lag, std::abs(late.trace[k].x(4) - late.trace[k - 2].x(4)));
  CHECK(lag > 1e-2);
  for (int i = 0; i < 3; ++i) CHECK(max_error(ekf.trace, i, 50) < 1e-6);
}

TEST_CASE("A sweep's [[sensing]] entries run each case once per entry", "[sensing][sweep]") {
  const mc::SweepConfig s = mc::load_sweep_config(src("tests/data/sensing-sweep.toml"));
  REQUIRE(s.cases.size() == 3);
  CHECK(s.cases[0].name == "case2-limited@ekf-4096-d1");
  CHECK(s.cases[0].sensing.estimator == EstimatorKind::Ekf);
  CHECK(s.cases[0].sensing.sensor.delay_samples == 1);
  CHECK(s.cases[1].sensing.estimator == EstimatorKind::Differences);
  CHECK(s.cases[2].sensing.estimator == EstimatorKind::Observer);
  CHECK(s.cases[0].closed_loop.success_tolerance_dq == 1.0);
  for (const Pipeline& p : s.designed) CHECK(p.estimator.p.active());
}

TEST_CASE("A switch between two control samples neither reads the sensors nor steps the estimators", "[sensing]") {
  // Case 2's eq. (6) nominal switches at t_s = 2.7151... s, between two 1 ms samples: the
  // controller acts there too, on the last estimate; the estimators keep their 1 ms period
  // (an extra reading would predict a whole period of motion in 0.135 ms).
  Config cfg = load_config(src("configs/case2.toml"));
  cfg.closed_loop.actuator.torque_limit = 0;  // the paper's pipeline flies this nominal unbounded
  cfg.sensing = with(EstimatorKind::Ekf);
  const ClosedLoopResult r = simulate_closed_loop(cfg.problem.plant, design_pipeline(cfg), cfg.problem.x0, swingup::test::traced(cfg.closed_loop));
  REQUIRE(r.metrics.success);
  int off_grid = 0;
  for (size_t k = 50; k < r.trace.size(); ++k) {
    const TraceRow& row = r.trace[k];
    const double n = row.t * cfg.closed_loop.rate_hz;
    if (std::abs(n - std::round(n)) > 1e-6) {
      ++off_grid;
      CHECK(row.x_seen == r.trace[k - 1].x_seen);  // the last estimate, unchanged
      continue;
    }
    // The period holding the switch had two commands where the EKF assumes one (the later):
    // a one-sample model error of order |dtau| |M^-1| dt h, micro-radians here, that then
    // decays. An extra period of prediction would be |dq| h, about 0.03 rad.
    for (int i = 0; i < 3; ++i) CHECK(std::abs(row.x_seen(i) - row.x(i)) < 1e-4);
  }
  CHECK(off_grid >= 1);  // the switch
}

TEST_CASE("On a coarse encoder, LQR weights that damp the velocities narrow the balance's limit cycle", "[sensing]") {
  // docs/sensing.md, 'The balance under a coarse encoder': at 1024 counts/rev the
  // observer's velocities carry the quantisation's noise, and the default weights (1 on
  // each velocity) turn it into a limit cycle near the 0.05 rad bound; 300 on each
  // velocity (and R = 10) damps it towards the true-velocity one. A quantised loop's
  // limit cycle moves with the last bits of any one run, so the claim is checked on the
  // median of 64 starts (offsets of 0.02-0.05 rad, signs varied; 16 were too few: the
  // damped-to-default ratio was 0.61 on one math path and 0.83 on the other).
  auto median_cycle = [](const std::string& file, EstimatorKind k) {
    Config cfg = load_config(src(file));
    cfg.sensing = with(k, 1024);
    const Pipeline p = design_pipeline(cfg);
    std::vector<double> q, dq;
    for (int i = 0; i < 64; ++i) {
      Vec6 x0 = cfg.problem.x0;
      for (int j = 0; j < 3; ++j) x0(j) = (0.02 + 0.0005 * i) * ((i >> j) & 1 ? -1.0 : 1.0);
      const ClosedLoopMetrics m = simulate_closed_loop(cfg.problem.plant, p, x0, cfg.closed_loop).metrics;
      q.push_back(m.residual_q);
      dq.push_back(m.residual_dq);
    }
    std::sort(q.begin(), q.end());
    std::sort(dq.begin(), dq.end());
    return std::pair<double, double>{0.5 * (q[31] + q[32]), 0.5 * (dq[31] + dq[32])};
  };
  const auto plain = median_cycle("configs/balance.toml", EstimatorKind::Observer);
  const auto damped = median_cycle("configs/balance-damped.toml", EstimatorKind::Observer);
  const auto truth = median_cycle("configs/balance-damped.toml", EstimatorKind::None);
  INFO("median limit cycle |q - q*|, |dq|: default " << plain.first << ", " << plain.second << "; damped "
                                                     << damped.first << ", " << damped.second << "; true velocities "
                                                     << truth.first << ", " << truth.second);
  // Both balance: the arm stays near the upright (a fall runs to radians).
  CHECK(plain.first < 0.1);
  CHECK(damped.first < 0.8 * plain.first);
  CHECK(damped.second < 0.8 * plain.second);
  // The estimate's share of the cycle: within a count (6.1 mrad) of the true velocities'.
  CHECK(damped.first < truth.first + kTwoPi / 1024);
}
