#pragma once
// Adaptive explicit Runge-Kutta on a fixed-size state, for the optimiser's inner loop
// (the eq. 10 prediction): Boost.Odeint's steppers on std::array, inlined with the
// right-hand side, with no N_Vector, no allocation and no indirect call per stage.
//
// Why not ErkSolver (ARKODE) here: at 4 states ARKODE's per-stage vector operations and
// step bookkeeping cost about twice the right-hand side itself (callgrind,
// docs/performance.md, 'The objective'). ErkSolver stays for the closed loop and as the
// reference the tests compare against.
//
// Methods (the same tableaux as ErkSolver's, IntegratorOptions::method):
//   dopri5    odeint's runge_kutta_dopri5 (Dormand-Prince 5(4), FSAL)
//   verner6   odeint's explicit_error_generic_rk with ARKODE's ARKODE_VERNER_8_5_6
//             table (odeint has no Verner pair); loaded from ARKODE, not retyped
//   fehlberg8 odeint's runge_kutta_fehlberg78 (Fehlberg 7(8), 8th order propagated)
// Error control: odeint's controller with err_i = |e_i| / (atol + rtol |y_i|) over the
// step's start state and the max norm. ARKODE uses the same weights with the RMS norm,
// which is never larger, so each step here meets ARKODE's test at the same rtol/atol
// (the dy/dt term of odeint's default weight is switched off: it would loosen it).
#include <array>
#include <cmath>
#include <functional>
#include <type_traits>
#include <utility>

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/explicit_error_generic_rk.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include "swingup/numerics/integrator.hpp"

// odeint's generic embedded stepper forms its error estimate only for 1-6 and 13
// stages; Verner 6(5) has 8. This is the same pattern as odeint's own 1-6 (a compile
// error, not a silent clash, if a later Boost adds it).
namespace boost::numeric::odeint::detail {
template <class Operations, class Fac, class Time>
struct generic_rk_scale_sum_err<8, Operations, Fac, Time> : public Operations::template scale_sum8<Time> {
  generic_rk_scale_sum_err(const boost::array<Fac, 8>& a, Time dt)
      : Operations::template scale_sum8<Time>(a[0] * dt, a[1] * dt, a[2] * dt, a[3] * dt, a[4] * dt, a[5] * dt,
                                              a[6] * dt, a[7] * dt) {}
  typedef void result_type;
};
}  // namespace boost::numeric::odeint::detail

namespace swingup {

/// Failure flags of FixedErk, with ARKODE's values so integrator_error() names them.
namespace erk_flag {
constexpr int kTooMuchWork = -1;  ///< ARK_TOO_MUCH_WORK: max_steps accepted steps
constexpr int kErrFailure = -3;   ///< ARK_ERR_FAILURE: repeated error-test failures
constexpr int kRhsFail = -8;      ///< ARK_RHSFUNC_FAIL: a non-finite right-hand side
}  // namespace erk_flag

/// A Butcher table as ARKODE stores it (order q, embedding order p).
struct ButcherTable {
  static constexpr int kMaxStages = 13;
  int q = 0, p = 0, stages = 0;
  double A[kMaxStages][kMaxStages]{}, b[kMaxStages]{}, d[kMaxStages]{}, c[kMaxStages]{};
};
/// ARKODE's table of an ErkSolver method (integrator.cpp).
ButcherTable arkode_table(ErkMethod m);

namespace detail {
namespace ode = boost::numeric::odeint;

template <int N>
using ErkState = std::array<double, N>;

// Verner 6(5): 8 stages, order 6, error estimate of order 5.
template <int N>
using Verner65Stepper = ode::explicit_error_generic_rk<8, 6, 6, 5, ErkState<N>>;

template <int N, std::size_t... I>
Verner65Stepper<N> make_verner65(const ButcherTable& t, std::index_sequence<I...>) {
  auto row = [&t](auto i) {
    boost::array<double, decltype(i)::value> a;
    for (std::size_t j = 0; j < a.size(); ++j) a[j] = t.A[i][j];
    return a;
  };
  // odeint's error weights are b - d (the error estimate's), not the embedding's d.
  boost::array<double, 8> b, db, c;
  for (int j = 0; j < 8; ++j) b[j] = t.b[j], db[j] = t.b[j] - t.d[j], c[j] = t.c[j];
  return Verner65Stepper<N>(boost::fusion::make_vector(row(std::integral_constant<std::size_t, I + 1>{})...), b, db, c);
}

// A stepper to copy from: odeint's steppers leave their scratch arrays uninitialised, and
// copying a fresh temporary makes GCC warn that they are read (-Wmaybe-uninitialized). An
// object of static storage is zero-filled before its constructor runs, so its copy reads
// defined bytes; the scratch is overwritten before use either way.
template <class Stepper>
const Stepper& zeroed_stepper() {
  static const Stepper s;
  return s;
}

using ErrorChecker = ode::default_error_checker<double, ode::array_algebra, ode::default_operations>;
template <class Stepper>
using Controlled = ode::controlled_runge_kutta<Stepper, ErrorChecker>;

// The right-hand side as odeint calls it, counting calls and noting a non-finite value
// (odeint's error test accepts a NaN error, so the loop checks this flag instead).
template <int N, class Rhs>
struct CountedRhs {
  Rhs& rhs;
  long calls = 0;
  bool failed = false;
  void operator()(const ErkState<N>& y, ErkState<N>& dy, double t) {
    ++calls;
    if (!rhs(t, y, dy)) failed = true;
  }
};

template <int N>
double rms_weighted(const ErkState<N>& v, const ErkState<N>& y, const IntegratorOptions& o) {
  double s = 0.0;
  for (int i = 0; i < N; ++i) {
    const double w = v[i] / (o.atol + o.rtol * std::abs(y[i]));
    s += w * w;
  }
  return std::sqrt(s / N);
}

// First step (Hairer, Norsett & Wanner, 'Solving ODEs I', II.4): one explicit Euler
// probe, one right-hand side. ARKODE estimates its own in a similar way.
template <int N, class Sys>
double initial_step(Sys& sys, double t0, const ErkState<N>& y0, const ErkState<N>& f0, double span, int order,
                    const IntegratorOptions& o) {
  const double d0 = rms_weighted<N>(y0, y0, o), d1 = rms_weighted<N>(f0, y0, o);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, span);
  ErkState<N> y1, f1;
  for (int i = 0; i < N; ++i) y1[i] = y0[i] + h0 * f0[i];
  sys(y1, f1, t0 + h0);
  for (int i = 0; i < N; ++i) f1[i] -= f0[i];
  const double d2 = rms_weighted<N>(f1, y0, o) / h0, dm = std::max(d1, d2);
  const double h1 = dm <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dm, 1.0 / (order + 1));
  return std::min({100.0 * h0, h1, span});
}

template <int N>
bool all_finite(const ErkState<N>& y) {
  for (double v : y)
    if (!std::isfinite(v)) return false;
  return true;
}
}  // namespace detail

/// An adaptive embedded RK integrator of a fixed-size system y' = rhs(t, y). One
/// instance is one workspace (a few hundred bytes, nothing on the heap after
/// construction); keep one per thread. Each integrate() starts afresh, so a result
/// never depends on what the instance integrated before.
template <int N>
class FixedErk {
 public:
  using State = detail::ErkState<N>;

  explicit FixedErk(const IntegratorOptions& opt)
      : opt_(opt),
        dopri_(checker(), {}, detail::zeroed_stepper<detail::ode::runge_kutta_dopri5<State>>()),
        verner_(checker(), {}, detail::make_verner65<N>(arkode_table(ErkMethod::Verner65), std::make_index_sequence<7>{})),
        fehlberg_(checker(), {}, detail::zeroed_stepper<detail::ode::runge_kutta_fehlberg78<State>>()) {}

  /// Integrates from (t0, y) to exactly t1 (the last step is cut to end there) and
  /// overwrites y with y(t1). rhs(t, y, dy) returns false on a non-finite value.
  /// Returns 0 or an erk_flag value.
  template <class Rhs>
  int integrate(Rhs& rhs, double t0, State& y, double t1) {
    detail::CountedRhs<N, Rhs> sys{rhs};
    int flag = 0;
    switch (opt_.method) {
      case ErkMethod::DormandPrince45: flag = run(dopri_, sys, t0, y, t1); break;
      case ErkMethod::Verner65: flag = run(verner_, sys, t0, y, t1); break;
      case ErkMethod::Fehlberg78: flag = run(fehlberg_, sys, t0, y, t1); break;
    }
    rhs_evals_ = sys.calls;
    return flag;
  }

  /// Right-hand sides of the last integrate() call.
  long rhs_evaluations() const { return rhs_evals_; }
  const IntegratorOptions& options() const { return opt_; }

 private:
  static constexpr int kMaxErrorFailures = 7;  // per step, ARKODE's default (maxnef)
  template <class Stepper>
  static constexpr bool is_fsal() {
    return std::is_same<typename Stepper::stepper_category, detail::ode::explicit_error_stepper_fsal_tag>::value;
  }

  // Weights atol + rtol |y_i| (a_x = 1), no dy/dt term (a_dxdt = 0): see the header.
  detail::ErrorChecker checker() const { return detail::ErrorChecker(opt_.atol, opt_.rtol, 1.0, 0.0); }

  // The controlled steppers keep no state between calls that a result depends on: the
  // derivative is passed in (try_step's dxdt overload), the step adjuster is stateless,
  // the rest is scratch space.
  template <class Ctl, class Sys>
  int run(Ctl& ctl, Sys& sys, double t0, State& y, double t1) {
    using Stepper = typename Ctl::stepper_type;
    if (t1 <= t0) return 0;
    State dy;
    sys(y, dy, t0);
    if (sys.failed) return erk_flag::kRhsFail;
    double t = t0, h = detail::initial_step<N>(sys, t0, y, dy, t1 - t0, Stepper::order_value, opt_);
    long steps = 0;
    int failures = 0;
    while (t < t1) {
      if (steps >= opt_.max_steps) return erk_flag::kTooMuchWork;
      const bool last = h >= t1 - t;  // stop exactly at t1, no interpolation
      double dt = last ? t1 - t : h, tn = t;
      if (t + dt <= t) return erk_flag::kErrFailure;  // the step underflowed
      // by reference: odeint copies a system it is given by value (and its counts with it)
      const detail::ode::controlled_step_result r = ctl.try_step(std::ref(sys), y, dy, tn, dt);
      if (sys.failed) return erk_flag::kRhsFail;
      if (r == detail::ode::fail) {
        if (++failures > kMaxErrorFailures) return erk_flag::kErrFailure;
        h = dt;
        continue;
      }
      failures = 0;
      ++steps;
      t = last ? t1 : tn;
      h = dt;
      if (!is_fsal<Stepper>() && !last) sys(y, dy, t);  // the next step's first stage
      if (!detail::all_finite<N>(y) || sys.failed) return erk_flag::kRhsFail;
    }
    return 0;
  }

  IntegratorOptions opt_;
  detail::Controlled<detail::ode::runge_kutta_dopri5<State>> dopri_;
  detail::Controlled<detail::Verner65Stepper<N>> verner_;
  detail::Controlled<detail::ode::runge_kutta_fehlberg78<State>> fehlberg_;
  long rhs_evals_ = 0;
};

}  // namespace swingup
