#pragma once
// A chain's nominal flown under its TVLQR (docs/plants.md, 'TVLQR'), on the nominal plant
// or on one whose masses, lengths (centres of mass with them) and inertias are each off
// by a seeded draw in [-spread, spread] (relative): the torque held over each sample,
// clipped to the case's limit on the actuated joint, RK4 at the nominal's steps per
// sample; after the nominal's end the goal's LQR balances for `balance` seconds.
// Success as for the balance: every angle within 0.1 rad of the goal (wrapped), every
// velocity within 1 rad/s, at the end.
//
// fly_chain is the loop itself, with what a sweep's trial changes beyond the plant
// (ChainTrialInputs: start, limit, measurement noise and delay, sensors and estimator,
// torque noise, the actuator's lag and rate limit, feedback off); its metrics are
// accumulated as it runs, no trace is kept.
#include <array>
#include <cstdint>
#include <vector>

#include "swingup/numerics/counter_rng.hpp"

#include "swingup/control/chain_tvlqr.hpp"
#include "swingup/model/chain_config.hpp"
#include "swingup/sensing/estimator.hpp"

namespace swingup {

struct ChainFlightOptions {
  double spread = 0.1;   ///< relative, uniform, on every mass, length and inertia; 0: the nominal plant
  double balance = 2.0;  ///< [s] after the nominal's end
  int steps = 4;         ///< RK4 steps per sample
  double angle_tolerance = 0.1, velocity_tolerance = 1.0;
  std::uint64_t seed = 1;
  /// Throws std::invalid_argument naming the field, its value and range.
  void validate() const;
};

struct ChainFlightResult {
  bool success = false;
  bool finite = true;             ///< false: the state left the finite numbers
  double final_angle_error = 0;   ///< max over joints of |q - q*| (wrapped) at the end
  double final_velocity = 0;      ///< max |dq - dq*| at the end (the cases' targets are at rest: |dq|)
  double max_torque = 0;          ///< max |u| applied (after the clip; with a lag, at the samples)
  double max_commanded_torque = 0;  ///< max |u| the controller asked for (torque noise included)
  double saturated_fraction = 0;  ///< samples with the command at or beyond the limit
  double switch_error_l1 = NAN;   ///< |x - x*|_1 (angles wrapped) at the nominal's end, where the goal's LQR takes over
  double final_error_l1 = NAN;    ///< the same at the end
  double settle_time = NAN;       ///< after the hand-over, until the state stays within the tolerances (success only)
  /// With sensing: per state ([q, dq], 2N used), the largest and the RMS |x_seen - x|
  /// over the samples (NaN without sensing: sensed false).
  bool sensed = false;
  std::array<double, 8> estimation_error_max{NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
  std::array<double, 8> estimation_error_rms{NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
};

/// The plant of trial `trial` (trial 0 of spread 0 is the nominal one); validated
/// (model/plant.hpp's perturbed_plant draws it).
template <class Params>
Params perturbed_plant(const Params& p, const ChainFlightOptions& o, std::uint64_t trial) {
  return perturbed_plant(p, o.spread, o.seed, trial);
}

/// The longest measurement delay a flight holds (its ring of past states is fixed-size).
inline constexpr int kMaxChainDelay = 32;

/// A torque step on one joint (a passive one too), added to what the joint receives over
/// every sample whose middle lies in [t_on, t_off) (the torque is held per sample).
struct ChainStep {
  int joint = 0;  ///< 0-based
  double amplitude = 0, t_on = 0, t_off = 0;
};
inline constexpr int kMaxChainSteps = 8;

/// What one trial changes beyond the plant.
template <class Plant>
struct ChainTrialInputs {
  static constexpr int N = Plant::kDof;
  Eigen::Matrix<double, 2 * N, 1> x0;  ///< the start
  double torque_limit = 0;             ///< [N m] on the actuated joint; 0: none
  double q_noise = 0, dq_noise = 0;    ///< measurement noise sigmas, drawn each sample [rad], [rad/s]
  double torque_noise = 0;             ///< [N m] sigma, added to the command before the clip
  int delay_samples = 0;               ///< the controller sees the state of this many samples ago, 0..kMaxChainDelay
  /// [s] the actuator's first-order lag (model/actuator.hpp's ActuatorSegment, saturating
  /// at the limit); 0: none, the clipped command held over the sample.
  double lag = 0;
  double rate_limit = 0;               ///< [N m/s] the actuator output's slew limit (ActuatorSegment); 0: none
  /// The encoders, the sensor delay and the estimator the controller acts on, designed
  /// once per case on the nominal chain at the nominal's sample rate (design_estimator,
  /// the goal as its target); null or inactive: the (delayed, noisy) state itself.
  const BasicEstimatorDesign<PlantEstimatorModel<Plant>>* sensing = nullptr;
  CounterRng noise{1, 0};              ///< counters: (sample, channel)
  bool feedback = true;                ///< false: the nominal's torques alone until the goal's LQR (feedforward)
  std::array<ChainStep, kMaxChainSteps> steps{};  ///< the first n_steps act
  int n_steps = 0;
  /// The nominal's start, the case's limit, nothing else.
  static ChainTrialInputs nominal(const ChainCase& cs, const Samples<2 * N>& nominal);
};

/// One sample of a flight: the state at its start and the torque held over it (the last
/// row: the final state, no torque).
struct ChainTraceRow {
  double t = 0;
  std::array<double, 8> x{};  ///< [q, dq], 2N used
  double command = 0, applied = 0;
};

/// Flies `nominal` from in.x0 and returns the metrics; with `trace`, also every sample
/// (reserved before the loop, which then does not allocate).
template <class Plant>
ChainFlightResult fly_chain(const Plant& plant, int joint, const Samples<2 * Plant::kDof>& nominal,
                            const ChainTvlqr<Plant::kDof>& tvlqr, const ChainFlightOptions& o, const ChainTrialInputs<Plant>& in,
                            const Eigen::Matrix<double, 2 * Plant::kDof, 1>& goal, std::vector<ChainTraceRow>* trace = nullptr);

template <class Plant>
ChainFlightResult fly_chain_nominal(const Plant& plant, int joint, const ChainCase& cs, const Samples<2 * Plant::kDof>& nominal,
                                    const ChainTvlqr<Plant::kDof>& tvlqr, const ChainFlightOptions& o);

/// Trials 0 .. n - 1, each on perturbed_plant(p, o, trial), in parallel over `threads`
/// (the results do not depend on it: each trial's draws are keyed by its number).
template <class Plant>
std::vector<ChainFlightResult> fly_chain_trials(const typename Plant::Params& p, int joint, const ChainCase& cs,
                                                const Samples<2 * Plant::kDof>& nominal, const ChainTvlqr<Plant::kDof>& tvlqr,
                                                const ChainFlightOptions& o, long n, int threads);

}  // namespace swingup
