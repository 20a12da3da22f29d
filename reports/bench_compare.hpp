#pragma once
// Google Benchmark JSON (scripts/bench.sh) read with checks, and the one slow-down
// criterion of the project, used by `swingup bench-compare` (so by
// scripts/bench-compare.sh) and by the benchmark trend of the nightly pages.
//
// The criterion is compare.py's (Google Benchmark's tools, Debian's libbenchmark-tools),
// re-implemented so that neither the report nor the script needs python and scipy:
//   - the repetitions of a benchmark are its rows with run_type "iteration", paired by
//     order; benchmarks are matched by name and must keep their time unit;
//   - change = median over the pairs of (new - old) / |old| of real_time;
//   - p = the two-sided Mann-Whitney U test of the real times, as scipy's mannwhitneyu
//     computes it for more than 8 samples a side: normal approximation with the tie
//     correction and the continuity correction;
//   - a slow-down: at least 9 repetitions in both runs, p < alpha and change > threshold
//     (alpha 0.05, threshold 0.05 by default).
// tests/cli/bench_criterion_vs_compare_py.sh checks p and change against compare.py.
#include <string>
#include <vector>

namespace swingup::report {

/// One benchmark of a run: its repetitions' times, in the file's time unit.
struct BenchSamples {
  std::string name, time_unit;
  std::vector<double> real_time, cpu_time;
};

struct BenchRun {
  std::string file;
  std::vector<BenchSamples> benchmarks;  ///< in the file's order (first appearance)
  const BenchSamples* find(const std::string& name) const;
};

/// Reads a Google Benchmark JSON file. A missing file, bad JSON, or a row without the
/// keys the criterion reads (name, run_type; for iterations real_time, cpu_time and a
/// known time_unit) is a ConfigError naming the file and the key ("benchmarks[3].real_time").
/// Google Benchmark's own non-JSON numbers are read as null (benchmark_json_text).
BenchRun read_bench_json(const std::string& path);

/// Google Benchmark's JSON output made JSON: its writer prints a non-finite double as a
/// bare NaN, -NaN, Infinity or -Infinity (with --benchmark_repetitions, the coefficient of
/// variation of a counter that is 0 in every repetition is 0/0). Those tokens, outside
/// strings, become null; everything else is left byte for byte.
std::string benchmark_json_text(const std::string& text);

/// Seconds per unit of a Google Benchmark time unit ("ns", "us", "ms", "s"); 0 if unknown.
double seconds_per_unit(const std::string& unit);

/// Two-sided Mann-Whitney U test p-value, normal approximation with tie and continuity
/// corrections (scipy.stats.mannwhitneyu's "asymptotic"); 1 when either side is empty.
double mann_whitney_p(const std::vector<double>& x, const std::vector<double>& y);

/// The median (mean of the two middle values for an even count); NaN when empty.
double median(std::vector<double> v);

struct SlowdownCriterion {
  double alpha = 0.05, threshold = 0.05;
  static constexpr size_t kMinRepetitions = 9;  ///< compare.py's UTEST_OPTIMAL_REPETITIONS
};

struct BenchComparison {
  std::string name, time_unit;
  size_t old_repetitions = 0, new_repetitions = 0;
  double old_median = 0, new_median = 0;  ///< real time, in time_unit
  double change = 0;                       ///< compare.py's median pairwise relative change
  double p = 1;                            ///< U test of the real times (1 below 2 repetitions)
  bool trusted = false;                    ///< both runs have kMinRepetitions or more
  bool slowdown = false;
};

/// Every benchmark of both runs with the same time unit in both, in old's order (as compare.py).
std::vector<BenchComparison> compare_runs(const BenchRun& old, const BenchRun& now, const SlowdownCriterion& c);

}  // namespace swingup::report
