#pragma once
// Classic sliding-mode controller of paper eq. (23), with the sliding variable
// s_r = de + c e (not defined in the paper; notes, item 7):
//   tau = -(1/B) (F - ddq_ref + eps1 de + eps2 s_r + eps3 sign(s_r)).
#include "swingup/control/tracking.hpp"

namespace swingup {

struct SmcParams {  // eq. (36); c is this project's choice
  double eps1 = 1.2;
  double eps2 = 1.0;
  double eps3 = 0.1;
  double c = 1.0;
};

struct Smc {
  SmcParams p;

  double surface(double e, double de) const { return de + p.c * e; }
  double torque(const TrackingInput& in) const {
    const double sr = surface(in.e, in.de);
    return -(in.F1 - in.ddq_ref + p.eps1 * in.de + p.eps2 * sr + p.eps3 * sign(sr)) / in.B1;
  }
};

}  // namespace swingup
