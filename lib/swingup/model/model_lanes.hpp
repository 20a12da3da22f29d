#pragma once
// The APP's state derivative (eq. 4) for W plants at once, one per lane (lanes.hpp): the
// trials of a batch advance in lockstep through the closed loop (closed_loop.hpp). The
// equations are model_terms.hpp's, as the scalar model's, so lane i's result is bit for
// bit state_derivative(plant i, x_i, tau_i, d_i) (tests/test_model_lanes.cpp).
#include "swingup/model/model.hpp"
#include "swingup/model/model_terms.hpp"
#include "swingup/numerics/lanes.hpp"

namespace swingup {

template <int W>
using Vec3Lanes = Eigen::Matrix<LaneOf<W>, 3, 1>;
template <int W>
using Vec6Lanes = Eigen::Matrix<LaneOf<W>, 6, 1>;

/// PlantCoefficients, lane by lane.
template <int W>
struct PlantLanes {
  Vec3Lanes<W> d, a;
  LaneOf<W> b12, b13, b23, g;
};

/// Lane i of p becomes c.
template <int W>
void set_plant_lane(PlantLanes<W>& p, int i, const PlantCoefficients& c) {
  for (int j = 0; j < 3; ++j) set_lane(p.d(j), i, c.d(j)), set_lane(p.a(j), i, c.a(j));
  set_lane(p.b12, i, c.b12), set_lane(p.b13, i, c.b13), set_lane(p.b23, i, c.b23), set_lane(p.g, i, c.g);
}

namespace detail {
// The sines and cosines of the three joint angles of every lane in one call.
template <int W>
TrigOf<Lanes<W>> trig(const V3<Lanes<W>>& q) {
  alignas(64) double in[3 * W], s[3 * W], c[3 * W];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < W; ++i) in[j * W + i] = q(j)[i];
  sin_cos_lanes(in, 3 * W, s, c);
  Lanes<W> sl[3], cl[3];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < W; ++i) sl[j].set(i, s[j * W + i]), cl[j].set(i, c[j * W + i]);
  return trig_from(sl, cl);
}
}  // namespace detail

/// dx/dt for x = [q, dq] in every lane, with joint torques [tau1 + d1, d2, d3] (eq. 4).
template <int W>
Vec6Lanes<W> state_derivative(const PlantLanes<W>& c, const Vec6Lanes<W>& x, LaneOf<W> tau1, const Vec3Lanes<W>& d) {
  const Vec3Lanes<W> q = x.template head<3>(), dq = x.template tail<3>();
  const Vec3Lanes<W> ddq = detail::accelerations(c, detail::trig(q), dq, tau1, d);
  Vec6Lanes<W> dx;
  dx << dq, ddq;
  return dx;
}

}  // namespace swingup
