#include "swingup/io/chain_nominal_file.hpp"

#include <cmath>

#include "swingup/files/json_file.hpp"

namespace swingup {

template <int N>
void check_against_case(const ChainNominalFile<N>& f, const ChainCase& cs, const std::string& path) {
  const Samples<2 * N>& s = f.samples;
  for (int i = 0; i < 2 * N; ++i) {
    if (std::abs(s.x.front()(i) - cs.start[i]) > 1e-9)
      throw ConfigError(path, "samples.x[0]", "does not start at the plant file's case.start (component " + std::to_string(i) + ")");
    if (std::abs(s.x.back()(i) - cs.target[i]) > 1e-9)
      throw ConfigError(path, "samples.x", "does not end at the plant file's case.target (component " + std::to_string(i) + ")");
  }
  const double limit = cs.torque_limit > 0 ? cs.torque_limit : INFINITY;
  for (size_t k = 0; k < s.u.size(); ++k)
    if (std::abs(s.u[k]) > limit + 1e-9)
      throw ConfigError(path, "samples.u[" + std::to_string(k) + "]",
                        "= " + std::to_string(s.u[k]) + " exceeds the plant file's case.torque_limit " + std::to_string(limit));
}

template <int N>
ChainNominalFile<N> read_chain_nominal_file(const std::string& path, const std::string& plant, const ChainCase& cs) {
  const nlohmann::json j = read_json_file(path);
  if (!j.is_object()) throw ConfigError(path, "", "is not a JSON object");
  if (need_as<std::string>(j, "kind", path) != "chain-nominal")
    throw ConfigError(path, "kind", "is not \"chain-nominal\" (a nominal of a plant file, from swingup collocate)");
  ChainNominalFile<N> f;
  f.plant = need_as<std::string>(j, "plant", path);
  if (f.plant != plant) throw ConfigError(path, "plant", "= \"" + f.plant + "\", but the plant file is \"" + plant + "\"");
  need_integer(j, "links", N, N, path);
  f.rate_hz = need_as<double>(j, "rate_hz", path);
  f.samples.T = need_as<double>(j, "T", path);
  if (!(f.rate_hz >= 10 && f.rate_hz <= 10000)) throw ConfigError(path, "rate_hz", "is outside [10, 10000]");
  if (!(f.samples.T > 0 && f.samples.T <= 60)) throw ConfigError(path, "T", "is outside (0, 60] s");
  const nlohmann::json& integ = need(j, "integration", path);
  f.steps = static_cast<int>(need_integer(integ, "steps_per_sample", 1, 64, path, "integration."));
  const nlohmann::json& s = need(j, "samples", path);
  f.samples.u = need_as<std::vector<double>>(s, "u", path, "samples.");
  const auto x = need_as<std::vector<std::vector<double>>>(s, "x", path, "samples.");
  const size_t n = f.samples.u.size();
  if (n != static_cast<size_t>(std::lround(f.samples.T * f.rate_hz)) || n == 0)
    throw ConfigError(path, "samples.u", "has " + std::to_string(n) + " entries; expected T rate_hz");
  if (x.size() != n + 1) throw ConfigError(path, "samples.x", "has " + std::to_string(x.size()) + " states; expected one more than samples.u");
  for (size_t k = 0; k <= n; ++k) {
    if (x[k].size() != 2 * N) throw ConfigError(path, "samples.x[" + std::to_string(k) + "]", "is not a state of " + std::to_string(2 * N));
    Eigen::Matrix<double, 2 * N, 1> v;
    for (int i = 0; i < 2 * N; ++i) v(i) = x[k][i];
    if (!v.allFinite() || (k < n && !std::isfinite(f.samples.u[k])))
      throw ConfigError(path, "samples", "holds a value that is not finite at sample " + std::to_string(k));
    f.samples.x.push_back(v);
  }
  check_against_case<N>(f, cs, path);
  return f;
}

template ChainNominalFile<2> read_chain_nominal_file<2>(const std::string&, const std::string&, const ChainCase&);
template ChainNominalFile<3> read_chain_nominal_file<3>(const std::string&, const std::string&, const ChainCase&);
template ChainNominalFile<4> read_chain_nominal_file<4>(const std::string&, const std::string&, const ChainCase&);

}  // namespace swingup
