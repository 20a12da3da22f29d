#include "swingup/simulation/chain_flight.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swingup/invalid_option.hpp"
#include "swingup/model/actuator.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "swingup/optimisation/switching_cost.hpp"
#include "swingup/numerics/parallel.hpp"
#include "swingup/numerics/rk4.hpp"

namespace swingup {

void ChainFlightOptions::validate() const {
  auto bad = [](const char* f, double v, const std::string& range) { throw InvalidOption("ChainFlightOptions", f, v, range); };
  if (!(spread >= 0 && spread <= 0.5)) bad("spread", spread, "[0, 0.5] (relative)");
  if (!(balance >= 0 && balance <= 600)) bad("balance", balance, "[0, 600] s");
  if (!(steps >= 1 && steps <= 64)) bad("steps", steps, "[1, 64]");
  if (!(angle_tolerance > 0 && angle_tolerance <= M_PI)) bad("angle_tolerance", angle_tolerance, "(0, pi] rad");
  if (!(velocity_tolerance > 0 && velocity_tolerance < 1e6)) bad("velocity_tolerance", velocity_tolerance, "(0, 1e6) rad/s");
}

template <class Plant>
ChainTrialInputs<Plant> ChainTrialInputs<Plant>::nominal(const ChainCase& cs, const Samples<2 * N>& nominal) {
  ChainTrialInputs in;
  in.x0 = nominal.x.front();
  in.torque_limit = cs.torque_limit;
  return in;
}

template <class Plant>
ChainFlightResult fly_chain_nominal(const Plant& plant, int joint, const ChainCase& cs, const Samples<2 * Plant::kDof>& nominal,
                                    const ChainTvlqr<Plant::kDof>& tvlqr, const ChainFlightOptions& o) {
  constexpr int N = Plant::kDof;
  Eigen::Matrix<double, 2 * N, 1> goal;
  for (int i = 0; i < 2 * N; ++i) goal(i) = cs.target[i];
  return fly_chain(plant, joint, nominal, tvlqr, o, ChainTrialInputs<Plant>::nominal(cs, nominal), goal);
}

namespace {
template <class Plant, int N = Plant::kDof>
void check_inputs(const ChainTrialInputs<Plant>& in) {
  const char* S = "ChainTrialInputs";
  require_option(in.delay_samples >= 0 && in.delay_samples <= kMaxChainDelay, S, "delay_samples", in.delay_samples,
                 "[0, " + std::to_string(kMaxChainDelay) + "]");
  require_option(in.n_steps >= 0 && in.n_steps <= kMaxChainSteps, S, "n_steps", in.n_steps, "[0, " + std::to_string(kMaxChainSteps) + "]");
  for (int i = 0; i < in.n_steps; ++i)
    require_option(in.steps[i].joint >= 0 && in.steps[i].joint < N, S, "steps.joint", in.steps[i].joint,
                   "[0, " + std::to_string(N - 1) + "] (0-based)");
  require_option(in.lag >= 0 && in.lag <= 10, S, "lag", in.lag, "[0, 10] s");
  require_option(in.rate_limit >= 0 && in.rate_limit < INFINITY, S, "rate_limit", in.rate_limit, ">= 0 N m/s (0: none)");
}

// The sensors and the estimator of one flight (sensing/): the encoders read the (delayed,
// noisy) angles, the sensor's own delay follows, and the estimator's output is what the
// controller sees; estimator "none" passes the velocities through the same delay.
template <class Plant, int N = Plant::kDof>
struct ChainSensing {
  using Design = BasicEstimatorDesign<PlantEstimatorModel<Plant>>;
  using VecX = Eigen::Matrix<double, 2 * N, 1>;
  const Design* d;
  BasicDelayLine<N> q_line, dq_line;
  BasicEstimator<PlantEstimatorModel<Plant>> estimator;
  VecX error_max = VecX::Zero(), error_sq = VecX::Zero();
  long readings = 0;
  ChainSensing(const Design* design, double h)
      : d(design && design->p.active() ? design : nullptr), q_line(d ? d->p.sensor.delay_samples : 0),
        dq_line(d ? d->p.sensor.delay_samples : 0), estimator(d) {
    if (d && std::abs(d->h / h - 1.0) > 1e-9)
      throw std::invalid_argument("the chain's estimator was designed for " + std::to_string(1 / d->h) +
                                  " Hz, the nominal is sampled at " + std::to_string(1 / h) + " Hz");
  }
  VecX see(long k, const VecX& y, const VecX& x, double last_command, int phase) {
    const Eigen::Matrix<double, N, 1> q = q_line.push(k, encoder_reading(d->p.sensor, y.template head<N>()));
    const Eigen::Matrix<double, N, 1> dq = dq_line.push(k, y.template tail<N>());
    const VecX est = estimator.update(k, q, last_command, phase);
    const VecX seen = d->p.estimator == EstimatorKind::None ? (VecX() << q, dq).finished() : est;
    const VecX e = (seen - x).cwiseAbs();
    error_max = error_max.cwiseMax(e);
    error_sq += e.cwiseProduct(e);
    ++readings;
    return seen;
  }
  void finish(ChainFlightResult& r) const {
    if (!d || readings == 0) return;
    r.sensed = true;
    for (int i = 0; i < 2 * N; ++i) {
      r.estimation_error_max[i] = error_max(i);
      r.estimation_error_rms[i] = std::sqrt(error_sq(i) / static_cast<double>(readings));
    }
  }
};

// The steps' torques on each joint over the sample whose middle is at `mid`.
template <class Plant, int N = Plant::kDof>
Eigen::Matrix<double, N, 1> step_torques(const ChainTrialInputs<Plant>& in, double mid) {
  Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
  for (int i = 0; i < in.n_steps; ++i)
    if (mid >= in.steps[i].t_on && mid < in.steps[i].t_off) d(in.steps[i].joint) += in.steps[i].amplitude;
  return d;
}

// n RK4 steps of length hs from t0, each under the actuator's mean output over the step
// (ActuatorSegment::mean, closed form), held: exact for any lag the step does not resolve,
// second order in the step where it does.
template <class Plant, int N = Plant::kDof>
void lagged_rk4(const PlantInputModel<Plant>& m, const ActuatorSegment& act, Eigen::Matrix<double, 2 * N, 1>& x, double t0, double hs,
                int n) {
  for (int i = 0; i < n; ++i) rk4::integrate<2 * N>(m, x, act.mean(t0 + i * hs, t0 + (i + 1) * hs), hs, 1);
}

// The error from the goal, its angles wrapped.
template <class Plant, int N = Plant::kDof>
Eigen::Matrix<double, 2 * N, 1> goal_error(const Eigen::Matrix<double, 2 * N, 1>& x, const Eigen::Matrix<double, 2 * N, 1>& goal) {
  Eigen::Matrix<double, 2 * N, 1> e = x - goal;
  for (int i = 0; i < N; ++i)
    if (Plant::is_angle(i)) e(i) = wrap_to_upright(e(i));
  return e;
}
template <int N>
bool within(const Eigen::Matrix<double, 2 * N, 1>& e, const ChainFlightOptions& o) {
  return e.template head<N>().cwiseAbs().maxCoeff() < o.angle_tolerance && e.template tail<N>().cwiseAbs().maxCoeff() < o.velocity_tolerance;
}
// The end-of-flight metrics of the final state x after `flown` samples of length h, the
// nominal's n among them; `last_outside`: the last sample after the hand-over outside the tolerances.
template <class Plant, int N = Plant::kDof>
void finish(ChainFlightResult& r, const Eigen::Matrix<double, 2 * N, 1>& x, const Eigen::Matrix<double, 2 * N, 1>& goal,
            const ChainFlightOptions& o, long flown, long saturated, long n, long last_outside, double h) {
  r.saturated_fraction = flown > 0 ? static_cast<double>(saturated) / flown : 0.0;
  if (flown == n && x.allFinite()) r.switch_error_l1 = goal_error<Plant>(x, goal).template lpNorm<1>();  // no balance after it
  r.finite = x.allFinite();
  if (!r.finite) {
    r.final_angle_error = r.final_velocity = INFINITY;
    return;
  }
  const Eigen::Matrix<double, 2 * N, 1> e = goal_error<Plant>(x, goal);
  r.final_angle_error = e.template head<N>().cwiseAbs().maxCoeff();
  r.final_velocity = e.template tail<N>().cwiseAbs().maxCoeff();
  r.final_error_l1 = e.template lpNorm<1>();
  r.success = within<N>(e, o);
  if (r.success) r.settle_time = (std::max(last_outside + 1, n) - n) * h;
}
}  // namespace

template <class Plant>
ChainFlightResult fly_chain(const Plant& plant, int joint, const Samples<2 * Plant::kDof>& nominal, const ChainTvlqr<Plant::kDof>& tvlqr,
                            const ChainFlightOptions& o, const ChainTrialInputs<Plant>& in,
                            const Eigen::Matrix<double, 2 * Plant::kDof, 1>& goal, std::vector<ChainTraceRow>* trace) {
  constexpr int N = Plant::kDof;
  o.validate();
  check_inputs(in);
  using VecX = Eigen::Matrix<double, 2 * N, 1>;
  PlantInputModel<Plant> m{&plant, joint};  // its d: the steps' torques, per sample
  ActuatorSegment act;
  ActuatorParams drive;
  drive.torque_limit = in.torque_limit;
  drive.rate_limit = in.rate_limit;
  const bool dynamic_actuator = in.lag > 0 || in.rate_limit > 0;
  const long n = nominal.samples();
  const double h = nominal.T / n, lim = in.torque_limit > 0 ? in.torque_limit : INFINITY;
  ChainSensing<Plant> sensing(in.sensing, h);
  double last_command = 0;
  const long balance = std::lround(o.balance / h);
  std::array<VecX, kMaxChainDelay + 1> past;  // past[k % size]: the state at the start of sample k
  VecX x = in.x0;
  ChainFlightResult r;
  long saturated = 0, k = 0, last_outside = -1;
  const auto row = [&](double command, double applied) {
    ChainTraceRow t;
    t.t = k * h, t.command = command, t.applied = applied;
    for (int j = 0; j < 2 * N; ++j) t.x[j] = x(j);
    trace->push_back(t);
  };
  if (trace) trace->reserve(trace->size() + n + balance + 1);
  for (; k < n + balance && x.allFinite(); ++k) {
    past[k % past.size()] = x;
    VecX y = past[std::max(0L, k - in.delay_samples) % past.size()];  // what the controller sees
    if (in.q_noise > 0 || in.dq_noise > 0)
      for (int j = 0; j < 2 * N; ++j) y(j) += (j < N ? in.q_noise : in.dq_noise) * in.noise.normal(k, 10 + j);
    if (sensing.d) y = sensing.see(k, y, x, last_command, k < n ? 0 : 1);
    double u = k < n ? nominal.u[k] - (in.feedback ? tvlqr.K[k].dot(y - nominal.x[k]) : 0.0) : -tvlqr.K_goal.dot(goal_error<Plant>(y, goal));
    last_command = u;
    if (in.torque_noise > 0) u += in.torque_noise * in.noise.normal(k, 2);
    const double command = u;
    r.max_commanded_torque = std::max(r.max_commanded_torque, std::abs(u));
    saturated += std::abs(u) >= lim;
    u = std::clamp(u, -lim, lim);
    if (dynamic_actuator) {  // the output leaves where it was toward the clipped command
      act.start(k * h, k == 0 ? 0.0 : act.at(k * h), u, in.lag, drive);
      u = act.at(k * h);
    }
    r.max_torque = std::max(r.max_torque, std::abs(u));
    if (k == n) r.switch_error_l1 = goal_error<Plant>(x, goal).template lpNorm<1>();
    if (k >= n && !within<N>(goal_error<Plant>(x, goal), o)) last_outside = k;
    if (trace) row(command, u);
    m.d = step_torques(in, (k + 0.5) * h);
    if (dynamic_actuator)
      lagged_rk4(m, act, x, k * h, h / o.steps, o.steps);
    else
      rk4::integrate<2 * N>(m, x, u, h / o.steps, o.steps);
  }
  if (trace) row(0, 0);
  finish<Plant>(r, x, goal, o, k, saturated, n, last_outside, h);
  sensing.finish(r);
  return r;
}

template <class Plant>
std::vector<ChainFlightResult> fly_chain_trials(const typename Plant::Params& p, int joint, const ChainCase& cs,
                                                const Samples<2 * Plant::kDof>& nominal, const ChainTvlqr<Plant::kDof>& tvlqr,
                                                const ChainFlightOptions& o, long n, int threads) {
  o.validate();
  std::vector<ChainFlightResult> out(n);
  parallel_for(n, threads, [&](long i) {
    const Plant plant = make_model(perturbed_plant(p, o, static_cast<std::uint64_t>(i)));
    out[i] = fly_chain_nominal(plant, joint, cs, nominal, tvlqr, o);
  });
  return out;
}

#define SWINGUP_CHAIN_FLIGHT(P)                                                                                   \
  template struct ChainTrialInputs<P>;                                                                             \
  template ChainFlightResult fly_chain<P>(const P&, int, const Samples<2 * P::kDof>&, const ChainTvlqr<P::kDof>&,   \
                                          const ChainFlightOptions&, const ChainTrialInputs<P>&,                    \
                                          const Eigen::Matrix<double, 2 * P::kDof, 1>&, std::vector<ChainTraceRow>*); \
  template ChainFlightResult fly_chain_nominal<P>(const P&, int, const ChainCase&, const Samples<2 * P::kDof>&,    \
                                                  const ChainTvlqr<P::kDof>&, const ChainFlightOptions&);           \
  template std::vector<ChainFlightResult> fly_chain_trials<P>(const P::Params&, int, const ChainCase&,             \
                                                              const Samples<2 * P::kDof>&, const ChainTvlqr<P::kDof>&, \
                                                              const ChainFlightOptions&, long, int);
SWINGUP_FOR_EACH_PLANT(SWINGUP_CHAIN_FLIGHT)
#undef SWINGUP_CHAIN_FLIGHT

}  // namespace swingup
