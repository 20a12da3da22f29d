#include "plot_data.hpp"

#include <algorithm>
#include <cmath>

namespace swingup::report {

Rows decimate_minmax(const std::vector<double>& x, const std::vector<double>& y, size_t buckets) {
  Rows out;
  const size_t n = std::min(x.size(), y.size());
  if (n == 0) return out;
  if (n <= 2 * buckets) {
    for (size_t i = 0; i < n; ++i) out.push_back({x[i], y[i]});
    return out;
  }
  const double x0 = x.front(), span = std::max(x.back() - x0, 1e-300);
  size_t i = 0;
  for (size_t b = 0; b < buckets && i < n; ++b) {
    const double end = x0 + span * (b + 1) / buckets;
    size_t lo = n, hi = n;
    for (; i < n && (x[i] <= end || b + 1 == buckets); ++i) {
      if (!std::isfinite(y[i])) continue;
      if (lo == n || y[i] < y[lo]) lo = i;
      if (hi == n || y[i] > y[hi]) hi = i;
    }
    if (lo == n) {
      out.push_back({end, NAN});
      continue;
    }
    const size_t first = std::min(lo, hi), second = std::max(lo, hi);
    out.push_back({x[first], y[first]});
    if (second != first) out.push_back({x[second], y[second]});
  }
  return out;
}

Rows ecdf_on_grid(std::vector<double> v, double lo, double hi, bool logx, int points) {
  Rows out;
  if (v.empty() || points < 2) return out;
  std::sort(v.begin(), v.end());
  for (int k = 0; k < points; ++k) {
    const double f = static_cast<double>(k) / (points - 1);
    const double x = logx ? lo * std::pow(hi / lo, f) : lo + (hi - lo) * f;
    const double y = static_cast<double>(std::upper_bound(v.begin(), v.end(), x) - v.begin()) / v.size();
    // Drawn as steps, a grid point where the fraction does not change adds nothing.
    if (out.empty() || y != out.back()[1] || k + 1 == points) out.push_back({x, y});
  }
  return out;
}

}  // namespace swingup::report
