#include "swingup/io/dfki_trajectory_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/config_reader.hpp"

namespace swingup {

namespace {
constexpr std::uintmax_t kMaxBytes = 64u << 20;
constexpr size_t kMaxRows = 1000000;
const char* const kColumns[] = {"time", "pos1", "pos2", "vel1", "vel2", "tau1", "tau2"};

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) {
    const size_t a = c.find_first_not_of(" \t\r"), b = c.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
  }
  return out;
}
}  // namespace

DfkiTrajectory read_dfki_trajectory(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError(path, "", "is not a regular file; expected a trajectory CSV");
  if (std::filesystem::file_size(path, ec) > kMaxBytes) throw ConfigError(path, "", "is larger than 64 MB; allowed: at most 64 MB");
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path, "line 1", "is missing; expected the header time,pos1,pos2,vel1,vel2,tau1,tau2,...");
  const std::vector<std::string> head = cells(line);
  for (size_t i = 0; i < 7; ++i)
    if (i >= head.size() || head[i] != kColumns[i])
      throw ConfigError(path, "line 1", "column " + std::to_string(i + 1) + " is \"" + (i < head.size() ? head[i] : "") + "\"; expected \"" + kColumns[i] + "\"");
  DfkiTrajectory tr;
  for (size_t row = 2; std::getline(in, line); ++row) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (tr.t.size() >= kMaxRows) throw ConfigError(path, "line " + std::to_string(row), "is past 1,000,000 rows; allowed: at most that many");
    const std::vector<std::string> c = cells(line);
    double v[7];
    for (int i = 0; i < 7; ++i) {
      char* end = nullptr;
      v[i] = i < static_cast<int>(c.size()) ? std::strtod(c[i].c_str(), &end) : NAN;
      if (i >= static_cast<int>(c.size()) || end == c[i].c_str() || *end != '\0' || !std::isfinite(v[i]))
        throw ConfigError(path, "line " + std::to_string(row), std::string("column ") + kColumns[i] + " is not a finite number");
    }
    tr.t.push_back(v[0]);
    tr.x.emplace_back(v[1], v[2], v[3], v[4]);
    tr.u.emplace_back(v[5], v[6]);
  }
  if (tr.t.size() < 2) throw ConfigError(path, "", "holds " + std::to_string(tr.t.size()) + " samples; expected at least 2");
  const double dt = (tr.t.back() - tr.t.front()) / static_cast<double>(tr.t.size() - 1);
  for (size_t k = 1; k < tr.t.size(); ++k)
    if (!(dt > 0) || std::abs(tr.t[k] - tr.t[k - 1] - dt) > 1e-6 * dt)
      throw ConfigError(path, "line " + std::to_string(k + 2), "time " + std::to_string(tr.t[k]) + " breaks the even spacing of " + std::to_string(dt) + " s");
  return tr;
}

void write_dfki_trajectory(const std::string& path, const Samples<4>& s, const ChainTvlqr<2>& K, int joint) {
  std::string out = "time,pos1,pos2,vel1,vel2,tau1,tau2,K11,K12,K13,K14,K21,K22,K23,K24,k1,k2\n";
  const int n = s.samples();
  char buf[64];
  const auto put = [&](double v, const char* sep) {
    std::snprintf(buf, sizeof buf, "%.17g%s", v, sep);
    out += buf;
  };
  for (int k = 0; k <= n; ++k) {
    put(s.T * k / n, ",");
    for (int i = 0; i < 4; ++i) put(s.x[k](i), ",");
    const double u = k < n ? s.u[k] : 0.0;
    put(joint == 0 ? u : 0.0, ","), put(joint == 1 ? u : 0.0, ",");
    const Eigen::Matrix<double, 1, 4> g = -(k < n ? K.K[k] : K.K_goal);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 4; ++i) put(j == joint ? g(i) : 0.0, ",");
    put(0.0, ","), put(0.0, "\n");
  }
  write_file_atomically(path, out);
}

}  // namespace swingup
