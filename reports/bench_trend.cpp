#include "bench_trend.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "gnuplot.hpp"
#include "statistics.hpp"
#include "nights.hpp"
#include "swingup/files/config_reader.hpp"

namespace swingup::report {

namespace fs = std::filesystem;

BenchNight read_bench_night(const std::string& date, const std::string& path) {
  try {
    return {date, read_bench_json(path), ""};
  } catch (const ConfigError& e) {
    return {date, BenchRun{path, {}}, e.what()};
  }
}

std::vector<BenchNight> read_bench_nights(const std::string& nights_dir, const std::string& until, size_t shown) {
  std::vector<fs::path> with_bench;
  for (const fs::path& d : night_dirs(nights_dir))
    if ((until.empty() || d.filename().string() <= until) && fs::exists(d / "bench.json")) with_bench.push_back(d);
  // Only the nights on the page (and the one before) are read: an old bad file is not in the way.
  const size_t from = with_bench.size() > shown + 1 ? with_bench.size() - shown - 1 : 0;
  std::vector<BenchNight> nights;
  for (size_t k = from; k < with_bench.size(); ++k)
    nights.push_back(read_bench_night(with_bench[k].filename().string(), (with_bench[k] / "bench.json").string()));
  return nights;
}

namespace {
// One benchmark across the nights shown: times in seconds.
struct Point {
  double t, median, lo, hi;
  bool flagged;
};
struct Trend {
  std::string name;
  std::vector<Point> points;
  std::vector<std::string> flagged;  ///< dates of the nights called a slow-down
  bool in_latest = false, compared = false;
  BenchComparison latest;  ///< the latest night against the one before (if compared)
};

// The first and third quartiles: the band of a night. Min to max would show the
// machine's worst moments, not the benchmark.
std::pair<double, double> quartiles(const std::vector<double>& v) { return {mc::percentile(v, 25), mc::percentile(v, 75)}; }

Trend& trend_of(std::vector<Trend>& trends, const std::string& name) {
  for (Trend& t : trends)
    if (t.name == name) return t;
  trends.emplace_back();
  trends.back().name = name;
  return trends.back();
}

// nights[k] against nights[k - 1] for every k shown; the latest night's benchmarks first.
std::vector<Trend> build_trends(const std::vector<BenchNight>& nights, size_t first, const SlowdownCriterion& c) {
  std::vector<Trend> trends;
  for (const BenchSamples& b : nights.back().run.benchmarks) trend_of(trends, b.name).in_latest = true;
  for (size_t k = first; k < nights.size(); ++k) {
    std::map<std::string, BenchComparison> cmp;
    if (k > 0)
      for (const BenchComparison& r : compare_runs(nights[k - 1].run, nights[k].run, c)) cmp[r.name] = r;
    for (const BenchSamples& b : nights[k].run.benchmarks) {
      Trend& t = trend_of(trends, b.name);
      const double f = seconds_per_unit(b.time_unit);
      const auto [lo, hi] = quartiles(b.real_time);
      const auto it = cmp.find(b.name);
      const bool flagged = it != cmp.end() && it->second.slowdown;
      // Outside a nightly folder the runs are numbered instead of dated.
      const double x = is_night_name(nights[k].date) ? epoch(nights[k].date) : static_cast<double>(k - first);
      t.points.push_back({x, f * median(b.real_time), f * lo, f * hi, flagged});
      if (flagged) t.flagged.push_back(nights[k].date);
      if (k + 1 == nights.size() && it != cmp.end()) {
        t.compared = true;
        t.latest = it->second;
      }
    }
  }
  return trends;
}

// A unit in which the value reads between 1 and 1000.
std::pair<std::string, double> display_unit(double seconds) {
  if (seconds < 1e-6) return {"ns", 1e9};
  if (seconds < 1e-3) return {"us", 1e6};
  if (seconds < 1) return {"ms", 1e3};
  return {"s", 1};
}

std::string verdict(const Trend& t, const SlowdownCriterion& c) {
  if (!t.in_latest) return "absent from the latest night";
  if (!t.compared) return "not in the previous night (or another time unit)";
  if (!t.latest.trusted) return "not judged: fewer than " + std::to_string(SlowdownCriterion::kMinRepetitions) + " repetitions";
  if (t.latest.slowdown) return "<b>slow-down</b>";
  return t.latest.p < c.alpha && t.latest.change < -c.threshold ? "faster" : "no change beyond the criterion";
}

void trend_row(Html& h, const Trend& t, const SlowdownCriterion& c) {
  const Point* last = t.in_latest ? &t.points.back() : nullptr;
  const auto [unit, scale] = display_unit(last ? last->median : t.points.back().median);
  h.body << "<tr" << (t.in_latest && t.compared && t.latest.slowdown ? " class='moved'" : "") << "><td><code>"
         << html_escape(t.name) << "</code></td><td class='n'>" << (last ? fmt(scale * last->median, "%.4g") + " " + unit : "&ndash;")
         << "</td>";
  if (t.in_latest && t.compared)
    h.body << "<td class='n'>" << fmt(t.latest.new_median / t.latest.old_median, "%.3f") << "</td><td class='n'>"
           << fmt(100 * t.latest.change, "%+.1f %%") << "</td><td class='n'>" << fmt(t.latest.p, "%.4f") << "</td>";
  else
    h.body << "<td class='n'>&ndash;</td><td class='n'>&ndash;</td><td class='n'>&ndash;</td>";
  std::string flagged;
  for (const std::string& d : t.flagged) flagged += (flagged.empty() ? "" : ", ") + d;
  h.body << "<td>" << verdict(t, c) << "</td><td>" << (flagged.empty() ? "none" : flagged) << "</td></tr>\n";
}

// The x axis: dates, or run numbers when the runs are not nights of a nightly folder.
std::string x_axis(const std::vector<BenchNight>& nights, size_t first) {
  for (size_t k = first; k < nights.size(); ++k)
    if (!is_night_name(nights[k].date)) return "set xlabel 'run'\nset xtics 1\nset offsets 0.5, 0.5, 0, 0\n";
  return date_axis(nights[first].date, nights.back().date, 4);
}

void trend_figure(Html& h, const Trend& t, const std::string& axis) {
  const auto [unit, scale] = display_unit(t.points.back().median);
  Series all{"median", {}}, flagged{"slow-down", {}};
  double lo = INFINITY, hi = -INFINITY;
  for (const Point& p : t.points) {
    all.rows.push_back({p.t, scale * p.median, scale * p.lo, scale * p.hi});
    if (p.flagged) flagged.rows.push_back({p.t, scale * p.median});
    lo = std::min(lo, scale * p.lo);
    hi = std::max(hi, scale * p.hi);
  }
  // At least +-10 % around the middle: noise of a percent stays flat, a step of 20 % shows.
  const double mid = 0.5 * (lo + hi), half = std::max(0.55 * (hi - lo), 0.1 * mid);
  const std::string range = "set yrange [" + fmt(std::max(0.0, mid - half), "%.6g") + ":" + fmt(mid + half, "%.6g") + "]\n";
  std::string plot = "plot $0 u 1:3:4 w filledcurves lc rgb '" + colour(0) + "' fs transparent solid 0.2 notitle, "
                     "$0 u 1:2 w linespoints lw 2 pt 7 ps 0.6 lc rgb '" + colour(0) + "' notitle";
  if (!flagged.rows.empty()) plot += ", $1 u 1:2 w points pt 6 ps 2 lw 2 lc rgb '" + colour(1) + "' notitle";
  const bool dated = axis.find("xdata time") != std::string::npos;
  h.figure(gnuplot_svg(axis + "set key off\nset rmargin 7\nset ylabel 'time [" + unit + "]'\n" + range, plot,
                       {all, flagged}, 380, 230),
           "<code>" + html_escape(t.name) + "</code>", dated ? "data-x='date' data-y='time'" : "data-y='time'");
}
}  // namespace

void bench_section(Html& h, const std::vector<BenchNight>& all, size_t shown, const SlowdownCriterion& c) {
  h.section("benchmarks", "Benchmarks");
  std::vector<BenchNight> nights;
  for (const BenchNight& n : all)
    if (n.damage.empty()) nights.push_back(n);
    else
      h.body << "<p class='warning'>The benchmarks of " << html_escape(n.date) << " are missing from this section: "
             << html_escape(n.damage) << "</p>\n";
  if (nights.empty()) {
    if (all.empty())
      h.body << "<p>No night with a <code>bench.json</code> yet (<code>scripts/nightly.sh</code> runs the benchmarks "
                "unless given <code>--no-bench</code>).</p>\n";
    return;
  }
  const size_t first = nights.size() > shown ? nights.size() - shown : 0;
  const std::vector<Trend> trends = build_trends(nights, first, c);
  const std::string& latest = nights.back().date;
  std::vector<std::string> slow;
  for (const Trend& t : trends)
    if (t.in_latest && t.compared && t.latest.slowdown) slow.push_back(t.name);
  h.body << "<p class='headline'>" << html_escape(latest);
  if (nights.size() < 2)
    h.body << ": the first night with benchmarks, nothing to compare with.</p>\n";
  else
    h.body << " against " << html_escape(nights[nights.size() - 2].date) << ": " << slow.size() << " slow-down"
           << (slow.size() == 1 ? "" : "s") << "</p>\n";
  h.body << "<p>" << nights.size() - first << " nights with a <code>bench.json</code> (nights without are skipped), "
         << "each compared with the one before by the criterion of <code>scripts/bench-compare.sh</code>: a slow-down "
            "when both have at least " << SlowdownCriterion::kMinRepetitions << " repetitions, the two-sided "
            "Mann-Whitney U test of the real times gives p &lt; " << fmt(c.alpha, "%g") << " and the median of the "
            "paired relative changes exceeds " << fmt(100 * c.threshold, "%g") << " %. Ratio: latest median over the "
            "previous night's. Figures: median real time per night, the band spans the middle half of the repetitions "
            "(first to third quartile), "
            "a red ring marks a night called a slow-down.</p>\n";
  h.body << "<table><tr><th>benchmark</th><th>latest median</th><th>ratio to previous</th><th>change (paired)</th>"
            "<th>U test p</th><th>latest night</th><th>slow-down nights shown</th></tr>\n";
  for (const Trend& t : trends) trend_row(h, t, c);
  h.body << "</table>\n<div class='row'>\n";
  const std::string axis = x_axis(nights, first);
  for (const Trend& t : trends) trend_figure(h, t, axis);
  h.body << "</div>\n";
}

}  // namespace swingup::report
