#pragma once
// State estimators between the encoders (sensor.hpp) and the controllers (beyond the
// paper; docs/sensing.md). The controllers act on the estimate.
//   differences: q from the encoders, dq from backward differences through a first-order
//     low-pass filter (cutoff_hz); no model.
//   observer: the differences while swinging up; after the switch a steady-state Kalman
//     filter on the upright's discrete linearisation (gain from the discrete Riccati
//     equation with the balance's process covariance), started from the differences'
//     estimate.
//   ekf: an extended Kalman filter on the nominal model for the whole run, propagated by
//     one RK4 step per sample under the torque the controller commanded (saturated at its
//     known limit), its covariance through the RK4 map's exact Jacobian (rk4.hpp), with
//     the swing-up's process covariance before the switch and the balance's after it.
// With a sensor delay of d samples the observer and the EKF filter at the measurement's
// time and predict the last d samples forward with the commands they held; the
// differences lag by d samples.
//
// The design (gains, covariances) is made once per case on the nominal model and shared
// read-only; an Estimator is one trial's state: fixed-size, no allocation per sample.
#include <array>
#include <string>

#include "swingup/enum_names.hpp"
#include "swingup/sensing/sensor.hpp"

namespace swingup {

enum class EstimatorKind { None, Differences, Observer, Ekf };
inline constexpr Named<EstimatorKind> kEstimatorNames[] = {{EstimatorKind::None, "none"},
                                                           {EstimatorKind::Differences, "differences"},
                                                           {EstimatorKind::Observer, "observer"},
                                                           {EstimatorKind::Ekf, "ekf"}};
inline const char* to_string(EstimatorKind k) { return name_of(kEstimatorNames, k); }

/// [sensing]: the sensors and the estimator the controllers read.
struct SensingParams {
  SensorParams sensor;
  EstimatorKind estimator = EstimatorKind::None;  ///< None: the true state (plus any drawn noise)
  double cutoff_hz = 50.0;                        ///< differences: the velocity filter's cutoff
  /// Per control sample. Process: the state's unmodelled change over one sample (model
  /// error, the actuator's noise and lag), the swing-up's and the balance's: a few per cent
  /// of model error moves the swing-up's accelerations (100-200 rad/s^2) by several
  /// rad/s^2, the balance's hardly, and there a coarse encoder's quantisation must not be
  /// followed (docs/sensing.md, 'The process covariance'). Measurement: the angles'
  /// error, by default the encoder's quantisation variance plus a 1e-12 floor.
  Mat6 process_covariance = (Vec6() << 1e-10, 1e-10, 1e-10, 1e-4, 1e-4, 1e-4).finished().asDiagonal();
  Mat6 balance_process_covariance = (Vec6() << 1e-10, 1e-10, 1e-10, 1e-6, 1e-6, 1e-6).finished().asDiagonal();
  Mat3 measurement_covariance = Mat3::Zero();  ///< zero: the default above
  Vec6 initial_std = (Vec6() << 1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2).finished();  ///< EKF's P0 = diag(std^2)
  /// observer: the velocity error [rad/s] of the differences' estimate it starts from at
  /// the switch. It starts from the steady state's a-posteriori covariance plus std^2 on
  /// each velocity and runs the time-varying filter until P is back at that steady state,
  /// then the fixed gain; 0: the fixed gain from the switch on (docs/sensing.md, 'The
  /// observer's start').
  double observer_start_dq_std = 0.3;
  bool active() const { return estimator != EstimatorKind::None || sensor.any(); }
};

/// What the estimators assume, designed once per case (Pipeline::estimator).
struct EstimatorDesign {
  SensingParams p;
  PlantCoefficients model;  ///< the nominal model
  double h = 1e-3;          ///< control period [s]
  double torque_limit = 0;  ///< the controller's known limit: the torque it believes was held
  double alpha = 0;         ///< differences: dq_k = alpha dq_(k-1) + (1 - alpha) (y_k - y_(k-1)) / h
  Mat3 R = Mat3::Identity();  ///< measurement covariance
  Vec6 x_star = Vec6::Zero();
  Mat6 Ad = Mat6::Identity();  ///< observer: the upright's discrete linearisation, x* + e
  Vec6 Bd = Vec6::Zero();
  Eigen::Matrix<double, 6, 3> L = Eigen::Matrix<double, 6, 3>::Zero();  ///< steady-state Kalman gain
  Mat6 P_prior = Mat6::Zero();  ///< its a-priori covariance (the discrete Riccati solution)
  Mat6 P_posterior = Mat6::Zero();  ///< its a-posteriori covariance, (I - L H) P_prior (I - L H)' + L R L'
  int riccati_iterations = 0;
};

/// Designs the estimator for a digital controller at rate_hz. Throws std::invalid_argument
/// for a continuous controller with sensing on, RiccatiError if the observer's discrete
/// Riccati equation does not converge.
EstimatorDesign design_estimator(const SensingParams& p, const PlantCoefficients& nominal, const Vec6& x_star,
                                 double rate_hz, double torque_limit);

/// Relative residual of the filter's discrete Riccati equation at P (tests):
/// |A P A' + Q - A P H' (H P H' + R)^-1 H P A' - P| / |P|, Frobenius, H = [I 0].
double dare_relative_residual(const Mat6& A, const Mat6& Q, const Mat3& R, const Mat6& P);

/// One trial's estimator state.
class Estimator {
 public:
  explicit Estimator(const EstimatorDesign* d = nullptr) : d_(d) {}
  /// The estimate at `sample` from y, the angles measured d samples earlier (sensor.hpp),
  /// given the torque commanded at the previous sample and the pipeline's phase (0 swing-up,
  /// 1 balance).
  Vec6 update(long sample, const Vec3& y, double tau_prev, int phase);
  const Mat6& covariance() const { return P_; }

 private:
  double held(double tau) const;
  double tau_at(long sample) const;  // the command held from `sample` on (0 before the start)
  Vec6 differences(long sample, const Vec3& y);
  Vec6 observer(const Vec3& y);
  Vec6 ekf(long sample, const Vec3& y, int phase);
  // The filter state (at the measurement's time) predicted d samples forward.
  Vec6 forward(const Vec6& x, bool linear) const;

  static constexpr long kSize = kMaxSensorDelay + 1;
  const EstimatorDesign* d_;
  Vec3 y_prev_ = Vec3::Zero();
  Vec3 dq_ = Vec3::Zero();
  Vec6 xf_ = Vec6::Zero();  // the filter's state at the measurement's time
  Mat6 P_ = Mat6::Zero();
  bool started_ = false, observing_ = false, transient_ = false;
  std::array<double, kSize> tau_{};  // commands held over the last samples (ring, by sample)
  long sample_ = 0;
};

}  // namespace swingup
