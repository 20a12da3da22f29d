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
  std::error_code ec;
  if (!fs::is_directory(nights_dir, ec)) throw ConfigError(nights_dir, "", ec ? "cannot be read: " + ec.message() : "is not a directory");
  std::vector<fs::path> dirs;
  // Every file system error is the folder's (a link loop, a night that cannot be read):
  // exit 2 naming it, never an exception from <filesystem>.
  fs::directory_iterator it(nights_dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!is_night_name(name)) continue;
    const bool dir = it->is_directory(ec);
    if (ec == std::errc::no_such_file_or_directory) {  // a dangling link: no night
      ec.clear();
      continue;
    }
    if (ec) throw ConfigError(it->path().string(), "", "cannot be read: " + ec.message());
    if (dir) dirs.push_back(it->path());
  }
  if (ec) throw ConfigError(nights_dir, "", "cannot be read: " + ec.message());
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
  const double step = 86400 * std::max(1.0, std::ceil(days / max_ticks));  // nights centuries apart too
  // The range is fixed and the ticks start at the first night: autoscaling would widen
  // the axis to whole ticks, days before the first night and after the last.
  char range[96];
  std::snprintf(range, sizeof range, "set xrange [%.0f:%.0f]\nset xtics %.0f, %.0f", t0 - 43200, t1 + 43200, t0, step);
  return "set xdata time\nset timefmt '%s'\nset format x '%Y-%m-%d'\n" + std::string(range) +
         " rotate by -30 font ',9'\n";
}

}  // namespace swingup::report
