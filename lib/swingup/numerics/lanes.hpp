#pragma once
// W doubles side by side: one value per trial of a batch that advances in lockstep
// (docs/performance.md, 'Trials in lanes'). Every operation is lane-wise and is the
// IEEE operation the scalar code does, so a lane's value does not depend on its lane, its
// neighbours or W: a trial run in lane 3 of 4 gives the bits it gives alone. GCC's vector
// extension carries it (two SSE2 registers at W = 4 on the baseline ISA); no FMA, so no
// contraction can change the rounding.
#include <cmath>
#include <cstddef>
#include <utility>

#include <Eigen/Core>


namespace swingup {

template <int W>
struct Lanes {
  static_assert(W == 4, "the batch is 4 wide (1 is plain double)");
  typedef double V __attribute__((vector_size(32)));
  V v;

  Lanes() = default;
  Lanes(double x) : v(x - V{}) {}  // NOLINT: x in every lane (x - 0 keeps a -0), as Eigen's Scalar(1)
  static Lanes of(V x) {
    Lanes r;
    r.v = x;
    return r;
  }
  double operator[](int i) const { return v[i]; }
  void set(int i, double x) { v[i] = x; }

  friend Lanes operator+(Lanes a, Lanes b) { return of(a.v + b.v); }
  friend Lanes operator-(Lanes a, Lanes b) { return of(a.v - b.v); }
  friend Lanes operator*(Lanes a, Lanes b) { return of(a.v * b.v); }
  friend Lanes operator/(Lanes a, Lanes b) { return of(a.v / b.v); }
  friend Lanes operator-(Lanes a) { return of(-a.v); }
};

/// Lanes from W values at once (built in registers: setting lanes one at a time goes
/// through memory, and a wide load of narrow stores stalls).
template <int W, std::size_t... I>
Lanes<W> lanes_of_impl(const double* a, std::index_sequence<I...>) {
  return Lanes<W>::of(typename Lanes<W>::V{a[I]...});
}
template <int W>
Lanes<W> lanes_of(const double (&a)[W]) {
  return lanes_of_impl<W>(a, std::make_index_sequence<W>{});
}

/// a where on[i], else b: lane by lane, bit for bit.
template <int W>
Lanes<W> select(const bool (&on)[W], const Lanes<W>& a, const Lanes<W>& b) {
  Lanes<W> r = b;
  for (int i = 0; i < W; ++i)
    if (on[i]) r.set(i, a[i]);
  return r;
}

/// The lanes' width of a batch: double for W = 1 (the scalar code itself), else Lanes<W>.
template <int W>
struct LaneType {
  using type = Lanes<W>;
};
template <>
struct LaneType<1> {
  using type = double;
};
template <int W>
using LaneOf = typename LaneType<W>::type;

/// Lane i of a value (double: its only lane).
inline double lane(double x, int) { return x; }
template <int W>
double lane(const Lanes<W>& x, int i) {
  return x[i];
}
inline void set_lane(double& x, int, double v) { x = v; }
template <int W>
void set_lane(Lanes<W>& x, int i, double v) {
  x.set(i, v);
}

}  // namespace swingup

namespace Eigen {
// Enough of Eigen's scalar traits to hold lanes in fixed-size matrices (storage and
// element access; the lane kernels spell out their arithmetic).
template <int W>
struct NumTraits<swingup::Lanes<W>> : NumTraits<double> {
  using Real = swingup::Lanes<W>;
  using NonInteger = swingup::Lanes<W>;
  using Nested = swingup::Lanes<W>;
  using Literal = swingup::Lanes<W>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 0, ReadCost = W, AddCost = W, MulCost = W };
};
}  // namespace Eigen
