#include "swingup/io/nominal_file.hpp"

#include <cmath>

#include "swingup/files/config_reader.hpp"
#include "swingup/files/json_file.hpp"
#include "swingup/model/model.hpp"

namespace swingup {

namespace {
double finite(const nlohmann::json& v, const std::string& file, const std::string& key) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw ConfigError(file, key, "is not a finite number");
  return v.get<double>();
}

// `count` rows of 6 finite numbers under `name`.
std::vector<Vec6> rows_of_six(const nlohmann::json& a, size_t count, const std::string& path, const std::string& name) {
  if (!a.is_array() || a.size() != count)
    throw ConfigError(path, name, "is not an array of " + std::to_string(count) + " rows");
  std::vector<Vec6> out;
  for (size_t k = 0; k < count; ++k) {
    const std::string key = name + "[" + std::to_string(k) + "]";
    if (!a[k].is_array() || a[k].size() != 6) throw ConfigError(path, key, "is not 6 numbers");
    Vec6 v;
    for (int i = 0; i < 6; ++i) v(i) = finite(a[k][i], path, key);
    out.push_back(v);
  }
  return out;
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
  const auto& tau = need(j, "tau", path);
  if (!tau.is_array() || tau.size() != samples) throw ConfigError(path, "tau", "is not an array of samples numbers");
  n.samples.T = ts;
  n.samples.x = rows_of_six(need(j, "x", path), samples + 1, path, "x");
  for (size_t k = 0; k < samples; ++k) n.samples.u.push_back(finite(tau[k], path, "tau[" + std::to_string(k) + "]"));
  if (j.contains("feedback"))  // optional: a robust nominal's gains, one row per sample
    for (const Vec6& K : rows_of_six(j["feedback"], samples, path, "feedback")) n.samples.feedback.push_back(K.transpose());
  n.meta = j;
  for (const char* k : {"x", "tau", "feedback"}) n.meta.erase(k);
  return n;
}

void check_nominal_fits(const collocation::Samples<6>& s, const nlohmann::json& meta, const NominalCase& c, const std::string& file) {
  if ((s.x.front() - c.x0).cwiseAbs().maxCoeff() > 1e-9)
    throw ConfigError(file, "x[0]", "is not the case's initial state ([case] initial_q, initial_dq)");
  if ((s.x.back() - c.target).cwiseAbs().maxCoeff() > 1e-9)
    throw ConfigError(file, "x[" + std::to_string(s.samples()) + "]", "is not the case's target at rest");
  if (s.T < c.ts_min - 1e-9 || s.T > c.ts_max + 1e-9)
    throw ConfigError(file, "ts", "= " + std::to_string(s.T) + " s is outside the case's [case] ts_interval [" + std::to_string(c.ts_min) +
                                      ", " + std::to_string(c.ts_max) + "]");
  const double own = meta.is_object() && meta.contains("torque_limit") && meta["torque_limit"].is_number() ? meta["torque_limit"].get<double>() : 0;
  for (const auto& [limit, whose] : {std::pair{own, "its own torque_limit"}, std::pair{c.limit, "the case's [actuator] torque_limit"}}) {
    if (!(limit > 0)) continue;
    for (size_t k = 0; k < s.u.size(); ++k)
      if (std::abs(s.u[k]) > limit * (1 + 1e-9))
        throw ConfigError(file, "tau[" + std::to_string(k) + "]", "= " + std::to_string(s.u[k]) + " N m exceeds " + whose + ", " +
                                                                       std::to_string(limit) + " N m");
  }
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
  if (!s.feedback.empty()) {
    j["feedback"] = nlohmann::json::array();
    for (const auto& K : s.feedback) j["feedback"].push_back(std::vector<double>(K.data(), K.data() + 6));
  }
  return j;
}

}  // namespace swingup
