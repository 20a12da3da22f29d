#include "swingup/io/hardware_log_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "swingup/files/config_reader.hpp"
#include "swingup/files/gzip_file.hpp"

namespace swingup {

namespace {
const char* const kColumns[] = {"time", "pos_meas1", "pos_meas2", "vel_meas1", "vel_meas2", "tau_meas1", "tau_meas2"};
}  // namespace

HardwareLog read_hardware_log(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError(path, "", "is not a regular file; expected a log CSV (or .csv.gz)");
  if (std::filesystem::file_size(path, ec) > (256u << 20)) throw ConfigError(path, "", "is larger than 256 MB; allowed: at most 256 MB");
  std::string text;
  try {
    text = read_maybe_gzip(path);
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "", std::string("cannot be read: ") + e.what());
  }
  if (text.size() > (1u << 30)) throw ConfigError(path, "", "holds more than 1 GB uncompressed; allowed: at most 1 GB");
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path, "line 1", "is missing; expected a header naming time, pos_meas1, ...");
  std::vector<std::string> head;
  for (std::stringstream s(line); std::getline(s, line, ',');) head.push_back(line.substr(0, line.find_last_not_of(" \r") + 1));
  int col[7];
  for (int k = 0; k < 7; ++k) {
    const auto it = std::find(head.begin(), head.end(), kColumns[k]);
    if (it == head.end()) throw ConfigError(path, "line 1", std::string("has no column \"") + kColumns[k] + "\"");
    col[k] = static_cast<int>(it - head.begin());
  }
  HardwareLog log;
  std::vector<double> v;
  for (size_t row = 2; std::getline(in, line); ++row) {
    if (line.find_first_not_of(" \r") == std::string::npos) continue;
    if (log.t.size() >= 2000000) throw ConfigError(path, "line " + std::to_string(row), "is past 2,000,000 rows");
    v.clear();
    for (std::stringstream s(line); std::getline(s, line, ',');) {
      char* end = nullptr;
      v.push_back(std::strtod(line.c_str(), &end));
      if (end == line.c_str()) v.back() = NAN;
    }
    double x[7];
    for (int k = 0; k < 7; ++k) {
      x[k] = col[k] < static_cast<int>(v.size()) ? v[col[k]] : NAN;
      if (!std::isfinite(x[k])) throw ConfigError(path, "line " + std::to_string(row), std::string("column ") + kColumns[k] + " is not a finite number");
    }
    if (!log.t.empty() && !(x[0] > log.t.back()))
      throw ConfigError(path, "line " + std::to_string(row), "time " + std::to_string(x[0]) + " does not increase");
    if (!log.t.empty() && x[0] - log.t.back() > 1.0)
      throw ConfigError(path, "line " + std::to_string(row), "time " + std::to_string(x[0]) + " is more than 1 s after the last; allowed: gaps up to 1 s");
    log.t.push_back(x[0]);
    log.x.emplace_back(x[1], x[2], x[3], x[4]);
    log.tau.emplace_back(x[5], x[6]);
  }
  if (log.t.size() < 2) throw ConfigError(path, "", "holds fewer than 2 samples");
  return log;
}

}  // namespace swingup
