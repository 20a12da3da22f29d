#include "swingup/io/params_json.hpp"

#include <cmath>

#include "swingup/io/atomic_file.hpp"
#include "swingup/io/config_reader.hpp"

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

TrajectoryParams params_from_json(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw ConfigError(file, "params", "is not a JSON object");
  int n = 0;
  while (n < kMaxGaussians && j.contains("A" + std::to_string(n + 1))) ++n;
  if (n == 0) throw ConfigError(file, "params.A1", "missing; expected a number");
  double v[3 * kMaxGaussians + 2];
  const int size = 3 * n + 2;
  for (int i = 0; i < size; ++i) {
    const std::string name = param_name(i, n);
    if (!j.contains(name)) throw ConfigError(file, "params." + name, "missing; expected a number");
    const auto& e = j.at(name);
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      throw ConfigError(file, "params." + name, "is not a finite number");
    v[i] = e.get<double>();
  }
  TerminalCorrection corr;
  if (j.contains("correction")) {
    const auto& c = j.at("correction");
    if (!c.is_array() || c.empty() || c.size() > static_cast<size_t>(kMaxCorrectionTerms))
      throw ConfigError(file, "params.correction",
                        "is not an array of 1 to " + std::to_string(kMaxCorrectionTerms) + " numbers");
    corr.terms = static_cast<int>(c.size());
    for (size_t i = 0; i < c.size(); ++i) {
      if (!c[i].is_number() || !std::isfinite(c[i].get<double>()) || std::abs(c[i].get<double>()) > 1e3)
        throw ConfigError(file, "params.correction[" + std::to_string(i) + "]",
                          "is not a finite number; allowed: [-1000, 1000]");
      corr.c[i] = c[i].get<double>();
    }
  }
  if (j.contains("correction_power")) {
    const auto& m = j.at("correction_power");
    if (!m.is_number_integer() || m.get<long>() < 2 || m.get<long>() > 16)
      throw ConfigError(file, "params.correction_power", "is not an integer; allowed: 2 to 16");
    corr.power = m.get<int>();
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = it.key() == "correction" || it.key() == "correction_power";
    for (int i = 0; i < size; ++i) known = known || it.key() == param_name(i, n);
    if (!known) throw ConfigError(file, "params." + it.key(), "unknown key");
  }
  TrajectoryParams p = unpack(v, n);
  p.correction = corr;
  if (!(p.ts > 0.0)) throw ConfigError(file, "params.ts", "must be > 0; allowed: (0, 100]");
  if (!(p.k > 0.0)) throw ConfigError(file, "params.k", "must be > 0; allowed: (0, 1000]");
  for (int i = 0; i < n; ++i)
    if (!(p.s[i] > 0.0))
      throw ConfigError(file, "params.s" + std::to_string(i + 1), "must be > 0; allowed: (0, 100]");
  return p;
}

TrajectoryParams load_params_file(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(path, "", std::string("cannot parse JSON: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "", e.what());
  }
  if (!j.is_object() || !j.contains("params")) throw ConfigError(path, "params", "missing; expected an object");
  return params_from_json(j.at("params"), path);
}

}  // namespace swingup
