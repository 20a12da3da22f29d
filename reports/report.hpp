#pragma once
// The nightly report: one self-contained HTML file (inline SVG figures drawn by
// gnuplot, no external fetches) from a sweep directory, optionally compared with a
// baseline sweep (the previous night).
#include <string>

#include <nlohmann/json.hpp>

namespace swingup::report {

struct ReportOptions {
  std::string sweep_dir;
  std::string baseline_dir;  ///< empty: no trend section
  std::string out;           ///< HTML file, written atomically
  bool examples = true;      ///< simulate the nominal runs for the example figures
};

/// Cells whose success rate moved beyond their intervals between baseline and now:
/// the 95 % intervals do not overlap. Returns one object per common cell with "moved".
nlohmann::json compare_with_baseline(const nlohmann::json& now, const nlohmann::json& baseline);

void write_report(const ReportOptions& o);

}  // namespace swingup::report
