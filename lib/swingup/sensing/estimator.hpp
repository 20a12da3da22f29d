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
// Generic over the plant (the APP, every registered plant kind with one actuated
// coordinate: docs/plants.md, 'Sensing'): the estimators need its RK4 right-hand side and
// its linearisation, nothing else.
#include <array>
#include <string>

#include "swingup/enum_names.hpp"
#include "swingup/model/plant_kinds.hpp"
#include "swingup/model/model.hpp"
#include "swingup/sensing/sensor.hpp"

namespace swingup {

enum class EstimatorKind { None, Differences, Observer, Ekf };
inline constexpr Named<EstimatorKind> kEstimatorNames[] = {{EstimatorKind::None, "none"},
                                                           {EstimatorKind::Differences, "differences"},
                                                           {EstimatorKind::Observer, "observer"},
                                                           {EstimatorKind::Ekf, "ekf"}};
inline const char* to_string(EstimatorKind k) { return name_of(kEstimatorNames, k); }

/// [sensing]: the sensors and the estimator the controllers read, for a plant of N joints.
template <int N>
struct BasicSensingParams {
  using StateVec = Eigen::Matrix<double, 2 * N, 1>;
  using StateMat = Eigen::Matrix<double, 2 * N, 2 * N>;
  using JointMat = Eigen::Matrix<double, N, N>;
  BasicSensorParams<N> sensor;
  EstimatorKind estimator = EstimatorKind::None;  ///< None: the true state (plus any drawn noise)
  double cutoff_hz = 50.0;                        ///< differences: the velocity filter's cutoff
  /// Per control sample. Process: the state's unmodelled change over one sample (model
  /// error, the actuator's noise and lag), the swing-up's and the balance's: a few per cent
  /// of model error moves the swing-up's accelerations (100-200 rad/s^2) by several
  /// rad/s^2, the balance's hardly, and there a coarse encoder's quantisation must not be
  /// followed (docs/sensing.md, 'The process covariance'). Measurement: the angles'
  /// error, by default the encoder's quantisation variance plus a 1e-12 floor.
  StateMat process_covariance = diagonal(1e-10, 1e-4);
  StateMat balance_process_covariance = diagonal(1e-10, 1e-6);
  JointMat measurement_covariance = JointMat::Zero();  ///< zero: the default above
  StateVec initial_std = StateVec::Constant(1e-2);     ///< EKF's P0 = diag(std^2)
  /// observer: the velocity error [rad/s] of the differences' estimate it starts from at
  /// the switch. It starts from the steady state's a-posteriori covariance plus std^2 on
  /// each velocity and runs the time-varying filter until P is back at that steady state,
  /// then the fixed gain; 0: the fixed gain from the switch on (docs/sensing.md, 'The
  /// observer's start').
  double observer_start_dq_std = 0.3;
  bool active() const { return estimator != EstimatorKind::None || sensor.any(); }
  /// Throws InvalidOption (invalid_option.hpp) naming the field, its value and range, for
  /// a controller sampled at rate_hz (0: continuous, which no active sensing allows).
  void validate(double rate_hz) const;

 private:
  static StateMat diagonal(double angles, double velocities) {
    StateVec d;
    d << Eigen::Matrix<double, N, 1>::Constant(angles), Eigen::Matrix<double, N, 1>::Constant(velocities);
    return d.asDiagonal();
  }
};
using SensingParams = BasicSensingParams<3>;

/// The model an APP estimator predicts with (owned: a design is copied).
struct AppEstimatorPlant {
  static constexpr int kJoints = 3;
  /// false: the APP's LQR acts on x - x* unwrapped, and so does its observer.
  static constexpr bool kWrapsAngles = false;
  static constexpr bool wraps(int) { return false; }
  PlantCoefficients model;
  PlantModel dynamics() const { return {&model}; }
};
/// The model a registered plant's estimator predicts with (model/plant_kinds.hpp): the
/// plant and its actuated coordinate.
template <class Model>
struct PlantEstimatorModel {
  static constexpr int kJoints = Model::kDof;
  /// true: a plant's goal LQR acts on the error with its angles wrapped, so its observer
  /// filters each angle's offset from the goal within a turn and puts the estimate back
  /// on the measurement's turn (only where Model::is_angle).
  static constexpr bool kWrapsAngles = true;
  static constexpr bool wraps(int i) { return Model::is_angle(i); }
  Model model;
  int joint = 0;
  PlantInputModel<Model> dynamics() const { return {&model, joint}; }
};
template <int N>
using ChainEstimatorPlant = PlantEstimatorModel<ChainModel<N>>;

/// What the estimators assume, designed once per case (Pipeline::estimator).
template <class Plant>
struct BasicEstimatorDesign {
  static constexpr int N = Plant::kJoints;
  using StateVec = Eigen::Matrix<double, 2 * N, 1>;
  using StateMat = Eigen::Matrix<double, 2 * N, 2 * N>;
  using JointMat = Eigen::Matrix<double, N, N>;
  BasicSensingParams<N> p;
  Plant plant;              ///< the nominal model
  double h = 1e-3;          ///< control period [s]
  double torque_limit = 0;  ///< the controller's known limit: the torque it believes was held
  double alpha = 0;         ///< differences: dq_k = alpha dq_(k-1) + (1 - alpha) (y_k - y_(k-1)) / h
  JointMat R = JointMat::Identity();  ///< measurement covariance
  StateVec x_star = StateVec::Zero();
  StateMat Ad = StateMat::Identity();  ///< observer: the target's discrete linearisation, x* + e
  StateVec Bd = StateVec::Zero();
  Eigen::Matrix<double, 2 * N, N> L = Eigen::Matrix<double, 2 * N, N>::Zero();  ///< steady-state Kalman gain
  StateMat P_prior = StateMat::Zero();      ///< its a-priori covariance (the discrete Riccati solution)
  StateMat P_posterior = StateMat::Zero();  ///< its a-posteriori covariance, (I - L H) P_prior (I - L H)' + L R L'
  int riccati_iterations = 0;
};
using EstimatorDesign = BasicEstimatorDesign<AppEstimatorPlant>;

/// Designs the estimator for a digital controller at rate_hz, balancing at x_star. Throws
/// InvalidOption for parameters out of range (a continuous controller with sensing on
/// among them), RiccatiError if the observer's discrete Riccati equation does not converge.
template <class Plant>
BasicEstimatorDesign<Plant> design_estimator(const BasicSensingParams<Plant::kJoints>& p, const Plant& plant,
                                             const typename BasicEstimatorDesign<Plant>::StateVec& x_star, double rate_hz,
                                             double torque_limit);
/// The APP's (its nominal model's coefficients).
inline EstimatorDesign design_estimator(const SensingParams& p, const PlantCoefficients& nominal, const Vec6& x_star,
                                        double rate_hz, double torque_limit) {
  return design_estimator(p, AppEstimatorPlant{nominal}, x_star, rate_hz, torque_limit);
}

/// Relative residual of the filter's discrete Riccati equation at P (tests):
/// |A P A' + Q - A P H' (H P H' + R)^-1 H P A' - P| / |P|, Frobenius, H = [I 0].
template <int N>
double dare_relative_residual(const Eigen::Matrix<double, 2 * N, 2 * N>& A, const Eigen::Matrix<double, 2 * N, 2 * N>& Q,
                              const Eigen::Matrix<double, N, N>& R, const Eigen::Matrix<double, 2 * N, 2 * N>& P);

/// One trial's estimator state.
template <class Plant>
class BasicEstimator {
 public:
  static constexpr int N = Plant::kJoints;
  using Design = BasicEstimatorDesign<Plant>;
  using StateVec = typename Design::StateVec;
  using StateMat = typename Design::StateMat;
  using Angles = Eigen::Matrix<double, N, 1>;
  explicit BasicEstimator(const Design* d = nullptr) : d_(d) {}
  /// The estimate at `sample` from y, the angles measured d samples earlier (sensor.hpp),
  /// given the torque commanded at the previous sample and the pipeline's phase (0 swing-up,
  /// 1 balance).
  StateVec update(long sample, const Angles& y, double tau_prev, int phase);
  const StateMat& covariance() const { return P_; }

 private:
  double held(double tau) const;
  double tau_at(long sample) const;  // the command held from `sample` on (0 before the start)
  StateVec differences(long sample, const Angles& y);
  StateVec observer(const Angles& y);
  StateVec ekf(long sample, const Angles& y, int phase);
  // The filter state (at the measurement's time) predicted d samples forward.
  StateVec forward(const StateVec& x, bool linear) const;
  // The whole turns of y from the target's angles, as a state ([turns, 0]); zero for a
  // plant whose observer does not wrap.
  StateVec turns(const Angles& y) const;
  static StateVec on_turn(const StateVec& x, const StateVec& turn);

  static constexpr long kSize = kMaxSensorDelay + 1;
  const Design* d_;
  Angles y_prev_ = Angles::Zero();
  Angles dq_ = Angles::Zero();
  StateVec xf_ = StateVec::Zero();  // the filter's state at the measurement's time
  StateMat P_ = StateMat::Zero();
  bool started_ = false, observing_ = false, transient_ = false;
  std::array<double, kSize> tau_{};  // commands held over the last samples (ring, by sample)
  long sample_ = 0;
};
using Estimator = BasicEstimator<AppEstimatorPlant>;

}  // namespace swingup
