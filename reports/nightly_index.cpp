// The index over a nightly folder: a line per night and the success-rate trend.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "bench_trend.hpp"
#include "gnuplot.hpp"
#include "html.hpp"
#include "nights.hpp"
#include "report.hpp"
#include "report_input.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/files/config_reader.hpp"

namespace swingup::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
struct Night {
  std::string date, revision, report_link;  ///< link empty: no report.html
  bool finished = false;                    ///< has a summary.json
  long trials = 0, ok = 0;
  std::map<std::string, std::pair<long, long>> by_pipeline;  ///< (successes, trials)
};

Night read_night(const fs::path& dir, const fs::path& out_dir) {
  Night n;
  n.date = dir.filename().string();
  if (fs::exists(dir / "report.html"))
    n.report_link = fs::weakly_canonical(dir / "report.html").lexically_relative(out_dir).generic_string();
  if (!fs::exists(dir / "summary.json")) return n;
  const json s = read_summary((dir / "summary.json").string());
  n.finished = true;
  n.revision = s.contains("git_revision") && s["git_revision"].is_string() ? s["git_revision"].get<std::string>() : "?";
  for (const json& c : s["cells"]) {
    auto& p = n.by_pipeline[c["pipeline"].get<std::string>()];
    p.first += c["successes"].get<long>();
    p.second += c["trials"].get<long>();
    n.ok += c["successes"].get<long>();
    n.trials += c["trials"].get<long>();
  }
  return n;
}

std::vector<Night> read_nights(const std::string& nights_dir, const std::string& out) {
  const std::vector<fs::path> dirs = night_dirs(nights_dir);
  const fs::path out_dir = fs::weakly_canonical(fs::absolute(out)).parent_path();
  std::vector<Night> nights;
  for (const fs::path& d : dirs) nights.push_back(read_night(d, out_dir));
  return nights;
}

std::string rate(const std::pair<long, long>& p) {
  return p.second ? fmt(100.0 * p.first / p.second, "%.1f %%") : "&ndash;";
}

void trend_figure(Html& h, const std::vector<Night>& nights, const std::vector<std::string>& pipes) {
  std::vector<Series> series;
  std::string plot = "plot ";
  for (size_t k = 0; k < pipes.size(); ++k) {
    Series s{pipes[k], {}};
    for (const Night& n : nights)
      if (n.by_pipeline.count(pipes[k]) && n.by_pipeline.at(pipes[k]).second)
        s.rows.push_back({epoch(n.date), static_cast<double>(n.by_pipeline.at(pipes[k]).first) / n.by_pipeline.at(pipes[k]).second});
    plot += std::string(k ? ", " : "") + "$" + std::to_string(k) + " u 1:2 w linespoints lw 2 pt 7 lc rgb '" + colour(k) +
            "' t " + gnuplot_quoted(pipes[k]);
    series.push_back(std::move(s));
  }
  const std::string first = nights.empty() ? "1970-01-01" : nights.front().date;
  h.figure(gnuplot_svg(date_axis(first, nights.empty() ? first : nights.back().date) +
                       "set ylabel 'success rate'\nset yrange [-0.02:1.02]",
                       plot, series, 640, 300),
           "success rate per pipeline, night by night", "data-x='date' data-y='rate'");
}

void nights_table(Html& h, const std::vector<Night>& nights, const std::vector<std::string>& pipes) {
  h.body << "<table><tr><th>night</th><th>git revision</th><th>trials</th><th>stabilised</th>";
  for (const std::string& p : pipes) h.body << "<th>" << html_escape(p) << "</th>";
  h.body << "</tr>\n";
  for (auto it = nights.rbegin(); it != nights.rend(); ++it) {
    const Night& n = *it;
    const std::string date = n.report_link.empty() ? html_escape(n.date)
                                                   : "<a href='" + html_escape(n.report_link) + "'>" + html_escape(n.date) + "</a>";
    h.body << "<tr><td>" << date << "</td>";
    if (!n.finished) {
      h.body << "<td colspan='" << 3 + pipes.size() << "'>unfinished (no summary.json)</td></tr>\n";
      continue;
    }
    h.body << "<td><code>" << html_escape(n.revision) << "</code></td><td class='n'>" << n.trials << "</td><td class='n'>"
           << rate({n.ok, n.trials}) << "</td>";
    for (const std::string& p : pipes)
      h.body << "<td class='n'>" << (n.by_pipeline.count(p) ? rate(n.by_pipeline.at(p)) : "&ndash;") << "</td>";
    h.body << "</tr>\n";
  }
  h.body << "</table>\n";
}
}  // namespace

void write_nightly_index(const std::string& nights_dir, const std::string& out, size_t bench_nights) {
  const std::vector<Night> nights = read_nights(nights_dir, out);
  const std::vector<BenchNight> bench = read_bench_nights(nights_dir, "", bench_nights);
  std::vector<std::string> pipes;
  for (const Night& n : nights)
    for (const auto& [p, v] : n.by_pipeline)
      if (std::find(pipes.begin(), pipes.end(), p) == pipes.end()) pipes.push_back(p);
  Html h;
  h.section("nights", "Nights");
  h.body << "<p>" << nights.size() << " nights in <code>" << html_escape(nights_dir)
         << "</code>, newest first; the date links the night's report. Success rates over all of the night's cells.</p>\n";
  nights_table(h, nights, pipes);
  h.section("trend", "Success rate per pipeline");
  if (std::none_of(nights.begin(), nights.end(), [](const Night& n) { return n.finished; }))
    h.body << "<p>No finished night yet.</p>\n";
  else
    trend_figure(h, nights, pipes);
  bench_section(h, bench, bench_nights, SlowdownCriterion{});
  write_file_atomically(out, html_page("swingup nightly index", h));
}

}  // namespace swingup::report
