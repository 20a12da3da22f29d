#include "swingup/simulation/closed_loop.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include <boost/numeric/odeint/algebra/vector_space_algebra.hpp>
#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "swingup/model/model_lanes.hpp"
#include "swingup/numerics/rk4_lanes.hpp"
#include "swingup/numerics/vector_math.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup {

namespace {

// Everything one trial's right-hand side and control law read; no allocation inside.
struct Loop {
  PlantCoefficients plant;
  const Pipeline* pipe = nullptr;
  const ClosedLoopOptions* o = nullptr;
  bool continuous = false;
  int phase = 0;
  ActuatorSegment act;     // actuator output over the current sample interval
  Vec3 d = Vec3::Zero();
  // This run's data of each stage's controller (NoData for most). Mutable: a continuous
  // law is called from the const right-hand side, and only laws without data may be.
  mutable std::array<AnyControllerData, 2> data;

  // The stage of phase ph: the controller's command for a hold of `hold` seconds,
  // unsaturated (the actuator saturates).
  Command control(double t, const Vec6& x, int ph, double hold) const {
    return command(ph == 0 ? pipe->swing_up : pipe->balance, data[ph], t, x, hold);
  }

  // The continuous controller's actuator: saturation only (a rate limit needs samples).
  double saturate(double tau) const { return swingup::saturate(tau, o->actuator.torque_limit); }

  // The plant under the actuator's output (or the continuous law), friction and the
  // disturbance: both integrators' right-hand side.
  Vec6 derivative(double t, const Vec6& x) const {
    const double tau = continuous ? saturate(control(t, x, phase, 0.0).tau) : act.at(t);
    return state_derivative(plant, x, tau, joint_torques(x(3), x(4), x(5)));
  }
  // The disturbance less the joints' friction at rates dq.
  Vec3 joint_torques(double dq1, double dq2, double dq3) const {
    const double dq[3] = {dq1, dq2, dq3};
    double dist[3], arg[3];
    viscous_part(dq, dist, arg);
    if (rough) {  // the three joints' tanh in one call, when one is not saturated (tanh is costly)
      double th[3];
      bool saturated = true;
      for (int j = 0; j < 3; ++j) th[j] = saturated_tanh(arg[j], saturated);
      if (!saturated) {
        const Four k = tanh4(arg[0], arg[1], arg[2], 0.0);
        for (int j = 0; j < 3; ++j) th[j] = unsaturated(arg[j]) ? k.v[j] : th[j];
      }
      coulomb_part(th, dist);
    }
    return Vec3(dist[0], dist[1], dist[2]);
  }
  // tanh(x) is 1 to the last bit from |x| = 19.1 on (1 - 2 e^(-2x) rounds to 1), and the
  // kernel returns exactly +-1 there; most friction arguments dq / width (width 1e-3 rad/s)
  // are far beyond, so the kernel is called only when an argument is below 20. Both the
  // trial alone and the lanes apply this one rule per value, so they agree bit for bit.
  static bool unsaturated(double x) { return std::abs(x) < 20.0; }
  static double saturated_tanh(double x, bool& all_saturated) {
    all_saturated = all_saturated && !unsaturated(x);
    return std::copysign(1.0, x);
  }
  // The two halves of the friction, shared with the trials in lanes (which call tanh for
  // a joint of four trials at once): the disturbance less the viscous friction, with the
  // Coulomb terms' tanh arguments (kNoCoulomb where a joint has none: saturated, so it
  // calls no kernel, and its value is never used) ...
  void viscous_part(const double (&dq)[3], double (&dist)[3], double (&arg)[3]) const {
    const Imperfections& im = o->imperfections;
    for (int j = 0; j < 3; ++j) {
      dist[j] = d(j) - im.viscous(j) * dq[j];
      arg[j] = im.coulomb(j) != 0 ? dq[j] / im.coulomb_width : kNoCoulomb;
    }
  }
  // ... and the Coulomb terms c_j tanh(dq_j / width) taken off, given the tanh.
  template <class Tanh>
  void coulomb_part(const Tanh& th, double (&dist)[3]) const {
    const Imperfections& im = o->imperfections;
    for (int j = 0; j < 3; ++j)
      if (im.coulomb(j) != 0) dist[j] -= im.coulomb(j) * th[j];
  }
  static constexpr double kNoCoulomb = 1e3;
  bool rough = false;  // some joint has Coulomb friction

  static int rhs(double t, const double* y, double* dy, void* self) {
    Eigen::Map<Vec6> dx(dy);
    dx = static_cast<const Loop*>(self)->derivative(t, Eigen::Map<const Vec6>(y));
    return dx.allFinite() ? 0 : -1;
  }
};

// The fast path's stepper: the classical RK4 method from Boost.Odeint on the fixed-size
// state (measured at the arithmetic limit of its right-hand sides: bench_steppers.cpp).
using FixedStepper = boost::numeric::odeint::runge_kutta4<Vec6, double, Vec6, double,
                                                          boost::numeric::odeint::vector_space_algebra>;

Vec3 disturbance_at(const ClosedLoopOptions& o, double t) {
  Vec3 d = Vec3::Zero();
  for (const StepDisturbance& s : o.disturbances)
    if (t >= s.t_on && t < s.t_off) d(s.joint) += s.amplitude;
  return d;
}

bool in_region(const Vec6& x, const Vec6& x_star, const ClosedLoopOptions& o) {
  return (x.head<3>() - x_star.head<3>()).cwiseAbs().maxCoeff() < o.region_q &&
         x.tail<3>().cwiseAbs().maxCoeff() < o.region_dq;
}

struct Mark {
  double t;
  int k = -1;    // the control grid's sample index; -1 for an event between two samples
  bool sample;   // the controller acts (digital) or is observed (continuous)
  bool restart;  // a known discontinuity: restart the integrator
};

// The trial's marks in time order: the control grid (its last sample cut short by t_end is
// off the grid), the switch (time rule: an event of its own) and the disturbances' edges,
// marks closer than 1e-12 s merged into the first. One pass into `out`, the grid made as
// it is merged with the few events: a trial is thousands of samples, and building the grid
// and merging copies of it cost 4 % of the balance canary in memory traffic.
void event_marks(const ClosedLoopOptions& o, double ts, double t_end, std::vector<Mark>& out) {
  const bool continuous = o.rate_hz <= 0;
  const double h = continuous ? 1e-3 : 1.0 / o.rate_hz;
  const long n = static_cast<long>(std::ceil(t_end / h - 1e-9));
  std::vector<Mark> events;
  events.push_back({ts, -1, true, true});
  for (const StepDisturbance& s : o.disturbances)
    for (double e : {s.t_on, s.t_off})
      if (e > 0 && e < t_end) events.push_back({e, -1, false, true});
  const auto earlier = [](const Mark& a, const Mark& b) { return a.t < b.t; };
  std::stable_sort(events.begin(), events.end(), earlier);
  out.clear();
  out.reserve(static_cast<size_t>(n + 1) + events.size());
  double cluster_t = -INFINITY;  // out.back().t, kept out of memory (the loop's critical path)
  const auto add = [&out, &cluster_t](const Mark& m) {
    if (m.t - cluster_t < 1e-12) {
      Mark& b = out.back();
      b.sample = b.sample || m.sample;
      b.restart = b.restart || m.restart;
      b.k = std::max(b.k, m.k);
    } else {
      out.push_back(m);
      cluster_t = m.t;
    }
  };
  size_t e = 0;
  for (long k = 0; k <= n; ++k) {
    const double t = k * h;
    const Mark g{std::min(t, t_end), t - t_end < 1e-6 * h ? static_cast<int>(k) : -1, true, !continuous};
    for (; e < events.size() && earlier(events[e], g); ++e) add(events[e]);  // a grid mark first on a tie, as std::merge
    add(g);
  }
  for (; e < events.size(); ++e) add(events[e]);
}

// The metrics, accumulated row by row as the trial runs (no trace needed): tracking-phase
// figures (errors, disturbance response), the fluctuation of each joint over the window
// after the switch (the paper's Table 3 comparison), what the actuator delivered at the
// samples, and settling and success on the max-norm of x - x* after the switch. The rows
// come in time order; the switch is known from the first balancing row on, and the run's
// end t_end (the last mark) from the start, so each figure is the one a pass over the
// finished trace would give, in the same order of operations.
class MetricsAccumulator {
 public:
  MetricsAccumulator(const Vec6& xs, const ClosedLoopOptions& o, double t_end) : xs_(xs), o_(o), t_end_(t_end) {
    const auto& ds = o.disturbances;
    t_first_dist_ = ds.empty() ? INFINITY
                               : std::min_element(ds.begin(), ds.end(), [](auto& a, auto& b) { return a.t_on < b.t_on; })->t_on;
    t_last_off_ = ds.empty() ? -INFINITY
                             : std::max_element(ds.begin(), ds.end(), [](auto& a, auto& b) { return a.t_off < b.t_off; })->t_off;
    tol_dq_ = o.success_tolerance_dq > 0 ? o.success_tolerance_dq : o.success_tolerance;
  }

  void add(const TraceRow& row, ClosedLoopMetrics& m) {
    if (rows_ == 0)
      for (int j = 0; j < 3; ++j) m.fluctuation[j] = {-INFINITY, INFINITY, NAN};
    ++rows_;
    last_x_ = row.x;
    track(row, m);
    m.max_applied_torque = std::max(m.max_applied_torque, std::abs(row.applied));
    saturated_ += o_.actuator.at_limit(row.applied);
    if (row.phase == 1) settle(row, m);  // the rows from the switch on (t >= switch_time)
  }

  long rows() const { return rows_; }

  void finish(ClosedLoopMetrics& m) const {
    if (rows_ == 0)
      for (int j = 0; j < 3; ++j) m.fluctuation[j] = {-INFINITY, INFINITY, NAN};
    for (int j = 0; j < 3; ++j) m.fluctuation[j].delta = m.fluctuation[j].max_peak - m.fluctuation[j].min_trough;
    if (!o_.disturbances.empty() && m.switch_time > t_last_off_ && !above_at_switch_)  // NaN: not recovered by the switch
      m.recovery_time = last_above_ < 0 ? 0.0 : last_above_ - t_last_off_;
    m.saturated_fraction = rows_ == 0 ? 0.0 : static_cast<double>(saturated_) / static_cast<double>(rows_);
    if (rows_ == 0) return;
    m.final_error_l1 = cost_to_target(last_x_, xs_.head<3>());
    if (!m.failure.empty()) return;
    if (m.switch_time < 0) {
      m.failure = "never switched";
      return;
    }
    m.residual_q = residual_q_, m.residual_dq = residual_dq_;
    if (window_ok_) m.settle_time = ever_out_ ? last_out_ - m.switch_time : 0.0;
    m.success = window_ok_;
    if (!window_ok_) m.failure = "not settled";
  }

 private:
  void track(const TraceRow& row, ClosedLoopMetrics& m) {
    auto nan_max = [](double& acc, double v) { acc = std::isnan(acc) ? v : std::max(acc, v); };
    m.max_torque = std::max(m.max_torque, std::abs(row.tau));
    if (row.phase == 0) {
      const double e = std::abs(row.x(0) - row.q_ref);
      m.max_torque_tracking = std::max(m.max_torque_tracking, std::abs(row.tau));
      m.peak_tracking_error = std::max(m.peak_tracking_error, e);
      if (row.t < t_first_dist_) m.peak_tracking_error_undisturbed = std::max(m.peak_tracking_error_undisturbed, e);
      if (row.t >= t_first_dist_) {
        nan_max(m.peak_disturbed_error, e);
        nan_max(m.peak_sliding_disturbed, std::abs(row.s));
      }
      if (row.t >= t_last_off_) {
        above_at_switch_ = e >= o_.recovery_threshold;
        if (above_at_switch_) last_above_ = row.t;
      }
    } else if (m.switch_time >= 0 && row.t <= m.switch_time + o_.fluctuation_window) {
      for (int j = 0; j < 3; ++j) {
        const double v = row.x(j) - xs_(j);
        m.fluctuation[j].max_peak = std::max(m.fluctuation[j].max_peak, v);
        m.fluctuation[j].min_trough = std::min(m.fluctuation[j].min_trough, v);
      }
    }
  }

  void settle(const TraceRow& row, const ClosedLoopMetrics& m) {
    if (!settling_) last_out_ = m.switch_time, settling_ = true;
    const double eq = (row.x.head<3>() - xs_.head<3>()).cwiseAbs().maxCoeff(), edq = row.x.tail<3>().cwiseAbs().maxCoeff();
    if (row.t >= t_end_ - o_.success_window) {
      residual_q_ = std::max(residual_q_, eq);
      residual_dq_ = std::max(residual_dq_, edq);
    }
    if (eq >= o_.success_tolerance || edq >= tol_dq_) {
      last_out_ = row.t;
      ever_out_ = true;
      if (row.t >= t_end_ - o_.success_window) window_ok_ = false;
    }
  }

  const Vec6 xs_;
  const ClosedLoopOptions& o_;
  const double t_end_;
  double t_first_dist_, t_last_off_, tol_dq_;
  long rows_ = 0, saturated_ = 0;
  Vec6 last_x_ = Vec6::Zero();
  double last_above_ = -1;  // last time |e| >= threshold after the disturbance
  bool above_at_switch_ = false;
  bool settling_ = false, ever_out_ = false, window_ok_ = true;
  double last_out_ = 0, residual_q_ = 0, residual_dq_ = 0;
};

// How long a command issued at mark i is held: until the next control sample.
double hold_after(const std::vector<Mark>& marks, size_t i) {
  for (size_t j = i + 1; j < marks.size(); ++j)
    if (marks[j].sample) return marks[j].t - marks[i].t;
  return 0.0;
}

// The fixed path's steps over one interval between marks: up to three smooth pieces
// (the actuator's: actuator.hpp), n[k] RK4 steps of h[k] from t0[k] on each.
struct FixedPieces {
  double t0[3], h[3];
  int n[3];
  int count = 0, total = 0;
};

// One trial's state between marks: the loop, the delayed commands, the sample count.
struct Run {
  Loop L;
  std::vector<double> pending;  // commands waiting out the actuation delay (ring buffer)
  long sample = 0;
  ClosedLoopResult r;
  std::optional<MetricsAccumulator> metrics;  // made once the run's end is known
  // [sensing]: the sensors' delay lines, the estimator, the last command, the error sums.
  DelayLine q_line, dq_line;  // (the APP: 3 joints)
  Estimator estimator;
  double last_command = 0.0;
  long readings = 0;         // sensor readings so far
  Vec6 seen = Vec6::Zero();  // the last estimate
  Vec6 error_max = Vec6::Zero(), error_sq = Vec6::Zero();

  // What the controller sees: the state plus measurement noise, then (with [sensing]
  // on) the encoders' quantised, delayed angles and the estimator's output. The sensors
  // read on the control grid only (grid index k >= 0): at a mark between two grid
  // samples (the switch at a t_s off the grid) the controller acts on the last estimate,
  // which keeps the estimators' fixed period and their sample count in step with time.
  Vec6 measure(long k, const Vec6& x) {
    const Imperfections& im = L.o->imperfections;
    Vec6 xm = x;
    // A channel without noise draws nothing (its normal would be multiplied by 0): each
    // draw is keyed by (sample, channel), so the others' values do not move. The noisy
    // channels' normals come four at a time (CounterRng::normals).
    std::uint64_t channel[6];
    int noisy[6], n = 0;
    for (int j = 0; j < 6; ++j)
      if ((j < 3 ? im.q_noise : im.dq_noise) > 0) channel[n] = 10 + j, noisy[n++] = j;
    for (int i = 0; i < n; i += 4) {
      double z[4];
      im.noise.normals(sample, channel + i, std::min(4, n - i), z);
      for (int c = 0; c < 4 && i + c < n; ++c) xm(noisy[i + c]) += (noisy[i + c] < 3 ? im.q_noise : im.dq_noise) * z[c];
    }
    const EstimatorDesign& e = L.pipe->estimator;
    if (!e.p.active()) return xm;
    if (k < 0) return seen;
    const Vec3 y = q_line.push(k, encoder_reading(e.p.sensor, xm.head<3>()));
    const Vec3 dq = dq_line.push(k, xm.tail<3>());  // estimator "none": a velocity sensor
    const Vec6 est = estimator.update(k, y, last_command, L.phase);
    seen = e.p.estimator == EstimatorKind::None ? (Vec6() << y, dq).finished() : est;
    const Vec6 err = (seen - x).cwiseAbs();
    error_max = error_max.cwiseMax(err);
    error_sq += err.cwiseProduct(err);
    ++readings;
    return seen;
  }

  // [sensing] on: the sensors' delay lines and the estimator for this trial.
  void start_sensing() {
    const EstimatorDesign& est = L.pipe->estimator;
    if (!est.p.active()) return;
    if (L.continuous) throw std::invalid_argument("[sensing] needs a digital controller ([simulation] rate_hz > 0)");
    if (std::abs(est.h * L.o->rate_hz - 1.0) > 1e-9)
      throw std::invalid_argument("the estimator was designed for another control rate than the trial's");
    q_line = dq_line = DelayLine(est.p.sensor.delay_samples);
    estimator = Estimator(&est);
  }
  void finish_sensing() {
    if (!L.pipe->estimator.p.active() || readings == 0) return;
    r.metrics.estimation_error_max = error_max;
    r.metrics.estimation_error_rms = (error_sq / static_cast<double>(readings)).cwiseSqrt();
  }

  // A control sample at ta: the switch rule, the stage's command, the actuator's
  // noise and delay, the trace row. Returns true if the balance stage took over.
  bool on_sample(double ta, long k, double hold, const Vec6& x) {
    const ClosedLoopOptions& o = *L.o;
    const Imperfections& im = o.imperfections;
    const Pipeline& p = *L.pipe;
    const Vec6 xm = measure(k, x);
    bool switched = false;
    if (L.phase == 0 && (p.spec.rule == SwitchRule::Time ? ta >= p.ts() : in_region(xm, p.x_star, o))) {
      L.phase = 1;
      switched = true;
      ClosedLoopMetrics& m = r.metrics;
      m.switch_time = ta;
      m.state_error_at_switch = x - p.x_star;
      m.state_error_at_switch_l1 = m.state_error_at_switch.cwiseAbs().sum();
    }
    const Command c = L.control(ta, xm, L.phase, L.continuous ? 0.0 : hold);
    last_command = c.tau;
    if (!L.continuous) {
      pending[sample % pending.size()] = im.torque_noise > 0 ? c.tau + im.torque_noise * im.noise.normal(sample, 2) : c.tau;
      const long from = sample - im.delay_samples;
      // The actuator keeps its output across the change of command (lag, rate limit).
      L.act.start(ta, L.act.at(ta), from >= 0 ? pending[from % pending.size()] : 0.0, im.lag, o.actuator);
    }
    ++sample;
    const ReferenceSample rs = L.phase == 0 ? p.reference(ta) : ReferenceSample{p.x_star(0), 0.0, 0.0};
    const TraceRow row{ta, x, c.tau, L.continuous ? L.saturate(c.tau) : L.act.at(ta), rs.q, rs.dq, L.phase, c.s, xm};
    metrics->add(row, r.metrics);
    if (o.record_trace) r.trace.push_back(row);
    return switched;
  }

  // piece(t0, t1) on each smooth piece of [ta, tb]: split at the actuator's piece ends
  // inside (ta, tb) (actuator.hpp), since a kink between pieces is not smooth. Stops at
  // the first non-zero return and returns it.
  template <class Piece>
  int for_each_piece(double ta, double tb, Piece&& piece) const {
    for (int k = 0; k < L.act.kinks(); ++k) {
      const double tk = L.act.kink(k);
      if (tk - ta < 1e-12 || tb - tk < 1e-12) continue;  // at a mark already (the marks' merge distance)
      if (const int flag = piece(ta, tk)) return flag;
      ta = tk;
    }
    return piece(ta, tb);
  }
  // Reference: ARKODE, restarted at each piece end after the first (reset by the caller
  // at ta), offered the rest of the interval as its first step; returns its flag.
  int advance(ErkSolver& solver, double ta, double tb, Vec6& x) const {
    return for_each_piece(ta, tb, [&](double t0, double t1) {
      if (t0 != ta) solver.reset(t0, x.data(), tb - t0);
      return solver.advance(t1, x.data());
    });
  }
  // Fixed: RK4 steps of at most period / steps_per_sample (balance_steps_per_sample after
  // the switch) on each piece, at least one. Returns 0: a non-finite state is the
  // caller's divergence check.
  int advance(FixedStepper& stepper, double ta, double tb, Vec6& x) const {
    const auto f = [this](const Vec6& y, Vec6& dy, double t) { dy = L.derivative(t, y); };
    const FixedPieces p = fixed_pieces(ta, tb);
    for (int k = 0; k < p.count; ++k)
      for (int i = 0; i < p.n[k]; ++i) stepper.do_step(f, x, p.t0[k] + i * p.h[k], p.h[k]);
    return 0;
  }
  // The fixed path's steps over [ta, tb]: n[k] steps of h[k] from t0[k] on each piece.
  FixedPieces fixed_pieces(double ta, double tb) const {
    const double per_second = (L.phase == 0 ? L.o->steps_per_sample : L.o->balance_steps_per_sample) * L.o->rate_hz;
    FixedPieces p;
    for_each_piece(ta, tb, [&](double t0, double t1) {
      const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) * per_second - 1e-9)));
      p.t0[p.count] = t0, p.h[p.count] = (t1 - t0) / n, p.n[p.count] = n;
      p.total += n, ++p.count;
      return 0;
    });
    return p;
  }
};

// One trial from its start to its result: its Run, its marks and where it is in them,
// its state. Both drivers below step it mark by mark: alone (simulate_closed_loop), or
// in a lane beside others (simulate_closed_loop_lanes), with the same calls in the same
// order, so a trial's result does not depend on the driver.
struct Trial {
  Run run;
  std::vector<Mark> marks;
  size_t i = 0;            // the current mark
  double ta = 0, tb = 0;   // the interval being integrated
  Vec6 x;
  std::optional<ErkSolver> solver;  // the reference path only: its set-up is not free
  long slot = 0;           // its place among a batch's trials

  Trial(const PlantParams& plant, const Pipeline& pipeline, const Vec6& x0, const ClosedLoopOptions& o) : x(x0) {
    o.validate();
    Loop& L = run.L;
    L.plant = coefficients(plant);
    L.pipe = &pipeline;
    L.o = &o;
    L.continuous = o.rate_hz <= 0;
    L.rough = (o.imperfections.coulomb.array() != 0.0).any();
    for (const AnyController* c : {&pipeline.swing_up, &pipeline.balance})
      if (L.continuous && keeps_state(*c))  // (the message is built only when it is thrown)
        require_option(false, "ClosedLoopOptions", "rate_hz", o.rate_hz,
                       std::string("> 0 Hz: the controller \"") + controller_name(*c) +
                           "\" keeps a per-run state, updated once per control sample");
    L.data = {make_data(pipeline.swing_up), make_data(pipeline.balance)};  // fresh for this run
    const double t_end = pipeline.ts() + o.t_after;
    if (!L.continuous && !(o.rate_hz * t_end <= kMaxSamplesPerTrial))
      require_option(false, "ClosedLoopOptions", "rate_hz", o.rate_hz,
                     "at most 1e6 control samples per trial: rate_hz x (t_s + t_after) <= 1e6 with t_s + t_after = " +
                         std::to_string(t_end) + " s");
    run.pending.assign(static_cast<size_t>(o.imperfections.delay_samples) + 1, 0.0);
    run.start_sensing();
    event_marks(o, pipeline.ts(), t_end, marks);
    run.metrics.emplace(pipeline.x_star, o, marks.back().t);
    if (o.record_trace) run.r.trace.reserve(marks.size());
    if (!fixed()) solver.emplace(6, o.integrator, &Loop::rhs, &run.L);
  }
  Trial(const Trial&) = delete;  // the solver points into run.L

  bool fixed() const { return !run.L.continuous && run.L.o->plant_integrator == PlantIntegrator::Fixed; }

  // At mark i: the control sample (if any) and, at a restart, the disturbance of the
  // interval to the next mark. Returns false once the run has ended.
  bool begin_interval() {
    const ClosedLoopOptions& o = *run.L.o;
    ta = marks[i].t;
    bool restart = i == 0 || marks[i].restart;
    if (marks[i].sample || i + 1 == marks.size()) restart = run.on_sample(ta, marks[i].k, hold_after(marks, i), x) || restart;
    if (i + 1 == marks.size()) return false;
    tb = marks[i + 1].t;
    if (restart) {
      run.L.d = disturbance_at(o, 0.5 * (ta + tb));
      // Try the whole segment as the first step: between samples the motion is smooth
      // and a 1 ms step passes the error test, where estimating one costs RHS calls.
      if (solver) solver->reset(ta, x.data(), tb - ta);
    }
    return true;
  }

  // After the interval: the integrator's flag and the divergence check. Returns false
  // once the run has ended.
  bool end_interval(int flag) {
    ClosedLoopMetrics& m = run.r.metrics;
    if (flag != 0) {
      m.failure = "integrator: " + integrator_error(flag) + " at t = " + std::to_string(ta);
      return false;
    }
    if (!x.allFinite() || x.cwiseAbs().maxCoeff() > run.L.o->divergence_limit) {
      m.failure = "diverged at t = " + std::to_string(tb);
      return false;
    }
    ++i;
    return true;
  }

  ClosedLoopResult finish() {
    const Pipeline& pipeline = *run.L.pipe;
    ClosedLoopMetrics& m = run.r.metrics;
    m.samples = run.metrics->rows();
    run.finish_sensing();
    if (pipeline.has_prediction && m.switch_time >= 0)
      m.deviation_from_prediction_l1 = (m.state_error_at_switch + pipeline.x_star - pipeline.predicted_at_switch).cwiseAbs().sum();
    run.metrics->finish(m);
    return std::move(run.r);
  }
};

}  // namespace

void ClosedLoopOptions::validate() const {
  const char* S = "ClosedLoopOptions";
  auto positive = [S](const char* f, double v) { require_option(v > 0 && v < 1e300, S, f, v, "(0, 1e300)"); };
  auto non_negative = [S](const char* f, double v) { require_option(v >= 0 && v < 1e300, S, f, v, "[0, 1e300)"); };
  require_option(rate_hz >= 0 && rate_hz <= 1e7, S, "rate_hz", rate_hz, "[0, 1e7] Hz (0: continuous)");
  require_option(t_after > 0 && t_after <= 1000, S, "t_after", t_after, "(0, 1000] s");
  positive("region_q", region_q);
  positive("region_dq", region_dq);
  positive("success_tolerance", success_tolerance);
  non_negative("success_tolerance_dq", success_tolerance_dq);
  require_option(success_window > 0 && success_window <= t_after, S, "success_window", success_window,
                 "(0, t_after = " + std::to_string(t_after) + "] s");
  positive("fluctuation_window", fluctuation_window);
  positive("recovery_threshold", recovery_threshold);
  positive("divergence_limit", divergence_limit);
  for (const auto& [f, n] : {std::pair<const char*, int>{"steps_per_sample", steps_per_sample},
                             std::pair<const char*, int>{"balance_steps_per_sample", balance_steps_per_sample}})
    require_option(n >= 1 && n <= kMaxStepsPerSample, S, f, n, "[1, " + std::to_string(kMaxStepsPerSample) + "]");
  require_option(integrator.rtol >= 1e-14 && integrator.rtol <= 1e-2, S, "integrator.rtol", integrator.rtol, "[1e-14, 1e-2]");
  require_option(integrator.atol >= 1e-16 && integrator.atol <= 1e-2, S, "integrator.atol", integrator.atol, "[1e-16, 1e-2]");
  non_negative("actuator.torque_limit", actuator.torque_limit);
  non_negative("actuator.rate_limit", actuator.rate_limit);
  require_option(actuator.rate_limit == 0 || rate_hz > 0, S, "actuator.rate_limit", actuator.rate_limit,
                 "0 with a continuous controller (rate_hz = 0): a rate limit needs samples");
  const Imperfections& im = imperfections;
  for (int j = 0; j < 3; ++j) {
    non_negative("imperfections.viscous", im.viscous(j));
    non_negative("imperfections.coulomb", im.coulomb(j));
  }
  positive("imperfections.coulomb_width", im.coulomb_width);
  for (const auto& [f, v] : {std::pair<const char*, double>{"imperfections.q_noise", im.q_noise},
                             {"imperfections.dq_noise", im.dq_noise}, {"imperfections.torque_noise", im.torque_noise},
                             {"imperfections.lag", im.lag}}) {
    non_negative(f, v);
    require_option(v == 0 || rate_hz > 0, S, f, v, "0 with a continuous controller (rate_hz = 0): noise and lag need samples");
  }
  require_option(im.delay_samples >= 0 && im.delay_samples <= kMaxSamplesPerTrial, S, "imperfections.delay_samples",
                 im.delay_samples, "[0, 1e6] samples");
  require_option(im.delay_samples == 0 || rate_hz > 0, S, "imperfections.delay_samples", im.delay_samples,
                 "0 with a continuous controller (rate_hz = 0)");
}

namespace {
// A trial on its own: ARKODE (reference, continuous) or the scalar fixed path.
ClosedLoopResult run_alone(Trial& tr) {
  FixedStepper stepper;
  while (tr.begin_interval()) {
    const int flag = tr.solver ? tr.run.advance(*tr.solver, tr.ta, tr.tb, tr.x) : tr.run.advance(stepper, tr.ta, tr.tb, tr.x);
    if (!tr.end_interval(flag)) break;
  }
  return tr.finish();
}
}  // namespace

ClosedLoopResult simulate_closed_loop(const PlantParams& plant, const Pipeline& pipeline, const Vec6& x0,
                                      const ClosedLoopOptions& o) {
  Trial tr(plant, pipeline, x0, o);
  return run_alone(tr);
}

namespace {

// W trials of one pipeline in lockstep on the fixed path. Each lane keeps its own trial
// (plant, marks, controller data, draws, estimator, metrics) and takes its own steps;
// what the lanes share is the right-hand side's arithmetic, one lane per SIMD slot. A
// lane whose trial ends takes the next one waiting, so a short trial (an early
// divergence) does not leave its lane idle. Lanes with fewer steps in an interval than
// their neighbours keep their state through the surplus steps.
template <int W>
class LaneBatch {
 public:
  using S = LaneOf<W>;
  using X = Vec6Lanes<W>;

  LaneBatch(const std::vector<LaneTrial>& in, const Pipeline& p, std::vector<LaneOutcome>& out) : in_(in), pipe_(p), out_(out) {}

  // Runs every trial of the batch to its end, its outcome into out.
  void run() {
    for (int l = 0; l < W; ++l) take(l);
    const auto any = [this] { return std::any_of(lane_, lane_ + W, [](const std::unique_ptr<Trial>& t) { return t != nullptr; }); };
    while (any()) {
      for (int l = 0; l < W; ++l)
        while (lane_[l] && !alive(l, [&] { return lane_[l]->begin_interval(); })) {
        }
      advance();
      for (int l = 0; l < W; ++l)
        if (lane_[l]) alive(l, [&] { return lane_[l]->end_interval(0); });
    }
  }

 private:
  // The next trial of the batch into lane l (or none), set up only now: at most W trials
  // are alive at a time. A trial refused at set-up, or not on the fixed path (the
  // reference integrator, a continuous controller), is done at once, alone.
  void take(int l) {
    lane_[l].reset();
    while (next_ < in_.size()) {
      const size_t i = next_++;
      try {
        auto t = std::make_unique<Trial>(in_[i].plant, pipe_, in_[i].x0, in_[i].options);
        t->slot = static_cast<long>(i);
        if (!t->fixed()) {
          out_[i].result = run_alone(*t);
          continue;
        }
        lane_[l] = std::move(t);
        set_plant_lane(plant_, l, lane_[l]->run.L.plant);
        return;
      } catch (const std::exception& e) {
        out_[i].error = e.what();  // what simulate_closed_loop would have thrown
      }
    }
  }

  // A step of lane l's trial. When the trial ends (normally, or by an exception, as
  // simulate_closed_loop would have thrown it) its outcome is kept and the lane takes the
  // next trial; returns whether the trial goes on.
  template <class Step>
  bool alive(int l, Step&& step) {
    LaneOutcome& o = out_[static_cast<size_t>(lane_[l]->slot)];
    try {
      if (step()) return true;
      o.result = lane_[l]->finish();
    } catch (const std::exception& e) {
      o.error = e.what();
    }
    take(l);
    return false;
  }

  // Every lane over its interval [ta, tb], in the steps the trial alone would take: on
  // the lanes' registers where the CPU has AVX2 (a function compiled for it), else
  // through memory; the same bits either way.
  void advance();

  // dx/dt in every lane: each lane's actuator output and joint torques at its own time,
  // then the model lane-wise.
  template <class Trig>
  void derivative(const X& y, X& dy, S t) const {
    double tau[W], dist[W][3], arg[3][W];
    bool rough = false;
    for (int l = 0; l < W; ++l) {
      const Loop& L = loop(l);
      tau[l] = L.act.at(lane(t, l));
      const double dq[3] = {lane(y(3), l), lane(y(4), l), lane(y(5), l)};
      double a[3];
      L.viscous_part(dq, dist[l], a);
      for (int j = 0; j < 3; ++j) arg[j][l] = a[j];
      rough = rough || L.rough;
    }
    if (rough) {  // each joint's tanh for the four trials in one call, unless all are saturated
      double th[3][W];
      for (int j = 0; j < 3; ++j) {
        bool saturated = true;
        for (int l = 0; l < W; ++l) th[j][l] = Loop::saturated_tanh(arg[j][l], saturated);
        if (saturated) continue;
        const S k = Trig::tanh(lanes_of(arg[j]));
        for (int l = 0; l < W; ++l) th[j][l] = Loop::unsaturated(arg[j][l]) ? lane(k, l) : th[j][l];
      }
      for (int l = 0; l < W; ++l) {
        const double tl[3] = {th[0][l], th[1][l], th[2][l]};
        loop(l).coulomb_part(tl, dist[l]);
      }
    }
    double d[3][W];
    for (int l = 0; l < W; ++l)
      for (int j = 0; j < 3; ++j) d[j][l] = dist[l][j];
    dy = state_derivative<W, Trig>(plant_, y, lanes_of(tau), Vec3Lanes<W>(lanes_of(d[0]), lanes_of(d[1]), lanes_of(d[2])));
  }
  // Lane l's trial's loop (an empty lane computes with the first trial's, and is ignored).
  const Loop& loop(int l) const { return (lane_[l] ? lane_[l] : lane_[first_])->run.L; }

  // (Public for advance_in_registers, which compiles it for AVX2.)
 public:
  template <class Trig>
  void advance_with() {
    first_ = static_cast<int>(std::find_if(lane_, lane_ + W, [](const std::unique_ptr<Trial>& t) { return t != nullptr; }) - lane_);
    if (first_ == W) return;
    FixedPieces p[W];
    int piece[W] = {}, step[W] = {}, most = 0;
    X x;
    for (int l = 0; l < W; ++l) {
      const Trial& tr = *(lane_[l] ? lane_[l] : lane_[first_]);
      if (lane_[l]) p[l] = tr.run.fixed_pieces(tr.ta, tr.tb), most = std::max(most, p[l].total);
      for (int j = 0; j < 6; ++j) set_lane(x(j), l, tr.x(j));
    }
    const auto f = [this](const X& y, X& dy, S t) { derivative<Trig>(y, dy, t); };
    for (int s = 0; s < most; ++s) {
      double t[W], h[W];
      bool on[W];
      for (int l = 0; l < W; ++l) {
        on[l] = lane_[l] && s < p[l].total;
        t[l] = h[l] = 0.0;
        if (!on[l]) continue;
        t[l] = p[l].t0[piece[l]] + step[l] * p[l].h[piece[l]];
        h[l] = p[l].h[piece[l]];
        if (++step[l] == p[l].n[piece[l]]) ++piece[l], step[l] = 0;
      }
      const X before = x;
      rk4_lanes_step(f, x, lanes_of(t), lanes_of(h));
      for (int j = 0; j < 6; ++j) x(j) = select(on, x(j), before(j));  // a lane without a step keeps its state
    }
    for (int l = 0; l < W; ++l)
      if (lane_[l])
        for (int j = 0; j < 6; ++j) lane_[l]->x(j) = lane(x(j), l);
  }

 private:
  const std::vector<LaneTrial>& in_;
  const Pipeline& pipe_;
  std::vector<LaneOutcome>& out_;
  size_t next_ = 0;
  std::unique_ptr<Trial> lane_[W];
  int first_ = 0;
  PlantLanes<W> plant_{};
};

#if defined(SWINGUP_HAVE_LIBMVEC) && defined(__x86_64__)
// The whole interval compiled for AVX2, everything it calls inlined into it (flatten), so
// that the lanes stay in 256-bit registers. Only called where the CPU has AVX2.
__attribute__((target("avx2"), flatten)) void advance_in_registers(LaneBatch<4>& b) {
  b.advance_with<TrigInRegisters>();
}
#endif

std::atomic<bool> g_lanes_in_registers{true};

template <>
void LaneBatch<4>::advance() {
#if defined(SWINGUP_HAVE_LIBMVEC) && defined(__x86_64__)
  if (vector_math_is_vectorised() && g_lanes_in_registers.load(std::memory_order_relaxed)) return advance_in_registers(*this);
#endif
  advance_with<TrigThroughMemory>();
}

}  // namespace

void set_lanes_in_registers(bool allowed) { g_lanes_in_registers.store(allowed); }

std::vector<LaneOutcome> simulate_closed_loop_lanes(const std::vector<LaneTrial>& trials, const Pipeline& pipeline, int lanes) {
  require_option(lanes == 1 || lanes == 4, "simulate_closed_loop_lanes", "lanes", lanes, "1 or 4");
  std::vector<LaneOutcome> out(trials.size());
  if (lanes == 4) {
    LaneBatch<4>(trials, pipeline, out).run();
    return out;
  }
  for (size_t i = 0; i < trials.size(); ++i) {
    try {
      out[i].result = simulate_closed_loop(trials[i].plant, pipeline, trials[i].x0, trials[i].options);
    } catch (const std::exception& e) {
      out[i].error = e.what();
    }
  }
  return out;
}

}  // namespace swingup
