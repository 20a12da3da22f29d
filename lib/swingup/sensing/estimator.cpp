#include "swingup/sensing/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "swingup/invalid_option.hpp"
#include "swingup/model/actuator.hpp"
#include "swingup/numerics/riccati.hpp"
#include "swingup/numerics/rk4.hpp"

namespace swingup {

template <int N>
void BasicSensingParams<N>::validate(double rate_hz) const {
  const char* S = "SensingParams";
  for (int j = 0; j < N; ++j) {
    const double c = sensor.counts_per_rev(j);
    require_option(c == 0 || (c >= kMinCountsPerRev && c <= 1e9 && c == std::floor(c)), S, "sensor.counts_per_rev", c,
                   "0 (an ideal angle sensor) or a whole number in [16, 1e9]");
  }
  require_option(sensor.delay_samples >= 0 && sensor.delay_samples <= kMaxSensorDelay, S, "sensor.delay_samples",
                 sensor.delay_samples, "[0, " + std::to_string(kMaxSensorDelay) + "]");
  require_option(!active() || rate_hz > 0, S, "estimator", static_cast<double>(estimator),
                 "none with ideal sensors for a continuous controller (rate_hz = 0)");
  require_option(cutoff_hz > 0 && (rate_hz <= 0 || cutoff_hz <= rate_hz / 2), S, "cutoff_hz", cutoff_hz,
                 rate_hz > 0 ? "(0, " + std::to_string(rate_hz / 2) + "] Hz (half the control rate)" : std::string("> 0 Hz"));
  const auto spd = [&](const auto& m, const char* field) {
    const bool symmetric = (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * m.cwiseAbs().maxCoeff();
    require_option(m.allFinite() && symmetric && m.llt().info() == Eigen::Success && m.diagonal().minCoeff() > 0, S, field,
                   m.diagonal().minCoeff(), "a symmetric positive definite matrix (the value: its smallest diagonal entry)");
  };
  spd(process_covariance, "process_covariance");
  spd(balance_process_covariance, "balance_process_covariance");
  if (!measurement_covariance.isZero()) spd(measurement_covariance, "measurement_covariance");
  for (int i = 0; i < 2 * N; ++i)
    require_option(initial_std(i) > 0 && initial_std(i) <= 1e3, S, "initial_std", initial_std(i), "(0, 1e3]");
  require_option(observer_start_dq_std >= 0 && observer_start_dq_std <= 1e3, S, "observer_start_dq_std",
                 observer_start_dq_std, "[0, 1e3]");
}

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
template <int N>
using Gain = Eigen::Matrix<double, 2 * N, N>;
template <int N>
using StateMat = Eigen::Matrix<double, 2 * N, 2 * N>;
template <int N>
using JointMat = Eigen::Matrix<double, N, N>;

// The discrete map of the target's linearisation over one period h under a held input:
// the RK4 map's exact Jacobian in x and u at the equilibrium, 4 steps (the nonlinear
// flow's Jacobian to O(h^5) per step).
template <class Plant, int N = Plant::kJoints>
void discretise_at(const Plant& plant, const Eigen::Matrix<double, 2 * N, 1>& x_star, double h, StateMat<N>& Ad,
                   Eigen::Matrix<double, 2 * N, 1>& Bd) {
  constexpr int NX = 2 * N;
  Eigen::Matrix<double, NX, NX + 1> S = Eigen::Matrix<double, NX, NX + 1>::Zero();
  S.template leftCols<NX>().setIdentity();
  Eigen::Matrix<double, 1, NX + 1> du = Eigen::Matrix<double, 1, NX + 1>::Zero(), dh = du;
  du(NX) = 1.0;
  Eigen::Matrix<double, NX, 1> x = x_star;
  for (int i = 0; i < 4; ++i) rk4::step_with_sensitivity<NX, NX + 1>(plant.dynamics(), x, 0.0, h / 4, du, dh, S);
  Ad = S.template leftCols<NX>();
  Bd = S.col(NX);
}

// The filter's discrete Riccati equation by its own recursion from P = Q: for (A, H)
// detectable and Q > 0 it converges to the stabilising solution.
template <int N>
StateMat<N> solve_filter_dare(const StateMat<N>& A, const StateMat<N>& Q, const JointMat<N>& R, int& iterations) {
  StateMat<N> P = Q;
  for (iterations = 1; iterations <= 200000; ++iterations) {
    const Gain<N> APH = A * P.template leftCols<N>();
    const JointMat<N> S = P.template topLeftCorner<N, N>() + R;
    StateMat<N> next = A * P * A.transpose() + Q - APH * S.llt().solve(APH.transpose());
    next = 0.5 * (next + next.transpose());
    const double change = (next - P).cwiseAbs().maxCoeff();
    P = next;
    if (!P.allFinite()) throw RiccatiError("the observer's discrete Riccati recursion diverged (non-finite P)");
    if (change <= 1e-14 * P.cwiseAbs().maxCoeff()) return P;
  }
  throw RiccatiError("the observer's discrete Riccati equation did not converge in 200000 iterations");
}
// The Kalman gain for the angles (H = [I 0]) from the a-priori P, and P's Joseph-form
// update to the a-posteriori covariance in place (symmetrised, so it stays SPD).
template <int N>
Gain<N> angle_update(StateMat<N>& P, const JointMat<N>& R) {
  const JointMat<N> S = P.template topLeftCorner<N, N>() + R;
  const Gain<N> K = S.llt().solve(P.template leftCols<N>().transpose()).transpose();
  StateMat<N> IKH = StateMat<N>::Identity();
  IKH.template leftCols<N>() -= K;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose());
  return K;
}
}  // namespace

template <int N>
double dare_relative_residual(const Eigen::Matrix<double, 2 * N, 2 * N>& A, const Eigen::Matrix<double, 2 * N, 2 * N>& Q,
                              const Eigen::Matrix<double, N, N>& R, const Eigen::Matrix<double, 2 * N, 2 * N>& P) {
  const Gain<N> APH = A * P.template leftCols<N>();
  const JointMat<N> S = P.template topLeftCorner<N, N>() + R;
  const StateMat<N> res = A * P * A.transpose() + Q - APH * S.llt().solve(APH.transpose()) - P;
  return res.norm() / P.norm();
}

template <class Plant>
BasicEstimatorDesign<Plant> design_estimator(const BasicSensingParams<Plant::kJoints>& p, const Plant& plant,
                                             const typename BasicEstimatorDesign<Plant>::StateVec& x_star, double rate_hz,
                                             double torque_limit) {
  constexpr int N = Plant::kJoints;
  BasicEstimatorDesign<Plant> d;
  d.p = p;
  d.plant = plant;
  d.x_star = x_star;
  d.torque_limit = torque_limit;
  if (!p.active()) return d;
  p.validate(rate_hz);
  d.h = 1.0 / rate_hz;
  d.alpha = std::exp(-2.0 * 3.14159265358979323846 * p.cutoff_hz * d.h);
  if (p.measurement_covariance.isZero()) {
    d.R.setZero();
    for (int j = 0; j < N; ++j) d.R(j, j) = quantisation_variance(p.sensor.counts_per_rev(j)) + 1e-12;
  } else {
    d.R = p.measurement_covariance;
  }
  if (p.estimator == EstimatorKind::Observer) {
    discretise_at(d.plant, x_star, d.h, d.Ad, d.Bd);
    d.P_prior = solve_filter_dare<N>(d.Ad, p.balance_process_covariance, d.R, d.riccati_iterations);
    d.P_posterior = d.P_prior;
    d.L = angle_update<N>(d.P_posterior, d.R);  // P- H' (H P- H' + R)^-1, and P- updated by it
  }
  return d;
}

template <class Plant>
double BasicEstimator<Plant>::tau_at(long k) const {
  return k < 0 ? 0.0 : tau_[static_cast<size_t>(k % kSize)];
}

template <class Plant>
double BasicEstimator<Plant>::held(double tau) const {
  return saturate(tau, d_->torque_limit);
}

// q as measured; dq from backward differences, low-pass filtered (first order, cutoff_hz).
template <class Plant>
auto BasicEstimator<Plant>::differences(long sample, const Angles& y) -> StateVec {
  if (sample > 0) dq_ = d_->alpha * dq_ + (1.0 - d_->alpha) * (y - y_prev_) / d_->h;
  y_prev_ = y;
  return (StateVec() << y, dq_).finished();
}

// The steady-state Kalman filter on e = x - x*: predict with the held command, correct
// with the angles' innovation, then predict the delayed samples forward. While the
// start's covariance decays (transient_), the same filter with the time-varying gain. The
// Riccati map is monotone, so from above the steady state P stays above it and converges
// to it; there the fixed gain L takes over (docs/sensing.md, 'The observer's start').
template <class Plant>
auto BasicEstimator<Plant>::observer(const Angles& y) -> StateVec {
  const Design& d = *d_;
  const int delay = d.p.sensor.delay_samples;
  const StateVec prior = d.Ad * xf_ + d.Bd * tau_at(sample_ - delay - 1);
  const StateVec turn = turns(y);
  const Angles innovation = y - turn.template head<N>() - d.x_star.template head<N>() - prior.template head<N>();
  if (!transient_) {
    xf_ = prior + d.L * innovation;
    return on_turn(d.x_star + forward(xf_, true), turn);
  }
  P_ = d.Ad * P_ * d.Ad.transpose() + d.p.balance_process_covariance;
  xf_ = prior + angle_update<N>(P_, d.R) * innovation;
  transient_ = (P_ - d.P_posterior).cwiseAbs().maxCoeff() > 1e-9 * d.P_posterior.cwiseAbs().maxCoeff();
  return on_turn(d.x_star + forward(xf_, true), turn);
}

template <class Plant>
auto BasicEstimator<Plant>::on_turn(const StateVec& x, const StateVec& turn) -> StateVec {
  if constexpr (Plant::kWrapsAngles) return x + turn;
  else return x;  // the APP's estimate exactly as before (no + 0, which would turn a -0 into +0)
}

template <class Plant>
auto BasicEstimator<Plant>::turns(const Angles& y) const -> StateVec {
  StateVec t = StateVec::Zero();
  if constexpr (Plant::kWrapsAngles)
    for (int j = 0; j < N; ++j)
      if (Plant::wraps(j)) t(j) = kTwoPi * std::nearbyint((y(j) - d_->x_star(j)) / kTwoPi);
  return t;
}

// The EKF at the measurement's time: one RK4 step of the nominal model under the held
// command and its exact Jacobian F, P = F P F' + Q (the phase's); then the Joseph-form update.
template <class Plant>
auto BasicEstimator<Plant>::ekf(long sample, const Angles& y, int phase) -> StateVec {
  constexpr int NX = 2 * N;
  const Design& d = *d_;
  const int delay = d.p.sensor.delay_samples;
  if (sample - delay > 0) {  // before that the measurement is the one of time 0
    StateMat F = StateMat::Identity();
    const Eigen::Matrix<double, 1, NX> zero = Eigen::Matrix<double, 1, NX>::Zero();
    rk4::step_with_sensitivity<NX, NX>(d.plant.dynamics(), xf_, tau_at(sample - delay - 1), d.h, zero, zero, F);
    P_ = F * P_ * F.transpose() + (phase == 0 ? d.p.process_covariance : d.p.balance_process_covariance);
  }
  // Until d samples have passed the reading is the time-0 one again: correcting with it
  // once more would count its rounding error as new information.
  if (sample > 0 && sample - delay <= 0) return forward(xf_, false);
  xf_ += angle_update<N>(P_, d.R) * (y - xf_.template head<N>());
  return forward(xf_, false);
}

// From the measurement's time (sample - d) to now, under the commands held since.
template <class Plant>
auto BasicEstimator<Plant>::forward(const StateVec& x, bool linear) const -> StateVec {
  const int delay = d_->p.sensor.delay_samples;
  StateVec z = x;
  for (int i = delay; i >= 1; --i) {
    const double u = tau_at(sample_ - i);
    if (linear) z = d_->Ad * z + d_->Bd * u;
    else rk4::integrate<2 * N>(d_->plant.dynamics(), z, u, d_->h, 1);
  }
  return z;
}

template <class Plant>
auto BasicEstimator<Plant>::update(long sample, const Angles& y, double tau_prev, int phase) -> StateVec {
  sample_ = sample;
  if (sample > 0) tau_[static_cast<size_t>((sample - 1) % kSize)] = held(tau_prev);
  switch (d_->p.estimator) {
    case EstimatorKind::None:
      return StateVec::Constant(NAN);  // the caller reads the true velocities
    case EstimatorKind::Differences:
      return differences(sample, y);
    case EstimatorKind::Observer: {
      const StateVec diff = differences(sample, y);
      if (phase == 0) return diff;
      if (!observing_) {  // start from the differences' estimate, which is of the measurement's time
        observing_ = true;
        const StateVec turn = turns(diff.template head<N>());
        xf_ = diff - turn - d_->x_star;
        // The steady state's a-posteriori covariance plus the start's velocity error.
        const double v = d_->p.observer_start_dq_std;
        transient_ = v > 0;
        P_ = d_->P_posterior;
        P_.diagonal().template tail<N>().array() += v * v;
        return on_turn(d_->x_star + forward(xf_, true), turn);
      }
      return observer(y);
    }
    case EstimatorKind::Ekf:
      if (!started_) {
        started_ = true;
        xf_ << y, Angles::Zero();  // the arm starts at rest
        P_ = d_->p.initial_std.array().square().matrix().asDiagonal();
      }
      return ekf(sample, y, phase);
  }
  return StateVec::Constant(NAN);
}

#define SWINGUP_ESTIMATOR(PLANT)                                                                                          \
  template class BasicEstimator<PLANT>;                                                                                    \
  template BasicEstimatorDesign<PLANT> design_estimator<PLANT>(const BasicSensingParams<PLANT::kJoints>&, const PLANT&, \
                                                               const BasicEstimatorDesign<PLANT>::StateVec&, double, double);
SWINGUP_ESTIMATOR(AppEstimatorPlant)
#define SWINGUP_PLANT_ESTIMATOR(P) SWINGUP_ESTIMATOR(PlantEstimatorModel<P>)
SWINGUP_FOR_EACH_PLANT(SWINGUP_PLANT_ESTIMATOR)
#undef SWINGUP_PLANT_ESTIMATOR
#undef SWINGUP_ESTIMATOR
template struct BasicSensingParams<2>;
template struct BasicSensingParams<3>;
template struct BasicSensingParams<4>;
template double dare_relative_residual<2>(const StateMat<2>&, const StateMat<2>&, const JointMat<2>&, const StateMat<2>&);
template double dare_relative_residual<3>(const StateMat<3>&, const StateMat<3>&, const JointMat<3>&, const StateMat<3>&);
template double dare_relative_residual<4>(const StateMat<4>&, const StateMat<4>&, const JointMat<4>&, const StateMat<4>&);

}  // namespace swingup
