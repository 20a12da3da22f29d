#pragma once
// The nightly report: one self-contained HTML file (inline SVG figures drawn by
// gnuplot, no external fetches) from a sweep directory, optionally compared with a
// baseline sweep (the previous night); and an index page over the nights.
#include <string>

#include <nlohmann/json.hpp>

namespace swingup::report {

struct ReportOptions {
  std::string sweep_dir;
  std::string baseline_dir;  ///< empty: no trend section
  std::string out;           ///< HTML file, written atomically
  bool examples = true;      ///< simulate the nominal runs for the example figures
  size_t bench_nights = 14;  ///< nights in the benchmark trend (when sweep_dir has a bench.json)
};

/// Cells whose success rate moved beyond their intervals between baseline and now:
/// the 95 % intervals do not overlap. Returns one object per common cell with "moved".
nlohmann::json compare_with_baseline(const nlohmann::json& now, const nlohmann::json& baseline);

/// Throws ConfigError naming the file and key on bad input; writes nothing then.
void write_report(const ReportOptions& o);

/// The index of a nightly folder (NIGHTS/YYYY-MM-DD/summary.json, as scripts/nightly.sh
/// lays them out): a line per night with its revision, trials and success rate per
/// pipeline, linking the night's report, the success-rate trend per pipeline, and the
/// benchmarks of the last `bench_nights` nights that have a bench.json.
void write_nightly_index(const std::string& nights_dir, const std::string& out, size_t bench_nights = 14);

}  // namespace swingup::report
