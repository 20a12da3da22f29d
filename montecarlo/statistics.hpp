#pragma once
// Small statistics for sweep summaries.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace swingup::mc {

/// Wilson score interval for k successes in n trials at 95 % (z = 1.96). Chosen over
/// Clopper-Pearson: close to nominal coverage without its conservatism, and defined at
/// k = 0 and k = n, where a nightly cell often sits.
inline std::pair<double, double> wilson95(long k, long n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4.0 * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

/// Percentile q in [0, 100] of the finite values, linear interpolation; NaN if none.
inline double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q / 100.0 * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double frac = pos - i;
  return i + 1 < v.size() ? v[i] + frac * (v[i + 1] - v[i]) : v[i];
}

}  // namespace swingup::mc
