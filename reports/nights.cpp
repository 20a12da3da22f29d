#include "nights.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <regex>

#include "swingup/files/config_reader.hpp"

namespace swingup::report {

namespace fs = std::filesystem;

bool is_night_name(const std::string& name) {
  static const std::regex date(R"(\d{4}-\d{2}-\d{2})");
  return std::regex_match(name, date);
}

std::vector<fs::path> night_dirs(const std::string& nights_dir) {
  if (!fs::is_directory(nights_dir)) throw ConfigError(nights_dir, "", "is not a directory");
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(nights_dir))
    if (e.is_directory() && is_night_name(e.path().filename().string())) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

double epoch(const std::string& date) {
  std::tm tm{};
  tm.tm_year = std::stoi(date.substr(0, 4)) - 1900;
  tm.tm_mon = std::stoi(date.substr(5, 2)) - 1;
  tm.tm_mday = std::stoi(date.substr(8, 2));
  return static_cast<double>(timegm(&tm));
}

std::string date_axis(const std::string& first, const std::string& last, int max_ticks) {
  const double t0 = epoch(first), t1 = epoch(last), days = (t1 - t0) / 86400;
  const int step = 86400 * std::max(1, static_cast<int>(std::ceil(days / max_ticks)));
  // The range is fixed and the ticks start at the first night: autoscaling would widen
  // the axis to whole ticks, days before the first night and after the last.
  char range[96];
  std::snprintf(range, sizeof range, "set xrange [%.0f:%.0f]\nset xtics %.0f, %d", t0 - 43200, t1 + 43200, t0, step);
  return "set xdata time\nset timefmt '%s'\nset format x '%Y-%m-%d'\n" + std::string(range) +
         " rotate by -30 font ',9'\n";
}

}  // namespace swingup::report
