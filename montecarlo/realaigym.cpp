#include "realaigym.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <utility>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/files/json_file.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/io/dfki_trajectory_file.hpp"
#include "swingup/io/sensing_config.hpp"
#include "swingup/numerics/parallel.hpp"
#include "swingup/optimisation/switching_cost.hpp"
#include "sweep_files.hpp"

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

// A pulse file (configs/realaigym/pulses/, scripts/realaigym_pulses.py): per run mu,
// sigma and amplitude, each [joint 1's, joint 2's].
std::vector<std::array<std::vector<TorquePulse>, 2>> read_pulses(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  if (need_as<std::string>(j, "kind", path) != "realaigym-pulses") throw ConfigError(path, "kind", "is not \"realaigym-pulses\"");
  const nlohmann::json& runs = need(j, "runs", path);
  if (!runs.is_array() || runs.size() > 100000) throw ConfigError(path, "runs", "is not an array of at most 100000 runs");
  std::vector<std::array<std::vector<TorquePulse>, 2>> out;
  for (size_t r = 0; r < runs.size(); ++r) {
    const std::string where = "runs[" + std::to_string(r) + "].";
    using Rows = std::vector<std::vector<double>>;
    const Rows mu = need_as<Rows>(runs[r], "mu", path, where), s = need_as<Rows>(runs[r], "sigma", path, where),
               a = need_as<Rows>(runs[r], "amplitude", path, where);
    std::array<std::vector<TorquePulse>, 2> run;
    for (int j = 0; j < 2; ++j) {
      if (mu.size() != 2 || s.size() != 2 || a.size() != 2 || mu[j].size() != s[j].size() || mu[j].size() != a[j].size() || mu[j].size() > 64)
        throw ConfigError(path, where + "mu", "expected two rows (the joints) of equally many pulses, at most 64");
      for (size_t i = 0; i < mu[j].size(); ++i) {
        if (!(s[j][i] >= 1e-6 && s[j][i] < 1e6) || !std::isfinite(mu[j][i]) || !std::isfinite(a[j][i]))
          throw ConfigError(path, where + "sigma", "holds a pulse with sigma outside [1e-6, 1e6) s or a centre or amplitude that is not finite");
        run[j].push_back({mu[j][i], s[j][i], a[j][i]});
      }
    }
    out.push_back(std::move(run));
  }
  return out;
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
  const std::string replay = c.replay_file = p.path_or("replay", "");
  if (!replay.empty()) c.replay = read_pulses(replay), c.perturbation_runs = static_cast<int>(c.replay.size());
  p.finish();
}

// Their protocol's plant: a double pendulum, one joint actuated, q = 0 hanging, the goal
// (pi, 0, 0, 0), inertias about the pivots (what their m1 r1 and m2 r2 variations assume).
void check_plant(const TableReader& b, RealAiGymConfig& c, const std::string& plant_file) {
  if (!std::holds_alternative<ChainParams<2>>(c.plant.params))
    b.fail("plant", "names " + plant_file + ", which is not a double pendulum; allowed: a chain of 2 links");
  const ChainParams<2>& p = std::get<ChainParams<2>>(c.plant.params);
  if (p.actuated[0] == p.actuated[1]) b.fail("plant", "names " + plant_file + " with both or no joints actuated; allowed: one");
  const std::vector<double>& g = c.plant.chain_case.target;
  if (p.zero != AngleZero::Hanging || p.inertia_about != InertiaAbout::Pivot || g[0] != M_PI || g[1] != 0 || g[2] != 0 || g[3] != 0)
    b.fail("plant", "names " + plant_file + "; allowed: angle_zero = \"hanging\", inertia_about = \"pivot\" and the target [pi, 0, 0, 0], as their protocol's");
  const double hz = c.nominal.samples.samples() / c.nominal.samples.T;
  if (c.controller == "tvlqr" && std::abs(hz * c.run.dt - 1) > 1e-9)
    b.fail("dt", "= " + std::to_string(c.run.dt) + " s, but the nominal is sampled at " + std::to_string(hz) + " Hz; allowed: 1 / its rate");
  c.run.torque_limit = c.plant.chain_case.torque_limit;
  if (!(c.run.torque_limit > 0 && c.run.torque_limit < 1e6))
    b.fail("plant", "names " + plant_file + " with case.torque_limit = " + std::to_string(c.run.torque_limit) + "; allowed: (0, 1e6) N m");
}

// What the runs will meet, checked before any runs: the delays a flight holds, every
// model value a plant, the [dfki_tvlqr] design's own checks.
void check_runs(const TableReader& root, const RealAiGymConfig& c) {
  const double longest = *std::max_element(c.delays.begin(), c.delays.end());
  if (std::lround(longest / c.run.dt) > kMaxRealAiGymDelay)
    root.fail("actuator.delay", "reaches " + std::to_string(longest) + " s, more than " + std::to_string(kMaxRealAiGymDelay) + " steps of dt");
  const ChainParams<2>& p = std::get<ChainParams<2>>(c.plant.params);
  for (const RealAiGymParameter& m : c.model)
    for (double v : m.values) try {
        realaigym_varied(p, m.name, v);
      } catch (const InvalidParameter& e) {
        root.fail("model." + m.name, "holds " + std::to_string(v) + ", which gives no plant: " + e.what());
      }
  if (c.controller != "dfki_tvlqr") return;
  DfkiTvlqrParams dp = c.dfki;
  dp.torque_limit.setConstant(c.run.torque_limit);
  try {
    dp.validate();
  } catch (const InvalidOption& e) {
    root.fail("dfki_tvlqr." + e.field, e.problem());
  }
  if (c.trajectory.t.size() < static_cast<size_t>(4 * dp.segments))
    root.fail("dfki_tvlqr.segments", "= " + std::to_string(dp.segments) + " cubic pieces for " + std::to_string(c.trajectory.t.size()) +
                                         " samples; allowed: at most a quarter of the samples");
}

// [dfki_tvlqr]: their TVLQR's weights and trajectory (docs/realaigym.md, 'Their TVLQR').
void read_dfki_table(TableReader t, RealAiGymConfig& c) {
  if (c.controller != "dfki_tvlqr") return t.finish();
  DfkiTvlqrParams& p = c.dfki;
  const std::string traj = c.trajectory_file = t.path_or("trajectory", "");
  if (traj.empty()) t.fail("trajectory", "missing; expected their trajectory CSV (time,pos1,pos2,vel1,vel2,tau1,tau2,...)");
  c.trajectory = read_dfki_trajectory(traj);
  const auto vec4 = [&](const char* key, Eigen::Vector4d& v) {
    if (!t.has(key)) return;
    const std::vector<double> x = t.numbers(key, 4, Range::closed(0, 1e12));
    v << x[0], x[1], x[2], x[3];
  };
  vec4("Q", p.Q), vec4("lqr_Q", p.lqr_Q), vec4("switch_eps", p.switch_eps);
  p.R = t.number_or("R", p.R, Range::open_closed(0, 1e12));
  p.lqr_R = t.number_or("lqr_R", p.lqr_R, Range::open_closed(0, 1e12));
  const std::string qf = t.choice_or("Qf", "scaled_Q", {"scaled_Q", "lqr_S"});
  p.Qf_from_lqr = qf == "lqr_S";
  p.Qf_scale = t.number_or("Qf_scale", p.Qf_scale, Range::closed(0, 1e12));
  p.cost_cut = t.number_or("cost_cut", p.cost_cut, Range::open_closed(0, 1e300));
  p.segments = static_cast<int>(t.integer_or("segments", p.segments, 1, 100000));
  t.finish();
}

}  // namespace

RealAiGymConfig load_realaigym_config(const std::string& path) {
  const TomlDocument doc(path);
  TableReader root = doc.root();
  TableReader b = root.table("realaigym");
  RealAiGymConfig c;
  c.path = path;
  c.name = b.name_or("name", "realaigym");
  c.controller = b.choice_or("controller", "tvlqr", {"tvlqr", "dfki_tvlqr"});
  c.leaderboard = b.path_or("leaderboard", "");
  const std::string plant_file = b.path_or("plant", ""), nominal_file = b.path_or("nominal", "");
  if (plant_file.empty()) b.fail("plant", "missing; expected a plant file (configs/plants/)");
  if (nominal_file.empty() && c.controller == "tvlqr")
    b.fail("nominal", "missing; expected its chain nominal (swingup collocate on the plant file) for controller \"tvlqr\"");
  c.run.dt = b.number_or("dt", c.run.dt, Range::closed(1e-5, 0.1));
  c.run.t_final = b.number_or("t_final", c.run.t_final, Range::open_closed(0, 600));
  if (c.run.t_final / c.run.dt > 1e7) b.fail("t_final", "/ dt = " + std::to_string(c.run.t_final / c.run.dt) + " steps; allowed: at most 1e7");
  const std::vector<double> tol = b.numbers("tolerance", 4, Range::open_closed(0, 100));
  std::copy(tol.begin(), tol.end(), c.run.tolerance.begin());
  b.finish();
  if (!c.leaderboard.empty() && !std::filesystem::is_regular_file(c.leaderboard))
    b.fail("leaderboard", "= " + c.leaderboard + " is not a readable file; expected their leaderboard CSV");
  TableReader w = root.table("tvlqr", true);
  c.weights.angle = w.number_or("q_angle", c.weights.angle, Range::open_closed(0, 1e12));
  c.weights.velocity = w.number_or("q_velocity", c.weights.velocity, Range::open_closed(0, 1e12));
  c.weights.input = w.number_or("r", c.weights.input, Range::open_closed(0, 1e12));
  w.finish();
  TableReader bal = root.table("balance", true);
  if (bal.has("q_angle") || bal.has("q_velocity") || bal.has("r")) {
    ChainLqrWeights w = c.weights;
    w.angle = bal.number_or("q_angle", w.angle, Range::open_closed(0, 1e12));
    w.velocity = bal.number_or("q_velocity", w.velocity, Range::open_closed(0, 1e12));
    w.input = bal.number_or("r", w.input, Range::open_closed(0, 1e12));
    c.balance = w;
  }
  bal.finish();
  TableReader sensing = root.table("sensing", true);
  c.sensing = read_sensing<2>(sensing, 1 / c.run.dt, "realaigym.dt");
  if (c.sensing.sensor.counts_per_rev.maxCoeff() > 0) sensing.fail("counts_per_rev", "is set; the protocol measures exact angles (allowed: 0)");
  if (c.sensing.active() && c.controller != "tvlqr") sensing.fail("estimator", "is set for controller \"" + c.controller + "\"; allowed with \"tvlqr\" only");
  sensing.finish();
  read_categories(root, c);
  read_dfki_table(root.table("dfki_tvlqr", c.controller != "dfki_tvlqr"), c);
  root.finish();
  c.inputs = {path, plant_file};
  for (const std::string& f : {nominal_file, c.replay_file, c.trajectory_file})
    if (!f.empty()) c.inputs.push_back(f);
  c.plant = load_chain_config(plant_file);
  if (!nominal_file.empty()) c.nominal = read_chain_nominal_file<2>(nominal_file, c.plant.name, c.plant.chain_case);
  check_plant(b, c, plant_file);
  check_runs(root, c);
  double runs = static_cast<double>(c.velocity_sigmas.size() + c.torque_sigmas.size()) * c.repetitions + c.responses.size() +
                c.delays.size() + c.perturbation_runs;
  for (const RealAiGymParameter& m : c.model) runs += static_cast<double>(m.values.size());
  if (runs > kMaxSweepTrials)
    root.fail("noise.repetitions", "and the grids give " + std::to_string(static_cast<long>(runs)) + " runs; allowed: at most " +
                                       std::to_string(static_cast<long>(kMaxSweepTrials)) + " (a sweep's bound)");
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

// One run of the protocol, as far as it does not depend on the seed.
struct Run {
  Category category;
  int level = 0, repetition = 0;  ///< runs of one (category, level) are scored as one level
  std::string parameter;          ///< model runs: the parameter varied, at `value`
  double value = 0;               ///< the level's value: a parameter's, a sigma, k, a delay [s]; pulses: 0
};

// Every run, in the order they are listed, scored and dealt to cells and shards.
std::vector<Run> protocol_runs(const RealAiGymConfig& c) {
  std::vector<Run> out;
  const auto levels = [&](Category cat, const std::vector<double>& values, int reps) {
    for (size_t i = 0; i < values.size(); ++i)
      for (int k = 0; k < reps; ++k) out.push_back({cat, static_cast<int>(i), k, "", values[i]});
  };
  for (const RealAiGymParameter& p : c.model)
    for (double v : p.values) out.push_back({kModel, static_cast<int>(out.size()), 0, p.name, v});
  levels(kVelocityNoise, c.velocity_sigmas, c.repetitions);
  levels(kTorqueNoise, c.torque_sigmas, c.repetitions);
  levels(kResponse, c.responses, 1);
  levels(kDelay, c.delays, 1);
  for (int i = 0; i < c.perturbation_runs; ++i) out.push_back({kPerturbation, i, 0, "", 0});
  return out;
}

// Their controller's own model: the plant without rotor inertia and friction (their
// SymbolicDoublePendulum on the nominal parameters).
ChainParams<2> design_params(ChainParams<2> p) {
  p.rotor_inertia.setZero(), p.viscous.setZero(), p.coulomb.setZero();
  return p;
}

}  // namespace

/// The protocol's runs and controllers, designed once and shared read-only by every run
/// (`swingup realaigym`'s and a sweep's trials alike): run i of seed s is one pure function.
class RealAiGymProtocol {
 public:
  explicit RealAiGymProtocol(const RealAiGymConfig& c)
      : c_(c), ours_(c.controller == "tvlqr"), p_(std::get<ChainParams<2>>(c.plant.params)), plant_(make_chain_model(p_)), joint_(single_actuated_joint(plant_)),
        runs_(protocol_runs(c)), goal_(Eigen::Map<const Eigen::Vector4d>(c.plant.chain_case.target.data())) {
    const Samples<4>& s = c.nominal.samples;
    if (ours()) {
      K_ = design_chain_tvlqr(plant_, joint_, s, c.nominal.steps, c.weights);
      K_goal_ = c.balance ? design_chain_tvlqr(plant_, joint_, s, c.nominal.steps, *c.balance).K_goal : K_.K_goal;
    } else {
      DfkiTvlqrParams dp = c.dfki;
      dp.torque_limit.setZero();
      dp.torque_limit(joint_) = c.run.torque_limit;
      theirs_ = design_dfki_tvlqr(make_chain_model(design_params(p_)), c.trajectory, dp);
    }
    estimator_ = design_estimator(c.sensing, EstimatorPlant{plant_, joint_}, goal_, 1 / c.run.dt, c.run.torque_limit);
  }
  const RealAiGymConfig& config() const { return c_; }
  const std::vector<Run>& runs() const { return runs_; }
  /// Flies run i with the draws of `seed`: its final state.
  Eigen::Vector4d fly(size_t i, std::uint64_t seed) const {
    const Run& r = runs_[i];
    const ChainModel<2> plant = r.category == kModel ? make_chain_model(realaigym_varied(p_, r.parameter, r.value)) : plant_;
    const Samples<4>& s = c_.nominal.samples;
    DfkiTvlqrController dfki{&theirs_};
    const bool sensed = c_.sensing.estimator != EstimatorKind::None;
    BasicEstimator<EstimatorPlant> estimator(sensed ? &estimator_ : nullptr);
    double last = 0;
    const auto controller = [&](long k, double t, const Eigen::Vector4d& measured) {
      if (!ours()) return dfki.command(t, measured)(joint_);
      const Eigen::Vector4d y = sensed ? estimator.update(k, measured.head<2>(), last, k < s.samples() ? 0 : 1) : measured;
      if (k < s.samples()) return last = s.u[k] - K_.K[k].dot(y - s.x[k]);
      Eigen::Vector4d e = y - goal_;
      e(0) = wrap_to_upright(e(0)), e(1) = wrap_to_upright(e(1));
      return last = -K_goal_.dot(e);
    };
    const Eigen::Vector4d x0 = ours() ? s.x.front() : Eigen::Map<const Eigen::Vector4d>(c_.plant.chain_case.start.data());
    return fly_realaigym(plant, joint_, x0, controller, conditions(i, seed), c_.run);
  }

 private:
  using EstimatorPlant = PlantEstimatorModel<ChainModel<2>>;
  bool ours() const { return ours_; }  // swingup's TVLQR, not the port of theirs
  // Run i's conditions: its noise from its own stream, its pulses from the seed's.
  RealAiGymConditions conditions(size_t i, std::uint64_t seed) const {
    const Run& r = runs_[i];
    RealAiGymConditions x;
    x.noise = CounterRng{seed, 0x7265616c00ULL + i};  // "real", one stream per run
    if (r.category == kVelocityNoise) x.velocity_sigma = r.value;
    if (r.category == kTorqueNoise) x.torque_sigma = r.value;
    if (r.category == kResponse) x.response = r.value;
    if (r.category == kDelay) x.delay_steps = static_cast<int>(std::lround(r.value / c_.run.dt));
    if (r.category == kPerturbation)
      x.pulses = c_.replay.empty() ? draw_pulses(c_, CounterRng{seed, 0x70756c7365ULL}, r.level, joint_) : c_.replay[r.level][joint_];  // "pulse"
    return x;
  }
  RealAiGymConfig c_;
  bool ours_;
  ChainParams<2> p_;
  ChainModel<2> plant_;
  int joint_;
  std::vector<Run> runs_;
  Eigen::Vector4d goal_;
  ChainTvlqr<2> K_;
  Eigen::Matrix<double, 1, 4> K_goal_ = Eigen::Matrix<double, 1, 4>::Zero();
  DfkiTvlqr theirs_;
  BasicEstimatorDesign<EstimatorPlant> estimator_;
};

nlohmann::json realaigym_results(nlohmann::json head, const std::vector<RealAiGymOutcome>& runs) {
  double overall = 0;
  int categories = 0;
  for (int cat = 0; cat < kCategories; ++cat) {
    std::vector<std::vector<bool>> levels;
    nlohmann::json grid = nlohmann::json::array();
    for (size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].category != kCategoryNames[cat]) continue;
      if (levels.empty() || i == 0 || runs[i - 1].category != runs[i].category || runs[i - 1].level != runs[i].level)
        levels.emplace_back(), grid.push_back(nlohmann::json::array());
      levels.back().push_back(runs[i].success);
      grid.back().push_back(runs[i].success);
      if (cat == kModel) head["model_runs"][runs[i].parameter].push_back(runs[i].success);  // by parameter, as theirs are listed
    }
    if (levels.empty()) continue;
    const double score = realaigym_score(levels);
    head["scores"][kCategoryNames[cat]] = score, head["successes"][kCategoryNames[cat]] = grid;
    overall += score, ++categories;
  }
  head["scores"]["overall"] = categories ? overall / categories : NAN;
  return head;
}

nlohmann::json run_realaigym(const RealAiGymConfig& c, std::uint64_t seed, int threads) {
  const RealAiGymProtocol protocol(c);
  const std::vector<Run>& runs = protocol.runs();
  std::vector<char> ok(runs.size());
  parallel_for(static_cast<long>(runs.size()), threads,
               [&](long i) { ok[i] = realaigym_success(protocol.fly(static_cast<size_t>(i), seed), c.run); });
  std::vector<RealAiGymOutcome> out;
  for (size_t i = 0; i < runs.size(); ++i) out.push_back({kCategoryNames[runs[i].category], runs[i].level, runs[i].parameter, ok[i] != 0});
  return realaigym_results({{"benchmark", c.name}, {"plant", c.plant.name}, {"controller", c.controller}, {"seed", seed}, {"runs", runs.size()}}, out);
}

bool is_realaigym_file(const std::string& path) {
  try {
    const TomlDocument doc(path);
    return doc.root().has("realaigym");
  } catch (const ConfigError&) {
    return false;
  }
}

namespace {
// The resolved config, as the manifest records it (a resume or a shard compares it).
nlohmann::json realaigym_json(const RealAiGymConfig& c) {
  nlohmann::json model = nlohmann::json::object();
  for (const RealAiGymParameter& p : c.model) model[p.name] = p.values;
  nlohmann::json j = {{"kind", "realaigym"}, {"path", c.path}, {"name", c.name}, {"plant", c.plant.name}, {"controller", c.controller},
                      {"trials", c.repetitions}, {"dt", c.run.dt}, {"t_final", c.run.t_final}, {"tolerance", c.run.tolerance},
                      {"torque_limit", c.run.torque_limit}, {"model", model}, {"velocity_noise", c.velocity_sigmas},
                      {"torque_noise", c.torque_sigmas}, {"response", c.responses}, {"delay", c.delays},
                      {"perturbation", {{"runs", c.perturbation_runs}, {"replayed", !c.replay.empty()}}}};
  // Everything else that decides a run (the plant's values, the nominal, the pulses' recipe
  // or replay, [dfki_tvlqr], [sensing], [balance]) is in these files' contents.
  for (const std::string& f : c.inputs) j["inputs"].push_back({{"file", f}, {"digest", content_digest(read_file(f))}});
  if (c.controller == "tvlqr")
    j["tvlqr"] = {{"q_angle", c.weights.angle}, {"q_velocity", c.weights.velocity}, {"r", c.weights.input}},
    j["estimator"] = to_string(c.sensing.estimator);
  // What every sweep's summary names (the report reads them): the pipeline, the case, the
  // scenarios (here the categories).
  j["pipelines"] = {c.controller};
  j["cases"] = {{{"name", c.plant.name}, {"torque_limit", c.run.torque_limit}, {"input_unit", "N m"}}};
  j["scenarios"] = nlohmann::json::array();
  for (const char* k : kCategoryNames) j["scenarios"].push_back({{"name", k}});
  if (c.balance) j["balance"] = {{"q_angle", c.balance->angle}, {"q_velocity", c.balance->velocity}, {"r", c.balance->input}};
  return j;
}
}  // namespace

SweepPlan sweep_plan(const RealAiGymConfig& c) {
  auto protocol = std::make_shared<const RealAiGymProtocol>(c);
  const std::vector<Run>& runs = protocol->runs();
  std::vector<PlanCell> cells;
  std::vector<size_t> first;  // per cell, its first run
  std::map<std::string, int> values;  // model cells so far, per parameter
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    const bool pulses = r.category == kPerturbation;
    if (i > 0 && runs[i - 1].category == r.category && (pulses || runs[i - 1].level == r.level)) {
      ++cells.back().trials;
      continue;
    }
    const std::string cat = kCategoryNames[r.category];
    PlanCell k;
    const int index = r.category == kModel ? values[r.parameter]++ : r.level;
    k.id = pulses ? cat : cat + "/" + (r.category == kModel ? r.parameter + "/" : "") + std::to_string(index);
    k.pipeline = c.controller, k.case_name = c.plant.name, k.scenario = cat;
    k.parameter = r.category == kModel ? r.parameter : cat;
    k.level = r.value, k.trials = 1;
    cells.push_back(k), first.push_back(i);
  }
  std::vector<std::string> ids;
  for (const PlanCell& k : cells) ids.push_back(k.id);
  const auto run = [protocol, first, ids](int cell, int trial, std::uint64_t seed) {
    const size_t i = first[static_cast<size_t>(cell)] + static_cast<size_t>(trial);
    nlohmann::json row = {{"cell", ids[static_cast<size_t>(cell)]}, {"trial", trial}};
    try {
      const Eigen::Vector4d x = protocol->fly(i, seed);
      const bool ok = realaigym_success(x, protocol->config().run);
      Eigen::Vector4d e = wrap_angles_top(x) - Eigen::Vector4d(M_PI, 0, 0, 0);
      row["success"] = ok;
      row["failure"] = ok ? "" : !x.allFinite() ? "diverged (the state left the finite numbers)" : "outside the tolerance at the end";
      row["metrics"] = x.allFinite() ? nlohmann::json{{"final_error_l1", e.lpNorm<1>()}} : nlohmann::json(nullptr);
    } catch (const std::exception& ex) {
      row["success"] = false, row["failure"] = std::string("error: ") + ex.what(), row["metrics"] = nullptr;
    }
    return row;
  };
  return {c.path, c.name, c.repetitions, std::move(cells), realaigym_json(c), run, nullptr};  // a trial at a time
}

}  // namespace swingup::mc
