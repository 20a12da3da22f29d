#pragma once
// Figures for reports, drawn by gnuplot (Debian's gnuplot-nox) as inline SVG.
#include <string>
#include <vector>

namespace swingup::report {

/// One data series: columns of numbers, written to a data file for gnuplot.
struct Series {
  std::string title;
  std::vector<std::vector<double>> rows;
};

/// Runs a gnuplot script with the SVG terminal; `$0`, `$1`, ... in `plot` stand for the
/// data files of `series` in order. Returns the SVG text (throws on failure).
std::string gnuplot_svg(const std::string& setup, const std::string& plot, const std::vector<Series>& series,
                        int width = 640, int height = 360);

/// The same picture in fewer bytes: white space squeezed, empty groups and unused
/// definitions dropped, paths in relative tenths of a pixel.
std::string compact_svg(const std::string& svg);

/// Escapes text for HTML.
std::string html_escape(const std::string& s);
/// `s` as a single-quoted gnuplot string that prints as written: names from configs
/// ("case2@ekf-4096") would otherwise be read as enhanced-text markup (@ _ ^ { } & ~).
std::string gnuplot_quoted(const std::string& s);

}  // namespace swingup::report
