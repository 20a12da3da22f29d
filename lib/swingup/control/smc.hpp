#pragma once
// Classic sliding-mode controller of paper eq. (23), with the sliding variable
// s_r = de + c e (not defined in the paper; docs/paper-deviations.md, 'SMC sliding variable (eq. 23)'):
//   tau = -(1/B) (F - ddq_ref + eps1 de + eps2 s_r + eps3 sign(s_r)).
#include "swingup/control/tracking.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/invalid_option.hpp"

#include <cmath>
#include <utility>

namespace swingup {

struct SmcParams {  // eq. (36); c is this project's choice
  double eps1 = 1.2;
  double eps2 = 1.0;
  double eps3 = 0.1;
  double c = 1.0;
  /// Throws InvalidOption naming the field, its value and range (the table's keys).
  void validate() const {
    const char* S = "SmcParams";
    for (auto [f, v] : {std::pair<const char*, double>{"eps1", eps1}, {"eps2", eps2}, {"eps3", eps3}})
      require_option(v >= 0 && v < INFINITY, S, f, v, ">= 0");
    require_option(c > 0 && c < INFINITY, S, "c", c, "> 0");
  }
};

struct Smc {
  SmcParams p;

  double surface(double e, double de) const { return de + p.c * e; }
  double torque(const TrackingInput& in) const {
    const double sr = surface(in.e, in.de);
    return -(in.F1 - in.ddq_ref + p.eps1 * in.de + p.eps2 * sr + p.eps3 * sign(sr)) / in.B1;
  }
};

/// The registered controller: the classic SMC on the active joint until the switch.
struct SmcController : ActiveJointTracking<Smc> {
  using Params = SmcParams;
  static constexpr const char* name = "smc";
  static constexpr const char* summary = "classic sliding mode on q1 (paper eq. 23), the paper's comparison";
  static constexpr unsigned stages = kSwingUp;

  static Params read(TableReader& t) {  // eq. (36)
    Params p;
    p.eps1 = t.number_or("eps1", p.eps1, Range::non_negative());
    p.eps2 = t.number_or("eps2", p.eps2, Range::non_negative());
    p.eps3 = t.number_or("eps3", p.eps3, Range::non_negative());
    p.c = t.number_or("c", p.c, Range::positive());
    return p;
  }
  static SmcController design(const DesignContext& c, const Params& p) { return {make(c, p)}; }
};

}  // namespace swingup
