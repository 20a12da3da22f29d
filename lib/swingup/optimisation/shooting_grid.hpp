#pragma once
// What every shooting solve does around the transcription (multiple_shooting.hpp),
// generic over the plant: move a solution onto another grid, perturb a guess's inputs
// by a seeded smooth signal, snap a free final time to whole control samples.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "swingup/numerics/counter_rng.hpp"
#include "swingup/numerics/rk4.hpp"
#include "swingup/trajectory/samples.hpp"

namespace swingup::collocation {

/// `s` on a grid of n samples over [0, T], time scaled by T / s.T: each state flown
/// (RK4, the transcription's method) from the sample boundary before it under that
/// sample's input (a linear interpolation between the boundaries is a poor start: the
/// passive links accelerate at hundreds of rad/s^2), each input taken at its sample's
/// midpoint; the boundary states kept exact.
template <int NX, class F>
Samples<NX> regrid(const F& f, const Samples<NX>& s, int n, double T, int steps) {
  Samples<NX> r;
  r.T = T;
  const int N = s.samples();
  const double h = s.T / N;
  for (int k = 0; k <= n; ++k) {
    const double at = static_cast<double>(k) * N / n;
    const int i = std::min(static_cast<int>(at), N - 1);
    Eigen::Matrix<double, NX, 1> x = s.x[i];
    if (at > i) rk4::integrate<NX>(f, x, s.u[i], (at - i) * h / steps, steps);
    r.x.push_back(x);
  }
  for (int k = 0; k < n; ++k) r.u.push_back(s.u[std::min(static_cast<int>((k + 0.5) * N / n), N - 1)]);
  r.x.front() = s.x.front();
  r.x.back() = s.x.back();
  return r;
}

/// Adds sum_m a_m sin((m + 1) pi t / T), |a_m| <= amplitude drawn from `seed`, to the
/// inputs: a deterministic restart of the same problem from another start.
template <int NX>
void perturb_inputs(Samples<NX>& guess, unsigned long long seed, double amplitude) {
  const CounterRng rng{seed, 0x636f6c6cULL};  // the second key word names this stream
  double a[8];
  for (int m = 0; m < 8; ++m) a[m] = amplitude * rng.symmetric(static_cast<std::uint64_t>(m), 0);
  const int N = guess.samples();
  for (int j = 0; j < N; ++j) {
    const double t = (j + 0.5) / N;
    for (int m = 0; m < 8; ++m) guess.u[j] += a[m] * std::sin((m + 1) * 3.14159265358979323846 * t);
  }
}

/// The whole number of samples of 1 / rate_hz nearest T that lies in [T_min, T_max].
inline int snapped_samples(double T, double rate_hz, double T_min, double T_max) {
  const double dt = 1.0 / rate_hz;
  int n = static_cast<int>(std::lround(T / dt));
  if (n * dt < T_min - 1e-12) ++n;
  if (n * dt > T_max + 1e-12) --n;
  return n;
}

}  // namespace swingup::collocation
