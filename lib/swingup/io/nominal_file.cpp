#include "swingup/io/nominal_file.hpp"

#include <cmath>

#include "swingup/io/config_reader.hpp"
#include "swingup/io/json_file.hpp"
#include "swingup/model/model.hpp"

namespace swingup {

namespace {
double finite(const nlohmann::json& v, const std::string& file, const std::string& key) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw ConfigError(file, key, "is not a finite number");
  return v.get<double>();
}
}  // namespace

NominalFile read_nominal_file(const std::string& path) {
  const nlohmann::json j = read_json_file(path);  // missing, unreadable, not JSON: ConfigError
  if (!j.is_object()) throw ConfigError(path, "", "is not a JSON object");
  if (need_as<std::string>(j, "kind", path) != "swingup nominal") throw ConfigError(path, "kind", "is not \"swingup nominal\"");
  need_integer(j, "version", 1, 1, path);
  NominalFile n;
  n.path = path;
  const double ts = need_number(j, "ts", Range::open_closed(0.0, 100.0), path);
  const size_t samples = static_cast<size_t>(need_integer(j, "samples", 1, 10000000, path));
  const double h = need_number(j, "sample_period", Range::positive(), path);
  if (std::abs(h * samples - ts) > 1e-9 * ts) throw ConfigError(path, "sample_period", "times samples is not ts");
  const auto& x = need(j, "x", path);
  const auto& tau = need(j, "tau", path);
  if (!x.is_array() || x.size() != samples + 1) throw ConfigError(path, "x", "is not an array of samples + 1 states");
  if (!tau.is_array() || tau.size() != samples) throw ConfigError(path, "tau", "is not an array of samples numbers");
  n.samples.T = ts;
  for (size_t k = 0; k <= samples; ++k) {
    const std::string key = "x[" + std::to_string(k) + "]";
    if (!x[k].is_array() || x[k].size() != 6) throw ConfigError(path, key, "is not 6 numbers");
    Vec6 v;
    for (int i = 0; i < 6; ++i) v(i) = finite(x[k][i], path, key);
    n.samples.x.push_back(v);
  }
  for (size_t k = 0; k < samples; ++k) n.samples.u.push_back(finite(tau[k], path, "tau[" + std::to_string(k) + "]"));
  n.meta = j;
  n.meta.erase("x");
  n.meta.erase("tau");
  return n;
}

nlohmann::json nominal_json(const nlohmann::json& meta, const collocation::Samples<6>& s) {
  nlohmann::json j = meta;
  j["kind"] = "swingup nominal";
  j["version"] = 1;
  j["ts"] = s.T;
  j["samples"] = s.samples();
  j["sample_period"] = s.T / s.samples();
  j["x"] = nlohmann::json::array();
  for (const auto& v : s.x) j["x"].push_back(std::vector<double>(v.data(), v.data() + 6));
  j["tau"] = s.u;
  return j;
}

}  // namespace swingup
