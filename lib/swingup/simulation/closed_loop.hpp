#pragma once
// Closed-loop simulation of the full 6-state plant under a control pipeline: its
// swing-up stage until the switch, then its balance stage (paper section 5).
//
// Digital controller (rate_hz > 0): zero-order hold. Between two marks (the samples,
// the switch, the disturbance edges, and where the actuator's output changes form:
// actuator.hpp) the right-hand side is smooth, so the plant is integrated piece by piece:
//   fixed (the default, the fast path): steps_per_sample steps of the classical RK4
//     method per control period (Boost.Odeint's runge_kutta4 on a fixed-size state; no
//     start-up cost, no allocation; docs/performance.md, 'The fast closed-loop path');
//   reference: ARKODE's adaptive pair at rtol/atol, restarted at every mark (SUNDIALS'
//     advice for known discontinuities): the accuracy yardstick of the fast path.
// Continuous controller (rate_hz = 0): the control law is inside the right-hand side,
// saturated there (a kink the error control resolves), so it always runs on the
// reference integrator, restarted at the switch and the disturbance edges only; the
// state-based switch is checked every millisecond.
//
// The simulated plant may differ from the nominal model the controllers use (sweeps
// perturb it); initial state and disturbances are inputs.
#include <optional>
#include <string>
#include <vector>

#include "swingup/control/pipeline.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/model/actuator.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "swingup/numerics/integrator.hpp"

namespace swingup {

/// Additive torque `amplitude` on `joint` (0-based) for t in [t_on, t_off).
struct StepDisturbance {
  int joint = 0;
  double amplitude = 0.5;
  double t_on = 1.0, t_off = 2.0;
};

/// Departures of the real system from the model, beyond its parameters (sweeps draw
/// them per trial). Digital controller only, except friction.
struct Imperfections {
  Vec3 viscous = Vec3::Zero();   ///< joint friction b_i dq_i [N m s/rad], every joint
  Vec3 coulomb = Vec3::Zero();   ///< joint friction c_i tanh(dq_i / coulomb_width) [N m]
  double coulomb_width = 1e-3;   ///< [rad/s]: smooths sign(dq) so the ODE stays smooth
  double q_noise = 0.0;          ///< sigma of the measured q [rad], per sample
  double dq_noise = 0.0;         ///< sigma of the measured dq [rad/s], per sample
  double torque_noise = 0.0;     ///< sigma added to the command [N m], per sample
  int delay_samples = 0;         ///< actuation delay in whole control periods
  double lag = 0.0;              ///< actuator first-order time constant [s]
  CounterRng noise;              ///< key of the noise streams (counter = sample index)
};

/// The most control samples one trial may simulate, rate_hz x (t_s + t_after): 1 kHz over
/// 1000 s, or 100 kHz over 10 s. Configs are checked against it before any work starts;
/// simulate_closed_loop refuses more (its marks, and a trace when asked for, are reserved up front).
inline constexpr double kMaxSamplesPerTrial = 1e6;

/// How the plant is integrated between control samples ([simulation] integrator).
enum class PlantIntegrator { Fixed, Reference };
inline constexpr Named<PlantIntegrator> kPlantIntegratorNames[] = {{PlantIntegrator::Fixed, "fixed"},
                                                                   {PlantIntegrator::Reference, "reference"}};
inline const char* to_string(PlantIntegrator k) { return name_of(kPlantIntegratorNames, k); }
/// Default RK4 steps per control sample before and after the switch, chosen by the
/// fast-vs-reference study (docs/performance.md, 'Steps per sample').
inline constexpr int kDefaultStepsPerSample = 4;
inline constexpr int kDefaultBalanceStepsPerSample = 1;
inline constexpr int kMaxStepsPerSample = 64;

/// How a trial is simulated and judged; the controllers are the Pipeline's.
struct ClosedLoopOptions {
  double rate_hz = 1000.0;        ///< controller rate; 0: continuous-time controller
  double t_after = 5.0;           ///< simulated time after t_s [s]
  ActuatorParams actuator;        ///< [actuator]: saturation and rate limit of the applied torque
  std::vector<StepDisturbance> disturbances;
  double region_q = 0.1;          ///< Remark 1 (SwitchRule::State): |q_i - q_i*| < eps1 [rad]
  double region_dq = 0.5;         ///< Remark 1: |dq_i| < eps2 [rad/s]
  double success_tolerance = 0.05;///< max-norm of x - x* over the last success_window
  double success_tolerance_dq = 0;///< the velocities' own bound [rad/s]; 0: success_tolerance
  double success_window = 1.0;    ///< [s]
  double fluctuation_window = 2.0;///< after the switch [s]
  double recovery_threshold = 0.01;  ///< |e| [rad] counted as recovered
  double divergence_limit = 1e3;  ///< |x_i| beyond which the run is abandoned
  PlantIntegrator plant_integrator = PlantIntegrator::Fixed;  ///< continuous controllers: always Reference
  int steps_per_sample = kDefaultStepsPerSample;              ///< Fixed: RK4 steps per control period, swing-up
  int balance_steps_per_sample = kDefaultBalanceStepsPerSample;  ///< Fixed: the same after the switch
  IntegratorOptions integrator{1e-8, 1e-8, ErkMethod::DormandPrince45, 100000};  ///< Reference
  Imperfections imperfections;
  /// Keep the trace (ClosedLoopResult::trace): a row per control sample. Off, a trial
  /// allocates nothing per sample; its metrics are accumulated as it runs either way.
  bool record_trace = false;
  /// Throws InvalidOption naming the field ("actuator.rate_limit", "imperfections.lag",
  /// "integrator.rtol", ...), its value and range: the one check of these options, which
  /// the case reader (config.cpp), the sweep reader and simulate_closed_loop all call.
  void validate() const;
};

struct TraceRow {
  double t;
  Vec6 x;
  double tau;     ///< commanded torque (before noise, delay, lag and saturation)
  double applied; ///< torque the actuator delivers at t (after them; digital: from t on)
  double q_ref, dq_ref;
  int phase;  ///< 0 tracking, 1 balancing
  double s;   ///< sliding variable (tracking phase), 0 after
  Vec6 x_seen;  ///< the state the controller acted on: x plus noise, or the estimate ([sensing])
};
// q_ref, dq_ref: the eq. (6) reference while tracking, the target (q1*, 0) after the switch.

struct JointFluctuation {
  double max_peak, min_trough, delta;  ///< of q_i - q_i* over the window after the switch
};

struct ClosedLoopMetrics {
  bool success = false;
  std::string failure;              ///< empty on success: "diverged", "integrator: ...", "not settled", "never switched"
  double switch_time = -1;          ///< when the LQR took over (-1: never)
  double max_torque = 0;            ///< max |tau1| commanded over the run
  double max_torque_tracking = 0;   ///< before the switch
  double max_applied_torque = 0;    ///< max |u| the actuator delivered (at the samples)
  double saturated_fraction = 0;    ///< fraction of the samples with u at +-torque_limit
  Vec6 state_error_at_switch = Vec6::Constant(NAN);  ///< x - x* at the switch
  double state_error_at_switch_l1 = NAN;
  double deviation_from_prediction_l1 = NAN;  ///< |x(t_s) - x_pred(t_s)|_1, x_pred of eq. (10) (time switch)
  double final_error_l1 = NAN;      ///< |x - x*|_1 at the end
  double settle_time = NAN;         ///< after the switch, until |x - x*|_inf stays < success_tolerance
  double residual_q = NAN;          ///< max |q - q*|_inf over the success window (a limit cycle's size)
  double residual_dq = NAN;         ///< max |dq|_inf over the success window
  JointFluctuation fluctuation[3];
  double peak_tracking_error = 0;   ///< max |e| before the switch
  double peak_tracking_error_undisturbed = 0;  ///< max |e| before the first disturbance
  double peak_disturbed_error = NAN;  ///< max |e| from the first disturbance onset to the switch
  double recovery_time = NAN;       ///< after the disturbance ends, until |e| stays < threshold
  double peak_sliding_disturbed = NAN;  ///< max |s| from the disturbance onset to the switch
  long samples = 0;
  /// [sensing] on: x_seen - x per state over the run's samples (NaN when off).
  Vec6 estimation_error_max = Vec6::Constant(NAN);
  Vec6 estimation_error_rms = Vec6::Constant(NAN);
};

struct ClosedLoopResult {
  ClosedLoopMetrics metrics;
  std::vector<TraceRow> trace;  ///< one row per control sample (continuous: per ms); ClosedLoopOptions::record_trace
};

/// Runs one closed-loop trial of `pipeline` (designed on the nominal model) on the
/// simulated `plant`, from x0. Throws std::invalid_argument for digital-only
/// imperfections (and a rate limit) with a continuous controller; numerical trouble in
/// the trial itself is reported in metrics.failure.
ClosedLoopResult simulate_closed_loop(const PlantParams& plant, const Pipeline& pipeline, const Vec6& x0,
                                      const ClosedLoopOptions& o);

/// One trial of a batch: the simulated plant, its start and its options (its draws).
struct LaneTrial {
  PlantParams plant;
  Vec6 x0;
  ClosedLoopOptions options;
};
/// A batch trial's result, or what simulate_closed_loop would have thrown for it.
struct LaneOutcome {
  ClosedLoopResult result;
  std::optional<std::string> error;  ///< the exception's message; none: result holds the trial's outcome
};
/// How many trials advance side by side by default (SWINGUP_LANES at build time: 4, or 1
/// for the scalar loop); `--lanes` overrides it per command.
#ifndef SWINGUP_LANES
#define SWINGUP_LANES 4
#endif
inline constexpr int kDefaultLanes = SWINGUP_LANES;

/// The trials of one pipeline, `lanes` (1 or 4) at a time in lockstep on the fixed path
/// (docs/performance.md, 'Trials in lanes'); trials on the reference integrator or with a
/// continuous controller run alone. Each outcome is bit for bit simulate_closed_loop's
/// for that trial, whatever `lanes` and the trial's neighbours (tests/test_lanes.cpp).
std::vector<LaneOutcome> simulate_closed_loop_lanes(const std::vector<LaneTrial>& trials, const Pipeline& pipeline, int lanes);
/// Where the CPU has AVX2 the lanes stay in its registers; false forces the path through
/// memory that other CPUs take (for the tests: both give the same bits). Default true.
void set_lanes_in_registers(bool allowed);

}  // namespace swingup
