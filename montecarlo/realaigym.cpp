#include "realaigym.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "swingup/files/config_reader.hpp"
#include "swingup/numerics/parallel.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup::mc {

namespace {

const char* const kParameters[] = {"Ir", "m1r1", "I1", "I2", "b1", "b2", "cf1", "cf2", "m2r2", "m2"};
// The categories, in the order their runs are listed and scored.
enum Category { kModel, kVelocityNoise, kTorqueNoise, kResponse, kDelay, kPerturbation, kCategories };
const char* const kCategoryNames[kCategories] = {"model", "velocity_noise", "torque_noise", "response", "delay", "perturbation"};

// [from, to, count]: count values evenly from `from` to `to` (numpy's linspace).
std::vector<double> grid(TableReader& t, const std::string& key, Range r) {
  const std::vector<double> g = t.numbers(key, 3, Range::any());
  if (!(g[2] >= 1 && g[2] <= 1000 && g[2] == std::floor(g[2])))
    t.fail(key, "has count " + std::to_string(g[2]) + "; expected [from, to, count] with count a whole number in [1, 1000]");
  if (!r.contains(g[0]) || !r.contains(g[1])) t.fail(key, "runs from " + std::to_string(g[0]) + " to " + std::to_string(g[1]) + "; allowed " + r.describe());
  const int n = static_cast<int>(g[2]);
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = n == 1 ? g[0] : g[0] + (g[1] - g[0]) * i / (n - 1);
  return v;
}

void read_categories(TableReader& root, RealAiGymConfig& c) {
  TableReader m = root.table("model");
  for (const char* name : kParameters)
    if (m.has(name)) c.model.push_back({name, grid(m, name, Range::closed(-10, 10))});
  m.finish();
  TableReader n = root.table("noise");
  c.velocity_sigmas = grid(n, "velocity", Range::closed(0, 100));
  c.torque_sigmas = grid(n, "torque", Range::closed(0, 100));
  c.repetitions = static_cast<int>(n.integer_or("repetitions", c.repetitions, 1, 1000));
  n.finish();
  TableReader a = root.table("actuator");
  c.responses = grid(a, "response", Range::open_closed(0, 2));
  c.delays = grid(a, "delay", Range::closed(0, 0.1));
  a.finish();
  TableReader p = root.table("perturbation");
  c.perturbation_runs = static_cast<int>(p.integer_or("runs", c.perturbation_runs, 0, 100000));
  c.pulses_per_joint = static_cast<int>(p.integer_or("pulses_per_joint", c.pulses_per_joint, 1, 16));
  c.pulse_min_distance = p.number_or("min_distance", c.pulse_min_distance, Range::open_closed(0, 100));
  const std::vector<double> s = p.numbers("sigma", 2, Range::open_closed(0, 10)), amp = p.numbers("amplitude", 2, Range::closed(0, 100));
  if (!(s[0] <= s[1]) || !(amp[0] <= amp[1])) p.fail(!(s[0] <= s[1]) ? "sigma" : "amplitude", "is not an interval [lo, hi] with lo <= hi");
  c.pulse_sigma[0] = s[0], c.pulse_sigma[1] = s[1], c.pulse_amplitude[0] = amp[0], c.pulse_amplitude[1] = amp[1];
  p.finish();
}

void check_plant(const TableReader& t, RealAiGymConfig& c, const std::string& plant_file) {
  if (!std::holds_alternative<ChainParams<2>>(c.plant.params))
    t.fail("plant", "names " + plant_file + ", which is not a double pendulum; allowed: a chain of 2 links");
  const ChainParams<2>& p = std::get<ChainParams<2>>(c.plant.params);
  if (p.actuated[0] == p.actuated[1]) t.fail("plant", "names " + plant_file + " with both or no joints actuated; allowed: one");
  const double hz = c.nominal.samples.samples() / c.nominal.samples.T;
  if (std::abs(hz * c.run.dt - 1) > 1e-9)
    t.fail("dt", "= " + std::to_string(c.run.dt) + " s, but the nominal is sampled at " + std::to_string(hz) + " Hz; allowed: 1 / its rate");
  c.run.torque_limit = c.plant.chain_case.torque_limit;
  if (!(c.run.torque_limit > 0)) t.fail("plant", "names " + plant_file + " without a torque limit; allowed: case.torque_limit > 0");
  if (std::lround(c.delays.back() / c.run.dt) > kMaxRealAiGymDelay)
    t.fail("actuator.delay", "reaches " + std::to_string(c.delays.back()) + " s, more than " + std::to_string(kMaxRealAiGymDelay) + " steps");
}

}  // namespace

bool is_realaigym_file(const std::string& path) {
  try {
    return TomlDocument(path).root().has("realaigym");
  } catch (const ConfigError&) {
    return false;
  }
}

RealAiGymConfig load_realaigym_config(const std::string& path) {
  const TomlDocument doc(path);
  TableReader root = doc.root();
  TableReader b = root.table("realaigym");
  RealAiGymConfig c;
  c.path = path;
  c.name = b.string_or("name", "realaigym");
  const std::string plant_file = b.path_or("plant", ""), nominal_file = b.path_or("nominal", "");
  if (plant_file.empty()) b.fail("plant", "missing; expected a plant file (configs/plants/)");
  if (nominal_file.empty()) b.fail("nominal", "missing; expected its chain nominal (swingup collocate on the plant file)");
  c.run.dt = b.number_or("dt", c.run.dt, Range::open_closed(0, 0.1));
  c.run.t_final = b.number_or("t_final", c.run.t_final, Range::open_closed(0, 600));
  const std::vector<double> tol = b.numbers("tolerance", 4, Range::open_closed(0, 100));
  std::copy(tol.begin(), tol.end(), c.run.tolerance.begin());
  b.finish();
  TableReader w = root.table("tvlqr", true);
  c.weights.angle = w.number_or("q_angle", c.weights.angle, Range::open_closed(0, 1e12));
  c.weights.velocity = w.number_or("q_velocity", c.weights.velocity, Range::open_closed(0, 1e12));
  c.weights.input = w.number_or("r", c.weights.input, Range::open_closed(0, 1e12));
  w.finish();
  read_categories(root, c);
  root.finish();
  c.plant = load_chain_config(plant_file);
  c.nominal = read_chain_nominal_file<2>(nominal_file, c.plant.name, c.plant.chain_case);
  check_plant(root, c, plant_file);
  return c;
}

ChainParams<2> realaigym_varied(const ChainParams<2>& p0, const std::string& name, double v) {
  ChainParams<2> p = p0;
  p.relaxed = true;
  if (name == "Ir") p.rotor_inertia << v, v;
  if (name == "m1r1") p.r(0) = v * p0.m(0) * p0.r(0) / p0.m(0);
  if (name == "m2r2") p.r(1) = v * p0.m(1) * p0.r(1) / p0.m(1);
  if (name == "m2") p.m(1) = v * p0.m(1);
  if (name == "I1") p.I(0) = v * p0.I(0);
  if (name == "I2") p.I(1) = v * p0.I(1);
  if (name == "b1" || name == "b2") p.viscous(name == "b1" ? 0 : 1) = v;
  if (name == "cf1" || name == "cf2") p.coulomb(name == "cf1" ? 0 : 1) = v;
  validate(p);
  return p;
}

double realaigym_score(const std::vector<std::vector<bool>>& levels) {
  if (levels.empty()) return NAN;
  double passed = 0;
  for (const std::vector<bool>& l : levels) {
    const long ok = std::count(l.begin(), l.end(), true);
    passed += l.size() == 1 ? (ok == 1) : (2 * ok > static_cast<long>(l.size()));
  }
  return passed / static_cast<double>(levels.size());
}

namespace {

// Their pulse recipe (docs/realaigym.md, 'Categories'), on the counter-based draws of
// run `r`: 2 x per_joint centres at least min_distance apart, shuffled, the actuated
// joint's row kept.
std::vector<TorquePulse> draw_pulses(const RealAiGymConfig& c, const CounterRng& rng, std::uint64_t r, int joint) {
  const int n = 2 * c.pulses_per_joint;
  const double wiggle = (c.run.t_final - (n + 1) * c.pulse_min_distance) / n;
  std::vector<double> mu(n);
  double at = 0;
  for (int i = 0; i < n; ++i) mu[i] = at += c.pulse_min_distance + std::max(0.0, wiggle) * rng.uniform(r, i);
  for (int i = n - 1; i > 0; --i) std::swap(mu[i], mu[static_cast<int>(rng.uniform(r, 100 + i) * (i + 1)) % (i + 1)]);
  std::vector<TorquePulse> out;
  for (int i = 0; i < c.pulses_per_joint; ++i) {
    TorquePulse p;
    p.mu = mu[joint * c.pulses_per_joint + i];
    p.sigma = c.pulse_sigma[0] + (c.pulse_sigma[1] - c.pulse_sigma[0]) * rng.uniform(r, 200 + i);
    const double a = (c.pulse_amplitude[1] - c.pulse_amplitude[0]) * rng.symmetric(r, 300 + i);
    p.amplitude = a + (a < 0 ? -c.pulse_amplitude[0] : c.pulse_amplitude[0]);
    out.push_back(p);
  }
  return out;
}

struct Run {
  Category category;
  int level = 0, repetition = 0;
  RealAiGymConditions conditions;
  std::string parameter;  ///< model runs
  double value = 0;
};

std::vector<Run> runs_of(const RealAiGymConfig& c, std::uint64_t seed, int joint) {
  std::vector<Run> out;
  const auto add = [&](Category cat, int level, int rep, const std::function<void(RealAiGymConditions&)>& set) {
    Run r{cat, level, rep, {}, "", 0};
    r.conditions.noise = CounterRng{seed, 0x7265616c00ULL + out.size()};  // "real", one stream per run
    set(r.conditions);
    out.push_back(std::move(r));
  };
  for (const RealAiGymParameter& p : c.model)
    for (size_t i = 0; i < p.values.size(); ++i) {
      add(kModel, static_cast<int>(out.size()), 0, [](RealAiGymConditions&) {});
      out.back().parameter = p.name, out.back().value = p.values[i];
    }
  for (size_t i = 0; i < c.velocity_sigmas.size(); ++i)
    for (int k = 0; k < c.repetitions; ++k) add(kVelocityNoise, i, k, [&](RealAiGymConditions& x) { x.velocity_sigma = c.velocity_sigmas[i]; });
  for (size_t i = 0; i < c.torque_sigmas.size(); ++i)
    for (int k = 0; k < c.repetitions; ++k) add(kTorqueNoise, i, k, [&](RealAiGymConditions& x) { x.torque_sigma = c.torque_sigmas[i]; });
  for (size_t i = 0; i < c.responses.size(); ++i) add(kResponse, i, 0, [&](RealAiGymConditions& x) { x.response = c.responses[i]; });
  for (size_t i = 0; i < c.delays.size(); ++i)
    add(kDelay, i, 0, [&](RealAiGymConditions& x) { x.delay_steps = static_cast<int>(std::lround(c.delays[i] / c.run.dt)); });
  const CounterRng pulses{seed, 0x70756c7365ULL};  // "pulse"
  for (int i = 0; i < c.perturbation_runs; ++i)
    add(kPerturbation, i, 0, [&](RealAiGymConditions& x) { x.pulses = draw_pulses(c, pulses, i, joint); });
  return out;
}

}  // namespace

nlohmann::json run_realaigym(const RealAiGymConfig& c, std::uint64_t seed, int threads) {
  const ChainParams<2>& p = std::get<ChainParams<2>>(c.plant.params);
  const ChainModel<2> nominal_plant = make_chain_model(p);
  const int joint = single_actuated_joint(nominal_plant);
  const Samples<4>& s = c.nominal.samples;
  const ChainTvlqr<2> K = design_chain_tvlqr(nominal_plant, joint, s, c.nominal.steps, c.weights);
  const Eigen::Vector4d goal = Eigen::Map<const Eigen::Vector4d>(c.plant.chain_case.target.data());
  const auto controller = [&](long k, double, const Eigen::Vector4d& y) {
    if (k < s.samples()) return s.u[k] - K.K[k].dot(y - s.x[k]);
    Eigen::Vector4d e = y - goal;
    e(0) = wrap_to_upright(e(0)), e(1) = wrap_to_upright(e(1));
    return -K.K_goal.dot(e);
  };
  const std::vector<Run> runs = runs_of(c, seed, joint);
  std::vector<char> ok(runs.size());
  parallel_for(static_cast<long>(runs.size()), threads, [&](long i) {
    const Run& r = runs[i];
    const ChainModel<2> plant = r.category == kModel ? make_chain_model(realaigym_varied(p, r.parameter, r.value)) : nominal_plant;
    const Eigen::Vector4d x = fly_realaigym(plant, joint, s.x.front(), controller, r.conditions, c.run);
    ok[i] = realaigym_success(x, c.run);
  });
  nlohmann::json out = {{"benchmark", c.name}, {"plant", c.plant.name}, {"seed", seed}, {"runs", runs.size()}};
  double overall = 0;
  int categories = 0;
  for (int cat = 0; cat < kCategories; ++cat) {
    std::vector<std::vector<bool>> levels;
    nlohmann::json grid = nlohmann::json::array();
    for (size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].category != cat) continue;
      if (runs[i].repetition == 0) levels.emplace_back(), grid.push_back(nlohmann::json::array());
      levels.back().push_back(ok[i] != 0);
      grid.back().push_back(ok[i] != 0);
    }
    if (levels.empty()) continue;
    const double score = realaigym_score(levels);
    out["scores"][kCategoryNames[cat]] = score, out["successes"][kCategoryNames[cat]] = grid;
    overall += score, ++categories;
  }
  out["scores"]["overall"] = categories ? overall / categories : NAN;
  return out;
}

}  // namespace swingup::mc
