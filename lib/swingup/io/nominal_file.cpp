#include "swingup/io/nominal_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "swingup/io/config_reader.hpp"
#include "swingup/model/model.hpp"

namespace swingup {

namespace {
const nlohmann::json& field(const nlohmann::json& j, const std::string& file, const std::string& key) {
  if (!j.contains(key)) throw ConfigError(file, key, "missing");
  return j.at(key);
}

double finite(const nlohmann::json& v, const std::string& file, const std::string& key) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw ConfigError(file, key, "is not a finite number");
  return v.get<double>();
}

nlohmann::json parse(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded()) throw ConfigError(path, "", "is not valid JSON (a truncated or corrupt nominal file?)");
  if (!j.is_object()) throw ConfigError(path, "", "is not a JSON object");
  return j;
}
}  // namespace

NominalFile read_nominal_file(const std::string& path) {
  const nlohmann::json j = parse(path);
  if (!field(j, path, "kind").is_string() || j.at("kind") != "swingup nominal")
    throw ConfigError(path, "kind", "is not \"swingup nominal\"");
  if (!field(j, path, "version").is_number_integer() || j.at("version") != 1)
    throw ConfigError(path, "version", "is not 1 (the only version this build reads)");
  NominalFile n;
  n.path = path;
  const double ts = finite(field(j, path, "ts"), path, "ts");
  const auto& N = field(j, path, "samples");
  if (!N.is_number_integer() || N.get<long>() < 1 || N.get<long>() > 10000000)
    throw ConfigError(path, "samples", "is not an integer in [1, 10000000]");
  const size_t samples = N.get<size_t>();
  if (!(ts > 0) || ts > 100) throw ConfigError(path, "ts", "is outside (0, 100] s");
  const double h = finite(field(j, path, "sample_period"), path, "sample_period");
  if (std::abs(h * samples - ts) > 1e-9 * ts)
    throw ConfigError(path, "sample_period", "times samples is not ts");
  const auto& x = field(j, path, "x");
  const auto& tau = field(j, path, "tau");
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
