#include "chain_sweep.hpp"

#include "swingup/io/sensing_config.hpp"
#include "swingup/numerics/riccati.hpp"

#include <algorithm>
#include <map>
#include <cmath>
#include <set>
#include <stdexcept>

#include "swingup/files/config_reader.hpp"
#include "swingup/optimisation/switching_cost.hpp"
#include "sweep_config.hpp"
#include "trial.hpp"

namespace swingup::mc {

namespace {
void record(ChainTrialDraw& d, const char* name, int i, double v) { d.sampled[name + std::to_string(i + 1)] = v; }
}  // namespace

// The table's order keys the streams (16 g + i): new groups go last. Relative groups
// record the varied value (the nominal times the drawn factor).
const std::vector<ChainGroup>& chain_groups() {
  using D = GroupDraw;
  using S = ChainSpread;
  using T = ChainTrialDraw;
  constexpr GroupScope once = GroupScope::Once, link = GroupScope::PerLink;
  static const std::vector<ChainGroup> table = {
      {"mass", &S::mass, D::Relative, link, 0, false, [](T& d, int i, double f) { record(d, "mass", i, d.nominal.mass[i] * (d.variation.mass[i] = f)); }},
      {"length", &S::length, D::Relative, link, 0, false,
       [](T& d, int i, double f) { record(d, "length", i, d.nominal.length[i] * (d.variation.length[i] = f)); }},
      {"com", &S::com, D::Relative, link, 0, false,  // r moves with the length (drawn before) and by its own factor
       [](T& d, int i, double f) { record(d, "com", i, d.nominal.com[i] * d.variation.length[i] * (d.variation.com[i] = f)); }},
      {"inertia", &S::inertia, D::Relative, link, 0, false,
       [](T& d, int i, double f) { record(d, "inertia", i, d.nominal.inertia[i] * (d.variation.inertia[i] = f)); }},
      {"gravity", &S::gravity, D::Relative, once, 0, false, [](T& d, int, double f) { d.sampled["g"] = d.nominal.gravity * (d.variation.gravity = f); }},
      {"viscous", &S::viscous, D::Uniform, link, 100.0, false, [](T& d, int i, double v) { record(d, "viscous", i, d.variation.viscous[i] = v); }},
      {"coulomb", &S::coulomb, D::Uniform, link, 1000.0, false, [](T& d, int i, double v) { record(d, "coulomb", i, d.variation.coulomb[i] = v); }},
      {"q_noise", &S::q_noise, D::Fixed, once, 3.15, true, [](T& d, int, double v) { d.sampled["q_noise"] = d.q_noise = v; }},
      {"dq_noise", &S::dq_noise, D::Fixed, once, 100.0, true, [](T& d, int, double v) { d.sampled["dq_noise"] = d.dq_noise = v; }},
      {"torque_noise", &S::torque_noise, D::Fixed, once, 1e4, true, [](T& d, int, double v) { d.sampled["torque_noise"] = d.torque_noise = v; }},
      {"delay", &S::delay, D::Uniform, once, 1.0, true, [](T& d, int, double v) {  // whole samples of the nominal
         d.delay_samples = static_cast<int>(std::lround(v * d.sample_hz));
         d.sampled["delay"] = d.delay_samples / d.sample_hz;
       }},
      {"initial_error", &S::initial_error, D::Symmetric, link, 3.15, false,
       [](T& d, int i, double v) { record(d, "q0_offset", i, d.q0_offset[i] = v); }},
      {"torque_limit", &S::torque_limit, D::Relative, once, 0, false,
       [](T& d, int, double f) { d.sampled["torque_limit"] = d.nominal.torque_limit * (d.torque_limit_factor = f); }},
      {"lag", &S::lag, D::Uniform, once, 10.0, true, [](T& d, int, double v) { d.sampled["lag"] = d.lag = v; }},
  };
  return table;
}

bool is_chain_sweep_file(const std::string& path) {
  try {
    const TomlDocument doc(path);
    return !doc.root().array_of_tables("case").empty();
  } catch (const ConfigError&) {
    return false;
  }
}

namespace {
template <class Params>
auto design_case(const ChainSweepConfig& s, const ChainPlantConfig& plant, const Params& p, const std::string& nominal_file) {
  using Plant = decltype(make_model(p));
  constexpr int N = Plant::kDof;
  ChainDesign<Plant> d;
  d.model = make_model(p);
  try {
    d.joint = single_actuated_joint(d.model);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(plant.file, "plant.actuated", std::string(e.what()) + " (a chain sweep flies one actuated joint)");
  }
  d.nominal = read_chain_nominal_file<N>(nominal_file, plant.name, plant.chain_case);
  d.tvlqr = design_chain_tvlqr(d.model, d.joint, d.nominal.samples, d.nominal.steps, s.weights);
  for (int i = 0; i < 2 * N; ++i) d.goal(i) = plant.chain_case.target[i];
  return d;
}

// What a trial's draws cannot be allowed to break, checked at the highest level: a centre
// of mass beyond its (stretched) link, a delay longer than a flight holds.
template <class Plant>
void check_case(const TableReader& t, const ChainSweepConfig& s, const ChainPlantConfig& plant, const ChainDesign<Plant>& d) {
  const double worst = s.levels.back() / 100.0 * (s.distribution == Distribution::Uniform ? 1.0 : kNormalLimit);
  const PlantNominalValues p = nominal_values(d.model.params);
  for (int i = 0; i < Plant::kDof; ++i)
    if (p.length[i] > 0 && p.com[i] * (1.0 + s.spread.com * worst) > p.length[i])
      t.fail("perturbations.com", "= " + std::to_string(s.spread.com) + " can move body " + std::to_string(i + 1) + "'s centre of mass (r = " +
                                      std::to_string(p.com[i]) + " m) beyond its length (" + std::to_string(p.length[i]) + " m) in " + plant.file +
                                      " at level " + std::to_string(s.levels.back()) + " %; allowed: r (1 + spread x level / 100) <= L");
  if (s.spread.torque_limit > 0 && plant.chain_case.torque_limit <= 0)
    t.fail("perturbations.torque_limit", "= " + std::to_string(s.spread.torque_limit) + ", but " + plant.file +
                                             " has no torque limit to perturb (case.torque_limit = 0); allowed: 0 for this plant");
  const double hz = d.nominal.samples.samples() / d.nominal.samples.T;
  if (std::lround(s.spread.delay * s.levels.back() / 100.0 * hz) > kMaxChainDelay)
    t.fail("perturbations.delay", "= " + std::to_string(s.spread.delay) + " s is more than " + std::to_string(kMaxChainDelay) +
                                      " samples of the nominal of " + plant.file + " (" + std::to_string(hz) +
                                      " Hz) at level " + std::to_string(s.levels.back()) + " %; allowed: at most " +
                                      std::to_string(kMaxChainDelay / hz) + " s");
}

// An options struct's validate() as the ConfigError of the table's key (`keys`: the
// fields whose key is spelt otherwise).
template <class Check>
void validated(const TableReader& t, const Check& check, const std::map<std::string, std::string>& keys = {}) {
  try {
    check();
  } catch (const InvalidOption& e) {
    const auto it = keys.find(e.field);
    t.fail(it == keys.end() ? e.field : it->second, e.problem());
  }
}

void read_sweep_table(TableReader t, ChainSweepConfig& c) {
  c.name = t.name_or("name", "chain-sweep");
  if (c.name.empty() || c.name.find('/') != std::string::npos) t.fail("name", "= \"" + c.name + "\"; expected a non-empty name without '/'");
  c.trials = static_cast<int>(t.integer("trials", 1, 10000000));
  c.one_at_a_time = t.choice_or("mode", "joint", {"joint", "one_at_a_time"}) == "one_at_a_time";
  c.distribution = t.enum_or("distribution", Distribution::Uniform, kDistributionNames);
  c.pipelines = t.strings_or("pipelines", {"tvlqr"}, kChainPipelines);
  if (c.pipelines.empty()) t.fail("pipelines", "is empty; allowed: some of \"tvlqr\", \"feedforward\"");
  for (size_t i = 1; i < c.pipelines.size(); ++i)
    if (std::find(c.pipelines.begin(), c.pipelines.begin() + static_cast<long>(i), c.pipelines[i]) != c.pipelines.begin() + static_cast<long>(i))
      t.fail("pipelines", "names \"" + c.pipelines[i] + "\" twice; allowed: each pipeline once");
  c.levels = t.number_list("levels", Range::closed(0.0, 100.0));
  std::sort(c.levels.begin(), c.levels.end());
  if (c.levels.empty()) t.fail("levels", "is empty; expected perturbation levels in % (e.g. [0, 5, 10])");
  for (size_t i = 1; i < c.levels.size(); ++i)
    if (level_id(c.levels[i]) == level_id(c.levels[i - 1]))
      t.fail("levels", "holds two levels that are both \"" + level_id(c.levels[i]) + "\" in cell ids; allowed: distinct levels");
  // The defaults and the ranges are ChainFlightOptions' (its validate(), as the key).
  c.flight.balance = t.number_or("balance", c.flight.balance, Range::any());
  c.flight.angle_tolerance = t.number_or("angle_tolerance", c.flight.angle_tolerance, Range::any());
  c.flight.velocity_tolerance = t.number_or("velocity_tolerance", c.flight.velocity_tolerance, Range::any());
  validated(t, [&] { c.flight.validate(); });
  t.finish();
}

void read_tvlqr_table(TableReader t, ChainLqrWeights& w) {
  w.angle = t.number_or("q_angle", w.angle, Range::any());  // ranges: ChainLqrWeights::validate
  w.velocity = t.number_or("q_velocity", w.velocity, Range::any());
  w.input = t.number_or("r", w.input, Range::any());
  validated(t, [&] { w.validate(); }, {{"angle", "q_angle"}, {"velocity", "q_velocity"}, {"input", "r"}});
  t.finish();
}

ChainTrialDraw draw_chain_trial(const ChainSweepConfig& s, const PlanCell& cell, const ChainSweepCase& cs, size_t scenario,
                                int trial, std::uint64_t seed) {
  ChainTrialDraw d;
  int links = 0;
  std::visit(
      [&](const auto& design) {
        links = std::decay_t<decltype(design.model)>::kDof;
        static_cast<PlantNominalValues&>(d.nominal) = nominal_values(design.model.params);
        d.sample_hz = design.nominal.samples.samples() / design.nominal.samples.T;
      },
      cs.design);
  d.nominal.torque_limit = cs.plant.chain_case.torque_limit;
  const CounterRng rng{seed, cell_key(cell.id)};
  draw_groups(chain_groups(), s.spread, cell.level, cell.parameter, s.distribution, rng, trial, links, d);
  d.steps = draw_scenario(s.scenarios[scenario], rng, trial, d.sampled);
  return d;
}

nlohmann::json metrics_json(const ChainFlightResult& r, int links) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  auto per_state = [&](const std::array<double, 8>& a) {
    nlohmann::json j = nlohmann::json::array();
    for (int i = 0; i < 2 * links; ++i) j.push_back(num(a[i]));
    return j;
  };
  nlohmann::json m = {{"max_torque", num(r.max_commanded_torque)},    {"max_applied_torque", num(r.max_torque)},
          {"saturated_fraction", num(r.saturated_fraction)}, {"state_error_at_switch_l1", num(r.switch_error_l1)},
          {"final_error_l1", num(r.final_error_l1)},       {"settle_time", num(r.settle_time)},
          {"final_angle_error", num(r.final_angle_error)}, {"final_velocity", num(r.final_velocity)}};
  if (r.sensed) {  // sensing on, as the APP's rows: per state [q, dq]
    m["estimation_error_max"] = per_state(r.estimation_error_max);
    m["estimation_error_rms"] = per_state(r.estimation_error_rms);
  }
  return m;
}

struct ChainCellRef {
  PlanCell cell;
  int case_index, scenario_index;
  bool feedback;
};

std::vector<ChainCellRef> chain_cells(const ChainSweepConfig& s) {
  std::vector<ChainCellRef> out;
  const std::vector<std::string> params = perturbed_groups(chain_groups(), s.spread, s.one_at_a_time);
  for (const std::string& pipeline : s.pipelines)
    for (size_t c = 0; c < s.cases.size(); ++c)
      for (const std::string& par : params)
        for (double level : s.levels)
          for (size_t sc = 0; sc < s.scenarios.size(); ++sc) {
            const std::string& plant = s.cases[c].name, &scenario = s.scenarios[sc].name;
            out.push_back({{pipeline + "/" + plant + "/" + par + "/" + level_id(level) + "/" + scenario, pipeline, plant, par,
                            scenario, level},
                           static_cast<int>(c), static_cast<int>(sc), pipeline == "tvlqr"});
          }
  return out;
}

nlohmann::json run_chain_trial(const ChainSweepConfig& s, const ChainCellRef& ref, int trial, std::uint64_t seed) {
  const ChainSweepCase& cs = s.cases[ref.case_index];
  const ChainTrialDraw d = draw_chain_trial(s, ref.cell, cs, static_cast<size_t>(ref.scenario_index), trial, seed);
  nlohmann::json row = {{"cell", ref.cell.id}, {"trial", trial}, {"sampled", d.sampled}};
  try {
    std::visit(
        [&](const auto& design) {
          using Plant = std::decay_t<decltype(design.model)>;
          constexpr int N = Plant::kDof;
          const Plant plant = make_model(varied(design.model.params, d.variation));
          ChainTrialInputs<Plant> in = ChainTrialInputs<Plant>::nominal(cs.plant.chain_case, design.nominal.samples);
          for (int i = 0; i < N; ++i) in.x0(i) += d.q0_offset[i];
          in.torque_limit *= d.torque_limit_factor;
          in.q_noise = d.q_noise, in.dq_noise = d.dq_noise, in.torque_noise = d.torque_noise;
          in.delay_samples = d.delay_samples;
          in.lag = d.lag;
          in.rate_limit = s.rate_limit;
          in.sensing = &design.estimator;
          in.noise = CounterRng{seed ^ 0xA5A5A5A5A5A5A5A5ULL, cell_key(ref.cell.id) + 0x9E3779B97F4A7C15ULL * (trial + 1)};
          in.feedback = ref.feedback;
          in.n_steps = static_cast<int>(d.steps.size());  // the reader bounds it by kMaxChainSteps
          for (int i = 0; i < in.n_steps; ++i)
            in.steps[i] = {d.steps[i].joint, d.steps[i].amplitude, d.steps[i].t_on, d.steps[i].t_off};
          ChainFlightOptions fo = s.flight;
          fo.steps = design.nominal.steps;
          const ChainFlightResult r = fly_chain(plant, design.joint, design.nominal.samples, design.tvlqr, fo, in, design.goal);
          row["success"] = r.success;
          row["failure"] = r.success ? "" : !r.finite ? "diverged (the state left the finite numbers)"
                                                      : "not within the tolerances at the end";
          row["metrics"] = metrics_json(r, N);
        },
        cs.design);
  } catch (const std::exception& e) {  // a drawn plant that is not one (InvalidParameter)
    row["success"] = false;
    row["failure"] = std::string("error: ") + e.what();
    row["metrics"] = nullptr;
  }
  return row;
}

nlohmann::json chain_sweep_json(const ChainSweepConfig& s) {
  nlohmann::json cases = nlohmann::json::array();
  for (const ChainSweepCase& c : s.cases)
    std::visit(
        [&](const auto& d) {
          cases.push_back({{"file", c.plant_path}, {"nominal", c.nominal_path}, {"name", c.name}, {"plant", c.plant.name},
                           {"sensing", sensing_json(d.estimator.p)},
                           {"links", std::decay_t<decltype(d.model)>::kDof}, {"kind", kind_of(d.model)},
                           {"input_unit", std::decay_t<decltype(d.model)>::is_angle(d.joint) ? "N m" : "N"}, {"actuated_joint", d.joint + 1},
                           {"torque_limit", c.plant.chain_case.torque_limit}, {"samples", d.nominal.samples.samples()},
                           {"duration", d.nominal.samples.T}, {"steps_per_sample", d.nominal.steps}});
        },
        c.design);
  return {{"kind", "chain"},
          {"name", s.name},
          {"path", s.path},
          {"trials", s.trials},
          {"mode", s.one_at_a_time ? "one_at_a_time" : "joint"},
          {"distribution", name_of(kDistributionNames, s.distribution)},
          {"levels", s.levels},
          {"pipelines", s.pipelines},
          {"cases", cases},
          {"perturbations", spreads_json(chain_groups(), s.spread)},
          {"scenarios", scenarios_json(s.scenarios)},
          {"actuator", {{"rate_limit", s.rate_limit}}},
          {"flight", {{"balance", s.flight.balance}, {"angle_tolerance", s.flight.angle_tolerance},
                      {"velocity_tolerance", s.flight.velocity_tolerance}}},
          {"tvlqr", {{"q_angle", s.weights.angle}, {"q_velocity", s.weights.velocity}, {"r", s.weights.input}}}};
}

// [[sensing]] entries: each case runs once per entry, as the case "<plant>@<entry>", the
// controller acting on the entry's estimate (designed here, once per case and entry).
void expand_sensing(TableReader& root, ChainSweepConfig& c) {
  std::vector<TableReader> entries = root.array_of_tables("sensing");
  if (entries.empty()) return;
  std::vector<std::string> names;
  for (TableReader& e : entries) {
    const std::string name = e.name_or("name", "");
    if (name.empty() || name.find_first_of("/@") != std::string::npos ||
        std::find(names.begin(), names.end(), name) != names.end())
      e.fail("name", "= \"" + name + "\"; allowed: a non-empty name without '/' or '@', each entry its own");
    names.push_back(name);
  }
  std::vector<ChainSweepCase> expanded;
  for (const ChainSweepCase& base : c.cases)
    for (size_t k = 0; k < entries.size(); ++k) {
      ChainSweepCase cs = base;
      cs.name = base.plant.name + "@" + names[k];
      std::visit(
          [&](auto& d) {
            using Plant = std::decay_t<decltype(d.model)>;
            constexpr int N = Plant::kDof;
            const double hz = d.nominal.samples.samples() / d.nominal.samples.T;
            const BasicSensingParams<N> p = read_sensing<N>(entries[k], hz, "the nominal's sample rate");
            try {
              d.estimator = design_estimator(p, PlantEstimatorModel<Plant>{d.model, d.joint}, d.goal, hz, cs.plant.chain_case.torque_limit);
            } catch (const RiccatiError& err) {
              entries[k].fail("estimator", std::string("= \"observer\" cannot be designed for ") + base.plant.name + ": " + err.what());
            }
          },
          cs.design);
      expanded.push_back(std::move(cs));
    }
  c.cases = std::move(expanded);
}

// [actuator]: what the actuated joint's drive adds to the plant file's torque limit.
void read_actuator_table(TableReader t, ChainSweepConfig& c) {
  c.rate_limit = t.number_or("rate_limit", 0.0, Range::closed(0.0, 1e9));
  t.finish();
}

// [[scenario]]: named sets of torque steps, each step on a joint every case has, at most
// kMaxChainSteps a scenario; "none" when the sweep names none.
void read_scenarios(TableReader& root, ChainSweepConfig& c) {
  int joints = 4;
  for (const ChainSweepCase& cs : c.cases) joints = std::min(joints, dof_of(cs.plant.params));
  for (TableReader& t : root.array_of_tables("scenario")) {
    Scenario sc = parse_scenario(t, joints);
    if (sc.steps.size() > static_cast<size_t>(kMaxChainSteps))
      t.fail("step", "has " + std::to_string(sc.steps.size()) + " steps; allowed: at most " + std::to_string(kMaxChainSteps));
    for (const Scenario& o : c.scenarios)
      if (o.name == sc.name) t.fail("name", "= \"" + sc.name + "\" is used twice; scenario names must be unique");
    c.scenarios.push_back(std::move(sc));
  }
  if (c.scenarios.empty()) c.scenarios.push_back({"none", {}});
}
}  // namespace

ChainSweepConfig load_chain_sweep_config(const std::string& path) {
  const TomlDocument doc(path);
  TableReader root = doc.root();
  ChainSweepConfig c;
  c.path = path;
  read_sweep_table(root.table("sweep"), c);
  read_tvlqr_table(root.table("tvlqr", true), c.weights);
  read_spreads(root.table("perturbations", true), chain_groups(), c.levels.back(), c.distribution, c.spread);
  std::set<std::string> names;
  for (TableReader& e : root.array_of_tables("case")) {
    ChainSweepCase cs;
    cs.plant_path = e.string_or("plant", "");
    cs.nominal_path = e.string_or("nominal", "");
    const std::string plant_file = e.path_or("plant", ""), nominal_file = e.path_or("nominal", "");
    if (cs.plant_path.empty()) e.fail("plant", "missing; expected a plant file (configs/plants/)");
    if (cs.nominal_path.empty()) e.fail("nominal", "missing; expected its chain nominal (swingup collocate on the plant file)");
    e.finish();
    cs.plant = load_chain_config(plant_file);
    cs.name = cs.plant.name;
    if (cs.plant.name.find('/') != std::string::npos || !names.insert(cs.plant.name).second)
      e.fail("plant", "names " + plant_file + ", whose plant.name \"" + cs.plant.name +
                          "\" is used twice or contains '/'; allowed: each plant once, names without '/'");
    std::visit(
        [&](const auto& p) {
          auto d = design_case(c, cs.plant, p, nominal_file);
          check_case(root, c, cs.plant, d);
          cs.design = std::move(d);
        },
        cs.plant.params);
    c.cases.push_back(std::move(cs));
  }
  if (c.cases.empty()) root.fail("case", "is missing; expected [[case]] tables with plant and nominal");
  expand_sensing(root, c);
  read_actuator_table(root.table("actuator", true), c);
  read_scenarios(root, c);
  root.finish();
  const std::vector<ChainCellRef> cells = chain_cells(c);
  const double trials = static_cast<double>(cells.size()) * c.trials;
  if (trials > kMaxSweepTrials)
    throw ConfigError(path, "sweep.trials", "= " + std::to_string(c.trials) + " gives " + std::to_string(static_cast<long>(trials)) +
                                                " trials; allowed: cells x trials <= 500000 (split the grid into several sweeps)");
  double samples = 0;  // the sum over the trials of the samples each flies, as for the APP's sweeps
  for (const ChainCellRef& x : cells)
    std::visit([&](const auto& d) { samples += c.trials * (d.nominal.samples.samples() + c.flight.balance * d.nominal.samples.samples() / d.nominal.samples.T); },
               c.cases[x.case_index].design);
  if (samples > kMaxSweepSamples)
    throw ConfigError(path, "sweep.trials", "= " + std::to_string(c.trials) + " flies " + std::to_string(samples) +
                                                " samples; allowed: at most 1e11 per sweep (fewer trials or cells, a shorter balance)");
  return c;
}

ChainExample chain_example(const ChainSweepConfig& s, size_t c, const std::string& pipeline) {
  const ChainSweepCase& cs = s.cases.at(c);
  ChainExample ex;
  ex.plant = cs.name, ex.pipeline = pipeline, ex.torque_limit = cs.plant.chain_case.torque_limit;
  std::visit(
      [&](const auto& d) {
        using Plant = std::decay_t<decltype(d.model)>;
        constexpr int N = Plant::kDof;
        ex.links = N, ex.actuated_joint = d.joint, ex.switch_time = d.nominal.samples.T;
        for (int i = 0; i < N; ++i) ex.angle[i] = Plant::is_angle(i);
        ChainTrialInputs<Plant> in = ChainTrialInputs<Plant>::nominal(cs.plant.chain_case, d.nominal.samples);
        in.feedback = pipeline != "feedforward";
        in.rate_limit = s.rate_limit;
        in.sensing = &d.estimator;
        ChainFlightOptions fo = s.flight;
        fo.steps = d.nominal.steps;
        ex.result = fly_chain(d.model, d.joint, d.nominal.samples, d.tvlqr, fo, in, d.goal, &ex.trace);
        const int n = d.nominal.samples.samples();
        for (int k = 0; k <= n; ++k) {
          ChainTraceRow r;
          r.t = k * d.nominal.samples.T / n;
          for (int j = 0; j < 2 * N; ++j) r.x[j] = d.nominal.samples.x[k](j);
          if (k < n) r.command = r.applied = d.nominal.samples.u[k];
          ex.reference.push_back(r);
        }
      },
      cs.design);
  return ex;
}

SweepPlan sweep_plan(const ChainSweepConfig& s) {
  const std::vector<ChainCellRef> cells = chain_cells(s);
  std::vector<PlanCell> plan;
  for (const ChainCellRef& c : cells) plan.push_back(c.cell);
  return {s.path, s.name, s.trials, std::move(plan), chain_sweep_json(s),
          [&s, cells](int cell, int trial, std::uint64_t seed) { return run_chain_trial(s, cells[cell], trial, seed); },
          nullptr};  // a trial at a time: the chains' loop has no lanes (yet)
}

}  // namespace swingup::mc
