#pragma once
// What a tracking controller sees at one sample: the measured state, the nominal
// model's F and B (eq. 5) at that state, and the reference (eq. 6, or a nominal file's q1).
#include "swingup/control/controller.hpp"
#include "swingup/model/model.hpp"
#include "swingup/trajectory/trajectory.hpp"

namespace swingup {

struct TrackingInput {
  double e;      ///< q1 - q1_ref (eq. 15a)
  double de;     ///< dq1 - dq1_ref (eq. 15b)
  double F1;     ///< first row of F(x), eq. (5)
  double B1;     ///< first row of B(x), eq. (5)
  double ddq_ref;
};

inline TrackingInput tracking_input(const PlantCoefficients& nominal, const Vec6& x, const ReferenceSample& r) {
  const DriftAndInput fb = drift_and_input(nominal, x.head<3>(), x.tail<3>());
  return {x(0) - r.q, x(3) - r.dq, fb.F(0), fb.B(0), r.ddq};
}

/// sat() of eq. (21): the boundary layer of width delta.
inline double sat(double s, double delta) { return s > delta ? 1.0 : (s < -delta ? -1.0 : s / delta); }
inline double sign(double v) { return (v > 0) - (v < 0); }

/// A law on the active joint's tracking error (NFTSMC, SMC): the nominal model's F and
/// B of eq. (5) and the eq. (6) reference are evaluated per sample. Law provides
/// surface(e, de) and torque(TrackingInput).
template <class Law>
struct ActiveJointTracking {
  using Data = NoData;
  Law law;
  PlantCoefficients nominal;
  SwingUpReference reference;

  static ActiveJointTracking make(const DesignContext& c, const decltype(Law::p)& p) {
    return {Law{p}, coefficients(c.nominal), c.reference};
  }
  Command command(double t, const Vec6& x, double /*hold*/) const {
    const TrackingInput in = tracking_input(nominal, x, reference(t));
    return {law.torque(in), law.surface(in.e, in.de)};
  }
};

}  // namespace swingup
