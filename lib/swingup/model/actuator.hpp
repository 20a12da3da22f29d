#pragma once
// The drive of joint 1 as the plant sees it (docs/controllers.md, 'The actuator'): the
// held command (after its noise and the actuation delay) goes through the first-order
// lag, the output slews at most rate_limit and stops at +-torque_limit. Saturation is
// the actuator's physics, so it is applied here, never to the controller's command.
//
// Rate limit, design: the output over one sample interval is written in closed form as
// at most three analytic pieces (slew at the rate limit, the lag's exponential, rest at
// the limit or at the command), and the simulator restarts the integrator at the piece
// ends. The right-hand side is then smooth between restarts, so the explicit RK keeps
// its order and its error estimate stays honest, and the slew is continuous in time
// (a per-sample staircase on the held command would put jumps of rate_limit / rate_hz
// into the torque, i.e. an unbounded rate inside the sample). The output itself is the
// saturated state: the lag carries the clamped output into the next interval, so the
// actuator never winds up beyond its limit.
#include <algorithm>
#include <cmath>
#include <limits>

namespace swingup {

/// [actuator] of a case config.
/// tau clamped to +-limit (limit 0: none): the saturation of a command.
inline double saturate(double tau, double limit) { return limit > 0 ? std::clamp(tau, -limit, limit) : tau; }

struct ActuatorParams {
  double torque_limit = 0.0;  ///< |u| <= torque_limit [N m]; 0: none
  double rate_limit = 0.0;    ///< |du/dt| <= rate_limit [N m/s]; 0: none
  bool limited() const { return torque_limit > 0; }
  /// |u| at the limit, up to rounding (the output rests at exactly +-torque_limit).
  bool at_limit(double u) const { return limited() && std::abs(u) >= torque_limit * (1 - 1e-12); }
};

/// The actuator output u(t) over one sample interval, from u0 at t0 toward the held
/// command h. No allocation: a fixed array of pieces.
class ActuatorSegment {
 public:
  /// The interval starts at t0 with output u0 (within the limit); `lag` [s], 0: none.
  void start(double t0, double u0, double h, double lag, const ActuatorParams& a) {
    const double inf = std::numeric_limits<double>::infinity();
    U_ = a.torque_limit > 0 ? a.torque_limit : inf;
    const double R = a.rate_limit > 0 ? a.rate_limit : inf;
    h_ = h;
    lag_ = lag;
    n_ = 0;
    u0 = std::clamp(u0, -U_, U_);
    const double sigma = h > u0 ? 1.0 : -1.0;  // direction of travel
    const double stop = sigma * U_;            // the limit in that direction
    if (h == u0 || u0 == stop) return push(t0, u0, Hold);
    if (lag <= 0) {  // straight to the command (clamped), at the rate limit if any
      const double end = std::clamp(h, -U_, U_);
      if (R == inf) return push(t0, end, Hold);
      slope_ = sigma * R;
      push(t0, u0, Ramp);
      return push(t0 + std::abs(end - u0) / R, end, Hold);
    }
    double t = t0, u = u0;
    if (std::abs(h - u0) / lag > R) {  // the lag asks for more than the rate limit: slew
      slope_ = sigma * R;
      push(t0, u0, Ramp);
      const double u_slew = h - sigma * R * lag;  // where the lag's slope falls to R
      if (sigma * (u_slew - stop) >= 0) return push(t0 + std::abs(stop - u0) / R, stop, Hold);
      t = t0 + (std::abs(h - u0) - R * lag) / R;
      u = u_slew;
    }
    push(t, u, Exp);  // u(t) = h + (u - h) exp(-(t' - t) / lag), C1 at the slew's end
    if (sigma * h > U_) push(t + lag * std::log((u - h) / (stop - h)), stop, Hold);
  }

  /// u(t) for t in the interval (and beyond it: the last piece continues).
  double at(double t) const {
    int i = n_ - 1;
    while (i > 0 && t < p_[i].t) --i;
    const Piece& p = p_[i];
    const double u = p.kind == Hold  ? p.a
                     : p.kind == Ramp ? p.a + slope_ * (t - p.t)
                                      : h_ + (p.a - h_) * std::exp(-(t - p.t) / lag_);
    return std::clamp(u, -U_, U_);  // rounding at a piece end only
  }

  /// The mean of u(t) over [t0, t1] (t0 < t1, inside the interval), piece by piece in
  /// closed form: a fixed-step integrator holds it over its step, which stays exact as
  /// the lag shrinks below the step (u(t) at the step's stages would not).
  double mean(double t0, double t1) const {
    double sum = 0;
    for (int i = 0; i < n_; ++i) {
      // The first piece reaches back before its start, as at() has it.
      const double a = i == 0 ? t0 : std::max(t0, p_[i].t), b = std::min(t1, i + 1 < n_ ? p_[i + 1].t : t1);
      if (b <= a) continue;
      const Piece& p = p_[i];
      if (p.kind == Hold) sum += p.a * (b - a);
      else if (p.kind == Ramp) sum += (p.a + slope_ * (0.5 * (a + b) - p.t)) * (b - a);
      else sum += h_ * (b - a) + (p.a - h_) * lag_ * (std::exp(-(a - p.t) / lag_) - std::exp(-(b - p.t) / lag_));
    }
    return std::clamp(sum / (t1 - t0), -U_, U_);
  }

  /// Times after the start where u(t) changes its analytic form (integrator restarts).
  int kinks() const { return n_ - 1; }
  double kink(int i) const { return p_[i + 1].t; }

 private:
  enum Kind { Hold, Ramp, Exp };
  struct Piece {
    double t, a;  // start time, output there
    Kind kind;
  };
  void push(double t, double a, Kind k) { p_[n_++] = {t, a, k}; }
  Piece p_[3] = {{0.0, 0.0, Hold}};  // at rest before the first sample
  int n_ = 1;
  double h_ = 0, lag_ = 0, slope_ = 0, U_ = std::numeric_limits<double>::infinity();
};

}  // namespace swingup
