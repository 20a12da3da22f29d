#include "swingup/optimisation/optimizer_options.hpp"

namespace swingup {

Bounds make_bounds(const SwingUpProblem& pb, const OptimizerOptions& o) {
  TrajectoryParams lo, hi;
  lo.n_gauss = hi.n_gauss = o.n_gauss;
  lo.ts = pb.ts_min;
  hi.ts = pb.ts_max;
  for (int i = 0; i < o.n_gauss; ++i) {
    lo.A[i] = -o.bounds.A_max;
    hi.A[i] = o.bounds.A_max;
    lo.t[i] = 0.0;
    hi.t[i] = pb.ts_max;
    lo.s[i] = o.bounds.s_min;
    hi.s[i] = o.bounds.s_max;
  }
  lo.k = o.bounds.k_min;
  hi.k = o.bounds.k_max;
  Bounds b;
  b.lo.resize(lo.size());
  b.hi.resize(hi.size());
  pack(lo, b.lo.data());
  pack(hi, b.hi.data());
  return b;
}

}  // namespace swingup
