#pragma once
// Data reduced to what a figure can show: a curve keeps about one point per pixel
// column, a distribution is evaluated on a fixed grid. Pages stay small whatever the
// run length or the number of trials.
#include <cstddef>
#include <vector>

namespace swingup::report {

using Rows = std::vector<std::vector<double>>;

/// (x, y) reduced to `buckets` equal spans of x, each kept as its minimum and its
/// maximum y in time order, so spikes survive. NaN y values break the curve (a row
/// of NaN where a bucket holds none).
Rows decimate_minmax(const std::vector<double>& x, const std::vector<double>& y, std::size_t buckets);

/// Empirical distribution of `v` on `points` grid values spanning [lo, hi]
/// (logarithmically spaced when `logx`): rows (x, fraction of v <= x), for "with
/// steps", keeping only the grid points where the fraction changes and the last.
Rows ecdf_on_grid(std::vector<double> v, double lo, double hi, bool logx, int points);

}  // namespace swingup::report
