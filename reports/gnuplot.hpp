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

/// Ticks for a log axis over [lo, hi]: 1, 2, 5 x 10^n; the decades alone when those are
/// more than four and two or more decades are in range (every other one past six, every
/// third past twelve ...: at most six); every m x 10^n (m = 1..9, thinned alike) when fewer
/// than two of 1, 2, 5 are; else the range's ends to two
/// digits. Empty when not even two fit. A range shorter than a decade or two would
/// otherwise get one tick or none (gnuplot's own log ticks are the decades).
std::vector<double> log_axis_ticks(double lo, double hi);

/// Values beyond this magnitude are drawn as missing (and left out of ranges).
inline constexpr double kMaxPlotted = 1e300;

/// Escapes text for HTML.
std::string html_escape(const std::string& s);
/// `s` as a single-quoted gnuplot string that prints as written: names from configs
/// ("case2@ekf-4096") would otherwise be read as enhanced-text markup (@ _ ^ { } & ~).
std::string gnuplot_quoted(const std::string& s);

}  // namespace swingup::report
