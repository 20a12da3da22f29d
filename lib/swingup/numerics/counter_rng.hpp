#pragma once
// Counter-based random numbers (Random123's Philox4x64): a draw is a pure function of
// (key, counter), so a trial's randomness does not depend on which thread, process or
// machine runs it, nor on what ran before.
#include <Random123/philox.h>

#include <cmath>
#include <cstdint>

#include "swingup/numerics/vector_math.hpp"

namespace swingup {

struct CounterRng {
  std::uint64_t key0 = 0, key1 = 0;

  /// Four independent 64-bit words for counter (a, b).
  r123::Philox4x64::ctr_type words(std::uint64_t a, std::uint64_t b) const {
    r123::Philox4x64 philox;
    r123::Philox4x64::ctr_type c = {{a, b, 0, 0}};
    r123::Philox4x64::key_type k = {{key0, key1}};
    return philox(c, k);
  }
  /// Uniform in (0, 1) from one word (53 bits, never 0 or 1).
  static double to_unit(std::uint64_t w) { return (static_cast<double>(w >> 11) + 0.5) * 0x1.0p-53; }
  double uniform(std::uint64_t a, std::uint64_t b) const { return to_unit(words(a, b)[0]); }
  /// Uniform in [-1, 1).
  double symmetric(std::uint64_t a, std::uint64_t b) const { return 2.0 * uniform(a, b) - 1.0; }
  /// Standard normal (Box-Muller on two words of the same counter).
  double normal(std::uint64_t a, std::uint64_t b) const {
    const auto w = words(a, b);
    return box_muller(w[0], w[1]);
  }
  /// Standard normal truncated to [-limit, limit] (limit >= 1) by rejection: the first
  /// candidate is normal(a, b), the next the same counter's other two words, then those
  /// of counters (a, b + k 2^32). A pure function of (key, a, b) like every draw here;
  /// within the limit it equals normal(a, b).
  double normal_within(std::uint64_t a, std::uint64_t b, double limit) const {
    for (std::uint64_t k = 0; k < 64; ++k) {  // each candidate misses with p < 0.32
      const auto w = words(a, b + (k << 32));
      for (int h = 0; h < 4; h += 2) {
        const double z = box_muller(w[h], w[h + 1]);
        if (std::abs(z) <= limit) return z;
      }
    }
    return 0.0;
  }
  /// Standard normals for the counters (a, b[i]), i < n <= 4: normal(a, b[i])'s
  /// Box-Muller with its log and cos on four-lane kernels (vector_math.hpp), so within a
  /// few ulp of normal(a, b[i]), not bitwise; each a pure function of (key, a, b[i]),
  /// whatever n and its neighbours. The measurement noise's draws: several a sample.
  void normals(std::uint64_t a, const std::uint64_t* b, int n, double* z) const {
    double u[4] = {1.0, 1.0, 1.0, 1.0}, w[4] = {0.0, 0.0, 0.0, 0.0};
    for (int i = 0; i < n; ++i) {
      const auto r = words(a, b[i]);
      u[i] = to_unit(r[0]);
      w[i] = kTwoPi * to_unit(r[1]);
    }
    const LogCos4 lc = log_cos4(u[0], u[1], u[2], u[3], w[0], w[1], w[2], w[3]);
    for (int i = 0; i < n; ++i) z[i] = box_muller_of(lc.log.v[i], lc.cos.v[i]);
  }
  static constexpr double kTwoPi = 6.28318530717958647692;
  static double box_muller(std::uint64_t u, std::uint64_t v) {
    return box_muller_of(std::log(to_unit(u)), std::cos(kTwoPi * to_unit(v)));
  }
  /// Box-Muller's normal from log(u) and cos(2 pi v): one formula for normal and normals.
  static double box_muller_of(double log_u, double cos_w) { return std::sqrt(-2.0 * log_u) * cos_w; }
};

}  // namespace swingup
