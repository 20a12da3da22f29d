#pragma once
// The APP's state derivative (eq. 4) for W plants at once, one per lane (lanes.hpp): the
// trials of a batch advance in lockstep through the closed loop (closed_loop.hpp). The
// equations are model_terms.hpp's, as the scalar model's, so lane i's result is bit for
// bit state_derivative(plant i, x_i, tau_i, d_i) (tests/test_lanes.cpp).
#include "swingup/model/model.hpp"
#include "swingup/model/model_terms.hpp"
#include "swingup/numerics/lanes.hpp"

#if defined(SWINGUP_HAVE_LIBMVEC) && defined(__x86_64__)
#include <immintrin.h>
#endif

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

/// How the lanes' sines and cosines are computed: through memory (sin_cos_lanes, any build
/// and CPU), or in registers (TrigInRegisters below, only where the CPU has AVX2 and
/// inside a function compiled for it). Both give the same bits.
struct TrigThroughMemory {
  template <class Q>
  static auto of(const Q& q) {
    return detail::trig(q);
  }
  /// tanh lane by lane (the joints' Coulomb friction): tanh4's kernel.
  static Lanes<4> tanh(const Lanes<4>& x) {
    const Four r = tanh4(x[0], x[1], x[2], x[3]);
    return lanes_of(r.v);
  }
};

#if defined(SWINGUP_HAVE_LIBMVEC) && defined(__x86_64__)
}  // namespace swingup
extern "C" __m256d _ZGVdN4v_sin(__m256d);  // libmvec (vector_math.cpp)
extern "C" __m256d _ZGVdN4v_cos(__m256d);
extern "C" __m256d _ZGVdN4v_tanh(__m256d);
namespace swingup {
/// The kernels on the lanes' registers, no round trip through memory. Only inside a
/// function compiled for AVX2 (target("avx2")) and only on a CPU that has it, where
/// sin_cos_lanes runs the same kernels.
struct TrigInRegisters {
  __attribute__((target("avx2"))) static detail::TrigOf<Lanes<4>> of(const Vec3Lanes<4>& q) {
    Lanes<4> s[3], c[3];
    for (int j = 0; j < 3; ++j) {
      s[j].v = (Lanes<4>::V)_ZGVdN4v_sin((__m256d)q(j).v);
      c[j].v = (Lanes<4>::V)_ZGVdN4v_cos((__m256d)q(j).v);
    }
    return detail::trig_from(s, c);
  }
  __attribute__((target("avx2"))) static Lanes<4> tanh(const Lanes<4>& x) {
    return Lanes<4>::of((Lanes<4>::V)_ZGVdN4v_tanh((__m256d)x.v));
  }
};
#endif

/// dx/dt for x = [q, dq] in every lane, with joint torques [tau1 + d1, d2, d3] (eq. 4).
template <int W, class Trig = TrigThroughMemory>
Vec6Lanes<W> state_derivative(const PlantLanes<W>& c, const Vec6Lanes<W>& x, LaneOf<W> tau1, const Vec3Lanes<W>& d) {
  const Vec3Lanes<W> q = x.template head<3>(), dq = x.template tail<3>();
  const Vec3Lanes<W> ddq = detail::accelerations(c, Trig::of(q), dq, tau1, d);
  Vec6Lanes<W> dx;
  dx << dq, ddq;
  return dx;
}

}  // namespace swingup
