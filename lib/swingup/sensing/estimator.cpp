#include "swingup/sensing/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "swingup/numerics/riccati.hpp"
#include "swingup/model/actuator.hpp"
#include "swingup/numerics/rk4.hpp"

namespace swingup {

namespace {
using Mat63 = Eigen::Matrix<double, 6, 3>;

// The discrete map of the upright's linearisation over one period h under a held input:
// the RK4 map's exact Jacobian in x and u at the equilibrium, 4 steps (the nonlinear
// flow's Jacobian to O(h^5) per step).
void discretise_at(const PlantCoefficients& c, const Vec6& x_star, double h, Mat6& Ad, Vec6& Bd) {
  const PlantModel f{&c};
  Eigen::Matrix<double, 6, 7> S = Eigen::Matrix<double, 6, 7>::Zero();
  S.leftCols<6>().setIdentity();
  Eigen::Matrix<double, 1, 7> du = Eigen::Matrix<double, 1, 7>::Zero(), dh = du;
  du(6) = 1.0;
  Vec6 x = x_star;
  for (int i = 0; i < 4; ++i) rk4::step_with_sensitivity<6, 7>(f, x, 0.0, h / 4, du, dh, S);
  Ad = S.leftCols<6>();
  Bd = S.col(6);
}

// The filter's discrete Riccati equation by its own recursion from P = Q: for (A, H)
// detectable and Q > 0 it converges to the stabilising solution.
Mat6 solve_filter_dare(const Mat6& A, const Mat6& Q, const Mat3& R, int& iterations) {
  Mat6 P = Q;
  for (iterations = 1; iterations <= 200000; ++iterations) {
    const Mat63 APH = A * P.leftCols<3>();
    const Mat3 S = P.topLeftCorner<3, 3>() + R;
    Mat6 next = A * P * A.transpose() + Q - APH * S.llt().solve(APH.transpose());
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
Mat63 angle_update(Mat6& P, const Mat3& R) {
  const Mat3 S = P.topLeftCorner<3, 3>() + R;
  const Mat63 K = S.llt().solve(P.leftCols<3>().transpose()).transpose();
  Mat6 IKH = Mat6::Identity();
  IKH.leftCols<3>() -= K;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose());
  return K;
}
}  // namespace

double dare_relative_residual(const Mat6& A, const Mat6& Q, const Mat3& R, const Mat6& P) {
  const Mat63 APH = A * P.leftCols<3>();
  const Mat3 S = P.topLeftCorner<3, 3>() + R;
  const Mat6 res = A * P * A.transpose() + Q - APH * S.llt().solve(APH.transpose()) - P;
  return res.norm() / P.norm();
}

EstimatorDesign design_estimator(const SensingParams& p, const PlantCoefficients& nominal, const Vec6& x_star,
                                 double rate_hz, double torque_limit) {
  EstimatorDesign d;
  d.p = p;
  d.model = nominal;
  d.x_star = x_star;
  d.torque_limit = torque_limit;
  if (!p.active()) return d;
  if (!(rate_hz > 0)) throw std::invalid_argument("[sensing] needs a digital controller ([simulation] rate_hz > 0)");
  d.h = 1.0 / rate_hz;
  d.alpha = std::exp(-2.0 * 3.14159265358979323846 * p.cutoff_hz * d.h);
  if (p.measurement_covariance.isZero()) {
    d.R.setZero();
    for (int j = 0; j < 3; ++j) d.R(j, j) = quantisation_variance(p.sensor.counts_per_rev(j)) + 1e-12;
  } else {
    d.R = p.measurement_covariance;
  }
  if (p.estimator == EstimatorKind::Observer) {
    discretise_at(nominal, x_star, d.h, d.Ad, d.Bd);
    d.P_prior = solve_filter_dare(d.Ad, p.balance_process_covariance, d.R, d.riccati_iterations);
    d.P_posterior = d.P_prior;
    d.L = angle_update(d.P_posterior, d.R);  // P- H' (H P- H' + R)^-1, and P- updated by it
  }
  return d;
}

double Estimator::tau_at(long k) const { return k < 0 ? 0.0 : tau_[static_cast<size_t>(k % kSize)]; }

double Estimator::held(double tau) const { return saturate(tau, d_->torque_limit); }

// q as measured; dq from backward differences, low-pass filtered (first order, cutoff_hz).
Vec6 Estimator::differences(long sample, const Vec3& y) {
  if (sample > 0) dq_ = d_->alpha * dq_ + (1.0 - d_->alpha) * (y - y_prev_) / d_->h;
  y_prev_ = y;
  return (Vec6() << y, dq_).finished();
}

// The steady-state Kalman filter on e = x - x*: predict with the held command, correct
// with the angles' innovation, then predict the delayed samples forward. While the
// start's covariance decays (transient_), the same filter with the time-varying gain. The
// Riccati map is monotone, so from above the steady state P stays above it and converges
// to it; there the fixed gain L takes over (docs/sensing.md, 'The observer's start').
Vec6 Estimator::observer(const Vec3& y) {
  const EstimatorDesign& d = *d_;
  const int delay = d.p.sensor.delay_samples;
  const Vec6 prior = d.Ad * xf_ + d.Bd * tau_at(sample_ - delay - 1);
  const Vec3 innovation = y - d.x_star.head<3>() - prior.head<3>();
  if (!transient_) {
    xf_ = prior + d.L * innovation;
    return d.x_star + forward(xf_, true);
  }
  P_ = d.Ad * P_ * d.Ad.transpose() + d.p.balance_process_covariance;
  xf_ = prior + angle_update(P_, d.R) * innovation;
  transient_ = (P_ - d.P_posterior).cwiseAbs().maxCoeff() > 1e-9 * d.P_posterior.cwiseAbs().maxCoeff();
  return d.x_star + forward(xf_, true);
}

// The EKF at the measurement's time: one RK4 step of the nominal model under the held
// command and its exact Jacobian F, P = F P F' + Q (the phase's); then the Joseph-form update.
Vec6 Estimator::ekf(long sample, const Vec3& y, int phase) {
  const EstimatorDesign& d = *d_;
  const int delay = d.p.sensor.delay_samples;
  if (sample - delay > 0) {  // before that the measurement is the one of time 0
    Mat6 F = Mat6::Identity();
    const Eigen::Matrix<double, 1, 6> zero = Eigen::Matrix<double, 1, 6>::Zero();
    rk4::step_with_sensitivity<6, 6>(PlantModel{&d.model}, xf_, tau_at(sample - delay - 1), d.h, zero, zero, F);
    P_ = F * P_ * F.transpose() + (phase == 0 ? d.p.process_covariance : d.p.balance_process_covariance);
  }
  // Until d samples have passed the reading is the time-0 one again: correcting with it
  // once more would count its rounding error as new information.
  if (sample > 0 && sample - delay <= 0) return forward(xf_, false);
  xf_ += angle_update(P_, d.R) * (y - xf_.head<3>());
  return forward(xf_, false);
}

// From the measurement's time (sample - d) to now, under the commands held since.
Vec6 Estimator::forward(const Vec6& x, bool linear) const {
  const int delay = d_->p.sensor.delay_samples;
  Vec6 z = x;
  for (int i = delay; i >= 1; --i) {
    const double u = tau_at(sample_ - i);
    if (linear) z = d_->Ad * z + d_->Bd * u;
    else rk4::integrate<6>(PlantModel{&d_->model}, z, u, d_->h, 1);
  }
  return z;
}

Vec6 Estimator::update(long sample, const Vec3& y, double tau_prev, int phase) {
  sample_ = sample;
  if (sample > 0) tau_[static_cast<size_t>((sample - 1) % kSize)] = held(tau_prev);
  switch (d_->p.estimator) {
    case EstimatorKind::None:
      return Vec6::Constant(NAN);  // the caller reads the true velocities
    case EstimatorKind::Differences:
      return differences(sample, y);
    case EstimatorKind::Observer: {
      const Vec6 diff = differences(sample, y);
      if (phase == 0) return diff;
      if (!observing_) {  // start from the differences' estimate, which is of the measurement's time
        observing_ = true;
        xf_ = diff - d_->x_star;
        // The steady state's a-posteriori covariance plus the start's velocity error.
        const double v = d_->p.observer_start_dq_std;
        transient_ = v > 0;
        P_ = d_->P_posterior;
        P_.diagonal().tail<3>().array() += v * v;
        return d_->x_star + forward(xf_, true);
      }
      return observer(y);
    }
    case EstimatorKind::Ekf:
      if (!started_) {
        started_ = true;
        xf_ << y, Vec3::Zero();  // the arm starts at rest
        P_ = d_->p.initial_std.array().square().matrix().asDiagonal();
      }
      return ekf(sample, y, phase);
  }
  return Vec6::Constant(NAN);
}

}  // namespace swingup
