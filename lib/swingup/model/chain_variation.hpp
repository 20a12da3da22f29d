#pragma once
// Perturbed chains (docs/plants.md, 'Sweeps' and 'TVLQR'): a chain's parameters varied
// by relative factors and added friction, and the seeded draw of trial k with every mass,
// length and inertia off by a uniform factor in [1 - spread, 1 + spread]. The flights,
// the sweeps and the robust nominals draw their plants here.
#include <array>
#include <cstdint>

#include "swingup/model/chain.hpp"
#include "swingup/numerics/counter_rng.hpp"

namespace swingup {

/// A perturbed chain: relative factors on each link's mass, length (its centre of mass
/// moves with it), centre-of-mass distance and own inertia (about its centre of mass:
/// with a pivot inertia, the m r^2 part follows m and r), friction added on each joint,
/// gravity scaled. The identity leaves the plant as it is.
struct ChainVariation {
  std::array<double, 4> mass{1, 1, 1, 1}, length{1, 1, 1, 1}, com{1, 1, 1, 1}, inertia{1, 1, 1, 1};
  std::array<double, 4> viscous{}, coulomb{};  ///< added [N m s/rad], [N m]
  double gravity = 1;
};

/// Throws InvalidParameter (model/chain.hpp) when the varied plant is not a valid one.
template <int N>
ChainParams<N> varied_chain(const ChainParams<N>& p, const ChainVariation& v) {
  ChainParams<N> q = p;
  for (int i = 0; i < N; ++i) {
    q.m(i) *= v.mass[i], q.L(i) *= v.length[i], q.r(i) *= v.length[i] * v.com[i];
    if (q.inertia_about == InertiaAbout::Pivot)  // the link's own inertia moves; its m r^2 with m and r
      q.I(i) = v.inertia[i] * (p.I(i) - p.m(i) * p.r(i) * p.r(i)) + q.m(i) * q.r(i) * q.r(i);
    else
      q.I(i) *= v.inertia[i];
    q.viscous(i) += v.viscous[i], q.coulomb(i) += v.coulomb[i];
  }
  q.g *= v.gravity;
  validate(q);
  return q;
}

/// The plant of trial `trial` with every mass, length and inertia off by a seeded uniform
/// factor in [1 - spread, 1 + spread] (trial-keyed streams); validated.
template <int N>
ChainParams<N> perturbed_chain(const ChainParams<N>& p, double spread, std::uint64_t seed, std::uint64_t trial) {
  const CounterRng rng{seed, 0x666c6967ULL};  // "flig"
  ChainVariation v;
  for (int i = 0; i < N; ++i) {  // streams 3 i + {0, 1, 2}: mass, length, inertia of link i
    v.mass[i] = 1 + spread * rng.symmetric(trial, 3 * i), v.length[i] = 1 + spread * rng.symmetric(trial, 3 * i + 1);
    v.inertia[i] = 1 + spread * rng.symmetric(trial, 3 * i + 2);
  }
  return varied_chain(p, v);
}

}  // namespace swingup
