#include "nights.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <regex>

#include "swingup/io/config_reader.hpp"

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
  const double days = (epoch(last) - epoch(first)) / 86400;
  const std::string step = std::to_string(86400 * std::max(1, static_cast<int>(std::ceil(days / max_ticks))));
  return "set xdata time\nset timefmt '%s'\nset format x '%Y-%m-%d'\nset xtics " + step +
         " rotate by -30 font ',9'\nset offsets 43200, 43200, 0, 0\n";
}

}  // namespace swingup::report
