#include "realaigym_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "gnuplot.hpp"
#include "html.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/files/gzip_file.hpp"

namespace swingup::report {

namespace {

const char* const kCategories[] = {"model", "velocity_noise", "torque_noise", "response", "delay", "perturbation"};
const char* const kTitles[] = {"model", "velocity noise", "torque noise", "response", "delay", "perturbation"};

struct Row {
  std::string name;
  double score[6];
  double overall;
  bool ours;
};

// Splits a CSV line, quotes honoured.
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  return out;
}

std::vector<Row> published(const std::string& path) {
  std::vector<Row> rows;
  if (path.empty()) return rows;
  std::string text;
  try {
    text = read_maybe_gzip(path);
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "", std::string("cannot be read: ") + e.what());
  }
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  for (int n = 2; std::getline(in, line); ++n) {
    const std::vector<std::string> f = fields(line);
    if (f.size() < 9) throw ConfigError(path, "line " + std::to_string(n), "has " + std::to_string(f.size()) + " fields; expected at least 9");
    Row r{f[0].substr(f[0].find('[') == 0 ? 1 : 0, f[0].find(']') == std::string::npos ? std::string::npos : f[0].find(']') - (f[0].find('[') == 0 ? 1 : 0)), {}, 0, false};
    for (int k = 0; k < 7; ++k) {
      char* end = nullptr;
      const double v = std::strtod(f[2 + k].c_str(), &end);
      if (end == f[2 + k].c_str() || *end != '\0' || !std::isfinite(v)) throw ConfigError(path, "line " + std::to_string(n), "field " + std::to_string(3 + k) + " is not a number");
      if (k < 6) r.score[k] = v / 100; else r.overall = v;
    }
    rows.push_back(r);
  }
  return rows;
}

void scores_table(Html& h, std::vector<Row> rows) {
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.overall > b.overall; });
  h.body << "<table><tr><th>controller</th>";
  for (const char* t : kTitles) h.body << "<th>" << t << "</th>";
  h.body << "<th>overall</th></tr>\n";
  for (const Row& r : rows) {
    h.body << (r.ours ? "<tr style='font-weight:bold'>" : "<tr>") << "<td>" << html_escape(r.name) << "</td>";
    for (double s : r.score) h.body << "<td>" << fmt(s, "%.3f") << "</td>";
    h.body << "<td>" << fmt(r.overall, "%.3f") << "</td></tr>\n";
  }
  h.body << "</table>\n";
}

// A category's runs: one row of cells per level (labelled: a model parameter's), green
// for a success.
void grid(Html& h, const nlohmann::json& given, const char* title) {
  h.body << "<h3>" << title << "</h3>\n<table class='grid' style='border-collapse:collapse'>";
  // Levels of one run each (response, delay, perturbation): one row of them.
  const bool singles = given.is_array() && std::all_of(given.begin(), given.end(), [](const nlohmann::json& l) { return l.size() == 1; });
  nlohmann::json row = nlohmann::json::array();
  if (singles)
    for (const nlohmann::json& l : given) row.push_back(l[0]);
  const nlohmann::json& levels = singles ? nlohmann::json::array({row}) : given;
  for (auto it = levels.begin(); it != levels.end(); ++it) {
    const nlohmann::json& l = *it;
    h.body << "<tr><td style='padding:0 6px 0 0;font-size:80%'>" << (levels.is_object() ? html_escape(it.key()) : "") << "</td>";
    for (const nlohmann::json& s : l)
      h.body << "<td style='width:9px;height:9px;padding:0;border:1px solid white;background:" << (s.get<bool>() ? "#2a9d4a" : "#d64545")
             << "'></td>";
    h.body << "</tr>";
  }
  h.body << "</table>\n";
}

}  // namespace

void realaigym_sections(Html& h, const nlohmann::json& result, const std::string& leaderboard) {
  std::vector<Row> rows = published(leaderboard);
  Row ours{"swingup: " + result.value("benchmark", std::string()) + " (" + result.value("controller", std::string()) + ", seed " +
               std::to_string(result.value("seed", 0ULL)) + ")",
           {}, num_at(result["scores"], "overall"), true};
  for (int k = 0; k < 6; ++k) ours.score[k] = num_at(result["scores"], kCategories[k]);
  rows.push_back(ours);
  h.section("scores", "RealAIGym robustness scores");
  h.body << "<p>" << html_escape(result.value("plant", std::string())) << ": " << result.value("runs", 0) << " runs; "
         << (leaderboard.empty() ? "no leaderboard given" : "beside the published leaderboard (" + html_escape(leaderboard) + ")")
         << ". A category's score is its share of successful runs, a level with repetitions passing when more than half of "
            "them succeed; the overall score is their mean (docs/realaigym.md).</p>\n";
  scores_table(h, rows);
  h.section("grids", "Runs");
  h.body << "<p>Green: a successful run. Noise: a row per level from the lowest, a cell per repetition; the model: a "
            "row per parameter, a cell per value from the lowest; response, delay, pulses: a cell per value or run.</p>\n";
  for (int k = 0; k < 6; ++k)
    if (k == 0 && result.contains("model_runs")) grid(h, result["model_runs"], kTitles[k]);  // a row per parameter
    else if (result.contains("successes") && result["successes"].contains(kCategories[k])) grid(h, result["successes"][kCategories[k]], kTitles[k]);
}

std::string realaigym_page(const nlohmann::json& result, const std::string& leaderboard) {
  Html h;
  realaigym_sections(h, result, leaderboard);
  return html_page("RealAIGym: " + result.value("benchmark", std::string()), h);
}

}  // namespace swingup::report
