#include "swingup/params_json.hpp"

#include <cmath>

#include "swingup/atomic_file.hpp"
#include "swingup/config_reader.hpp"

namespace swingup {

nlohmann::json params_to_json(const TrajectoryParams& p) {
  nlohmann::json j = nlohmann::json::object();
  double v[3 * kMaxGaussians + 2];
  pack(p, v);
  for (int i = 0; i < p.size(); ++i) j[param_name(i, p.n_gauss)] = v[i];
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
  if (j.size() != static_cast<size_t>(size))
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      for (int i = 0; i < size; ++i) known = known || it.key() == param_name(i, n);
      if (!known) throw ConfigError(file, "params." + it.key(), "unknown key");
    }
  TrajectoryParams p = unpack(v, n);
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
