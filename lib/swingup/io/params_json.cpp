#include "swingup/io/params_json.hpp"

#include <cmath>

#include "swingup/files/json_file.hpp"

namespace swingup {

nlohmann::json params_to_json(const TrajectoryParams& p) {
  nlohmann::json j = nlohmann::json::object();
  double v[3 * kMaxGaussians + 2];
  pack(p, v);
  for (int i = 0; i < p.size(); ++i) j[param_name(i, p.n_gauss)] = v[i];
  if (p.correction.terms > 0) {
    j["correction"] = std::vector<double>(p.correction.c.begin(), p.correction.c.begin() + p.correction.terms);
    j["correction_power"] = p.correction.power;
  }
  return j;
}

Range trajectory_param_range(int i, int n_gauss) {
  if (i == 0) return Range::open_closed(0.0, 100.0);             // ts [s]
  if (i == 3 * n_gauss + 1) return Range::open_closed(0.0, 1000.0);  // k
  switch ((i - 1) / n_gauss) {
    case 0: return Range::closed(-1e4, 1e4);      // A_i [rad]
    case 1: return Range::closed(-100.0, 100.0);  // t_i [s]
    default: return Range::open_closed(0.0, 100.0);  // s_i [s]
  }
}

namespace {
TerminalCorrection correction_from_json(const nlohmann::json& j, const std::string& file) {
  TerminalCorrection corr;
  if (j.contains("correction")) {
    const auto& c = j.at("correction");
    if (!c.is_array() || c.empty() || c.size() > static_cast<size_t>(kMaxCorrectionTerms))
      throw ConfigError(file, "params.correction",
                        "is not an array of 1 to " + std::to_string(kMaxCorrectionTerms) + " numbers");
    corr.terms = static_cast<int>(c.size());
    for (size_t i = 0; i < c.size(); ++i)
      corr.c[i] = need_number(c[i], "", correction_range(), file, "params.correction[" + std::to_string(i) + "]");
  }
  if (j.contains("correction_power")) corr.power = static_cast<int>(need_integer(j, "correction_power", 2, 16, file, "params."));
  return corr;
}
}  // namespace

TrajectoryParams params_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw ConfigError(file, "params", "is not a JSON object");
  int n = 0;
  while (n < kMaxGaussians && j.contains("A" + std::to_string(n + 1))) ++n;
  if (n == 0) throw ConfigError(file, "params.A1", "missing; expected a number");
  double v[3 * kMaxGaussians + 2];
  const int size = 3 * n + 2;
  for (int i = 0; i < size; ++i) v[i] = need_number(j, param_name(i, n), trajectory_param_range(i, n), file, "params.");
  const TerminalCorrection corr = correction_from_json(j, file);
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = it.key() == "correction" || it.key() == "correction_power";
    for (int i = 0; i < size; ++i) known = known || it.key() == param_name(i, n);
    if (!known) throw ConfigError(file, "params." + it.key(), "unknown key");
  }
  TrajectoryParams p = unpack(v, n);
  p.correction = corr;
  return p;
}

TrajectoryParams load_params_file(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  return params_from_json(need(j, "params", path), path);
}

}  // namespace swingup
