#pragma once
// Super-twisting sliding mode on the active joint (beyond the paper; Levant's
// second-order sliding mode, A. Levant, "Sliding order and sliding accuracy in sliding
// mode control", Int. J. Control 58(6), 1993): the switching of the classic SMC (eq. 23)
// moved into an integral, so that the torque is continuous where sign(s) chatters. The
// third comparison of the chattering study (docs/controllers.md, 'Super-twisting').
//
// On the SMC's sliding variable s = de + c e (smc.hpp), with the nominal model's F and B
// of eq. (5): ds/dt = F + B tau - ddq_ref + c de is made
//   ds/dt = -k1 |s|^(1/2) sign(s) + v,   dv/dt = -k2 sign(s),
// i.e. tau = -(1/B) (F - ddq_ref + c de + k1 |s|^(1/2) sign(s) - v).
// For a perturbation of ds/dt whose rate is bounded by Lp, Levant's choice k2 = 1.1 Lp,
// k1 = 1.5 sqrt(Lp) reaches s = ds = 0 in finite time. v is the law's state, one per run
// (Data): integrated once per control sample over the held sample (explicit Euler) and
// bounded by v_max (the integral's anti-windup: under the actuator's limit s cannot be
// held, and an unbounded v would keep growing). The law therefore needs a digital loop.
#include <algorithm>
#include <cmath>
#include <utility>

#include "swingup/control/tracking.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/invalid_option.hpp"

namespace swingup {

struct SuperTwistingParams {
  double c = 1.0;        ///< [1/s] the sliding variable's, as the SMC's
  double k1 = 15.0;      ///< [rad^(1/2)/s^(3/2)] 1.5 sqrt(Lp) for Lp = 100 rad/s^3
  double k2 = 110.0;     ///< [rad/s^3] 1.1 Lp
  double v_max = 100.0;  ///< [rad/s^2] the integral's bound
  /// Throws InvalidOption naming the field, its value and range (the table's keys).
  void validate() const {
    const char* S = "SuperTwistingParams";
    require_option(c > 0 && c < INFINITY, S, "c", c, "> 0");
    for (auto [f, v] : {std::pair<const char*, double>{"k1", k1}, {"k2", k2}, {"v_max", v_max}})
      require_option(v >= 0 && v < INFINITY, S, f, v, ">= 0");
  }
};

/// One run's state: the integral v.
struct SuperTwistingData {
  double v = 0.0;
};

/// The registered controller: super-twisting on the active joint until the switch.
struct SuperTwistingController {
  using Params = SuperTwistingParams;
  using Data = SuperTwistingData;
  static constexpr const char* name = "stsmc";
  static constexpr const char* summary = "super-twisting sliding mode on q1 (beyond the paper: continuous torque, a per-run integral)";
  static constexpr unsigned stages = kSwingUp;

  Params p;
  PlantCoefficients nominal;
  SwingUpReference reference;

  static Params read(TableReader& t) {
    Params p;
    p.c = t.number_or("c", p.c, Range::positive());
    p.k1 = t.number_or("k1", p.k1, Range::non_negative());
    p.k2 = t.number_or("k2", p.k2, Range::non_negative());
    p.v_max = t.number_or("v_max", p.v_max, Range::non_negative());
    return p;
  }
  static SuperTwistingController design(const DesignContext& c, const Params& p) {
    return {p, coefficients(c.nominal), c.reference};
  }
  Data data() const { return {}; }
  Command command(Data& d, double t, const Vec6& x, double hold) const {
    const TrackingInput in = tracking_input(nominal, x, reference(t));
    const double s = in.de + p.c * in.e;
    const double tau = -(in.F1 - in.ddq_ref + p.c * in.de + p.k1 * std::sqrt(std::abs(s)) * sign(s) - d.v) / in.B1;
    d.v = std::clamp(d.v - p.k2 * sign(s) * hold, -p.v_max, p.v_max);
    return {tau, s};
  }
};

}  // namespace swingup
