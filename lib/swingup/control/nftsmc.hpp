#pragma once
// Non-singular fast terminal sliding-mode controller (paper eq. 17-22).
//
// Surface (17):  s = e + alpha |e|^r1 sign(e) + beta |de|^r2 sign(de),
//                alpha, beta > 0, 1 < r2 < 2, r1 > r2.
// Its derivative (18) is ds = de (1 + alpha r1 |e|^(r1-1)) + beta r2 |de|^(r2-1) dde with
// dde = F + B tau - ddq_ref. Printed eq. (20) is garbled (docs/paper-deviations.md, 'NFTSMC law (eq. 20)'). Imposing
// ds = -beta r2 |de|^(r2-1) (k s + eps sat(s)) — the reaching law (19) scaled by the
// non-negative factor beta r2 |de|^(r2-1) — and dividing by it gives the law used here:
//
//   tau = -(1/B) [ F - ddq_ref + k s + eps sat(s)
//                  + (1 + alpha r1 |e|^(r1-1)) |de|^(2-r2) sign(de) / (beta r2) ]
//
// Every power of |e| and |de| is non-negative (r1 - 1 > 0, 2 - r2 > 0), so the law is
// finite everywhere. With V = s^2/2, dV/dt = -beta r2 |de|^(r2-1) (k s^2 + eps s sat(s))
// <= 0; de = 0 with s != 0 is not invariant, since there dde = -(k s + eps sat(s)) != 0.
// sat() is the boundary layer of eq. (21), replacing sign(s).
#include <cmath>

#include "swingup/files/config_reader.hpp"
#include "swingup/invalid_option.hpp"

#include "swingup/control/tracking.hpp"

namespace swingup {

struct NftsmcParams {  // eq. (35)
  double k = 18.0;
  double epsilon = 10.0;
  double alpha = 12.0;
  double beta = 8.0;
  double r1 = 1.6;
  double r2 = 1.1;
  double delta = 0.01;  ///< boundary layer, 0.001 < delta < 0.05 in the paper
  /// Throws InvalidOption naming the field, its value and range (the table's keys).
  void validate() const {
    const char* S = "NftsmcParams";
    require_option(k >= 0 && k < INFINITY, S, "k", k, ">= 0");
    require_option(epsilon >= 0 && epsilon < INFINITY, S, "epsilon", epsilon, ">= 0");
    require_option(alpha > 0 && alpha < INFINITY, S, "alpha", alpha, "> 0");
    require_option(beta > 0 && beta < INFINITY, S, "beta", beta, "> 0");
    require_option(r2 > 1 && r2 < 2, S, "r2", r2, "(1, 2) (eq. 17)");
    require_option(r1 > r2 && r1 < INFINITY, S, "r1", r1, "> r2 = " + std::to_string(r2) + " (eq. 17)");
    require_option(delta > 0 && delta < INFINITY, S, "delta", delta, "> 0");
  }
};

struct Nftsmc {
  NftsmcParams p;

  double surface(double e, double de) const {
    return e + p.alpha * std::pow(std::abs(e), p.r1) * sign(e) + p.beta * std::pow(std::abs(de), p.r2) * sign(de);
  }
  double torque(const TrackingInput& in) const {
    const double s = surface(in.e, in.de);
    const double equiv = (1.0 + p.alpha * p.r1 * std::pow(std::abs(in.e), p.r1 - 1.0)) *
                         std::pow(std::abs(in.de), 2.0 - p.r2) * sign(in.de) / (p.beta * p.r2);
    return -(in.F1 - in.ddq_ref + p.k * s + p.epsilon * sat(s, p.delta) + equiv) / in.B1;
  }
};

/// The registered controller: NFTSMC on the active joint until the switch.
struct NftsmcController : ActiveJointTracking<Nftsmc> {
  using Params = NftsmcParams;
  static constexpr const char* name = "nftsmc";
  static constexpr const char* summary = "non-singular fast terminal sliding mode on q1 (paper eq. 17-22)";
  static constexpr unsigned stages = kSwingUp;

  static Params read(TableReader& t) {  // eq. (35)
    Params p;
    p.k = t.number_or("k", p.k, Range::non_negative());
    p.epsilon = t.number_or("epsilon", p.epsilon, Range::non_negative());
    p.alpha = t.number_or("alpha", p.alpha, Range::positive());
    p.beta = t.number_or("beta", p.beta, Range::positive());
    p.r2 = t.number_or("r2", p.r2, Range{1.0, 2.0, true, true});
    p.r1 = t.number_or("r1", p.r1, Range{p.r2, 1e300, true, false});
    p.delta = t.number_or("delta", p.delta, Range::positive());
    return p;
  }
  static NftsmcController design(const DesignContext& c, const Params& p) { return {make(c, p)}; }
};

}  // namespace swingup
