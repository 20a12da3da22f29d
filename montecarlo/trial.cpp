#include "trial.hpp"

#include <cmath>

#include "swingup/io/closed_loop_io.hpp"
#include "swingup/io/params_json.hpp"

namespace swingup::mc {

std::uint64_t cell_key(const std::string& id) { return fnv1a(id); }

std::vector<StepDisturbance> draw_scenario(const Scenario& sc, const CounterRng& rng, int trial, nlohmann::json& sampled) {
  std::vector<StepDisturbance> out;
  for (size_t k = 0; k < sc.steps.size(); ++k) {
    const DisturbanceDraw& dd = sc.steps[k];
    auto u = [&](int i) { return rng.uniform(trial, 1000 + 8 * k + i); };
    StepDisturbance st;
    st.joint = dd.joint;
    st.amplitude = dd.amplitude_lo + u(0) * (dd.amplitude_hi - dd.amplitude_lo);
    st.t_on = dd.onset_lo + u(1) * (dd.onset_hi - dd.onset_lo);
    st.t_off = st.t_on + dd.duration_lo + u(2) * (dd.duration_hi - dd.duration_lo);
    out.push_back(st);
    const std::string key = "step" + std::to_string(k + 1) + "_";
    sampled[key + "joint"] = st.joint + 1;
    sampled[key + "amplitude"] = st.amplitude;
    sampled[key + "onset"] = st.t_on;
    sampled[key + "duration"] = st.t_off - st.t_on;
  }
  return out;
}

nlohmann::json scenarios_json(const std::vector<Scenario>& scenarios) {
  nlohmann::json sc = nlohmann::json::array();
  for (const Scenario& x : scenarios) {
    nlohmann::json steps = nlohmann::json::array();
    for (const DisturbanceDraw& d : x.steps)
      steps.push_back({{"joint", d.joint + 1},
                       {"amplitude", {d.amplitude_lo, d.amplitude_hi}},
                       {"onset", {d.onset_lo, d.onset_hi}},
                       {"duration", {d.duration_lo, d.duration_hi}}});
    sc.push_back({{"name", x.name}, {"steps", steps}});
  }
  return sc;
}

namespace {
void record(TrialDraw& d, const std::string& name, int i, double v) { d.sampled[name + std::to_string(i + 1)] = v; }
}  // namespace

// The table's order keys the streams (16 g + i): new groups go last.
const std::vector<AppGroup>& app_groups() {
  using D = GroupDraw;
  using S = PerturbationSpread;
  constexpr GroupScope once = GroupScope::Once, link = GroupScope::PerLink;
  static const std::vector<AppGroup> table = {
      {"mass", &S::mass, D::Relative, link, 0, false, [](TrialDraw& d, int i, double f) { record(d, "mass", i, d.plant.m(i) *= f); }},
      {"inertia", &S::inertia, D::Relative, link, 0, false, [](TrialDraw& d, int i, double f) { record(d, "inertia", i, d.plant.J(i) *= f); }},
      {"com", &S::com, D::Relative, link, 0, false, [](TrialDraw& d, int i, double f) { record(d, "com", i, d.plant.l(i) *= f); }},
      {"length", &S::length, D::Relative, link, 0, false, [](TrialDraw& d, int i, double f) { record(d, "length", i, d.plant.L(i) *= f); }},
      {"gravity", &S::gravity, D::Relative, once, 0, false, [](TrialDraw& d, int, double f) { d.sampled["g"] = d.plant.g *= f; }},
      {"viscous", &S::viscous, D::Uniform, link, 100.0, false,
       [](TrialDraw& d, int i, double v) { record(d, "viscous", i, d.imperfections.viscous(i) = v); }},
      {"coulomb", &S::coulomb, D::Uniform, link, 1000.0, false,
       [](TrialDraw& d, int i, double v) { record(d, "coulomb", i, d.imperfections.coulomb(i) = v); }},
      {"q_noise", &S::q_noise, D::Fixed, once, 3.15, true, [](TrialDraw& d, int, double v) { d.sampled["q_noise"] = d.imperfections.q_noise = v; }},
      {"dq_noise", &S::dq_noise, D::Fixed, once, 100.0, true, [](TrialDraw& d, int, double v) { d.sampled["dq_noise"] = d.imperfections.dq_noise = v; }},
      {"torque_noise", &S::torque_noise, D::Fixed, once, 1e4, true,
       [](TrialDraw& d, int, double v) { d.sampled["torque_noise"] = d.imperfections.torque_noise = v; }},
      {"delay", &S::delay, D::Uniform, once, 1.0, true, [](TrialDraw& d, int, double v) {  // whole control periods
         d.imperfections.delay_samples = static_cast<int>(std::lround(v * d.rate_hz));
         d.sampled["delay"] = d.imperfections.delay_samples / d.rate_hz;
       }},
      {"lag", &S::lag, D::Uniform, once, 10.0, true, [](TrialDraw& d, int, double v) { d.sampled["lag"] = d.imperfections.lag = v; }},
      {"initial_error", &S::initial_error, D::Symmetric, link, 3.15, false,
       [](TrialDraw& d, int i, double v) { d.sampled["q0_" + std::to_string(i + 1)] = d.x0(i) += v; }},
      // relative, like a mass; 0 (none) stays none
      {"torque_limit", &S::torque_limit, D::Relative, once, 0, false,
       [](TrialDraw& d, int, double f) { d.sampled["torque_limit"] = d.torque_limit *= f; }},
  };
  return table;
}

TrialDraw draw_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed) {
  const Config& cfg = s.cases[cell.case_index];
  TrialDraw d;
  d.plant = cfg.problem.plant;
  d.x0 = cfg.problem.x0;
  d.torque_limit = torque_limit_of(s, cfg);
  d.rate_hz = cfg.closed_loop.rate_hz;  // with the sweep's override applied
  const CounterRng rng{seed, cell_key(cell.id)};
  draw_groups(app_groups(), s.spread, s.levels[cell.level_index], cell.parameter, s.distribution, rng, trial, 3, d);
  // Measurement and torque noise: a key per trial, counters = sample index.
  d.imperfections.noise = CounterRng{seed ^ 0xA5A5A5A5A5A5A5A5ULL, cell_key(cell.id) + 0x9E3779B97F4A7C15ULL * (trial + 1)};
  d.disturbances = draw_scenario(s.scenarios[cell.scenario_index], rng, trial, d.sampled);
  if (d.sampled.is_null()) d.sampled = nlohmann::json::object();
  return d;
}

namespace {
// The row's head (ids and draws) and the trial's closed-loop input.
nlohmann::json row_head(const Cell& cell, int trial, const TrialDraw& d) {
  nlohmann::json row;
  row["cell"] = cell.id;
  row["trial"] = trial;
  row["sampled"] = d.sampled;
  return row;
}
LaneTrial lane_trial(const Config& cfg, const TrialDraw& d) {
  LaneTrial t{d.plant, d.x0, cfg.closed_loop};
  t.options.imperfections = d.imperfections;
  t.options.actuator.torque_limit = d.torque_limit;
  t.options.disturbances = d.disturbances;
  return t;
}
void add_outcome(nlohmann::json& row, const ClosedLoopMetrics* m, const std::string& error) {
  if (m) {
    row["success"] = m->success;
    row["failure"] = m->failure;
    row["metrics"] = metrics_to_json(*m);
  } else {
    row["success"] = false;
    row["failure"] = "error: " + error;
    row["metrics"] = nullptr;
  }
}
}  // namespace

nlohmann::json run_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed) {
  return run_trials(s, cell, {trial}, seed, 1).front();
}

std::vector<nlohmann::json> run_trials(const SweepConfig& s, const Cell& cell, const std::vector<int>& trials,
                                       std::uint64_t seed, int lanes) {
  const Config& cfg = s.cases[cell.case_index];
  std::vector<nlohmann::json> rows;
  std::vector<LaneTrial> batch;
  for (int t : trials) {
    const TrialDraw d = draw_trial(s, cell, t, seed);
    rows.push_back(row_head(cell, t, d));
    batch.push_back(lane_trial(cfg, d));
  }
  const std::vector<LaneOutcome> out = simulate_closed_loop_lanes(batch, s.pipeline(cell.pipeline, cell.case_index), lanes);
  for (size_t i = 0; i < rows.size(); ++i)
    add_outcome(rows[i], out[i].error ? nullptr : &out[i].result.metrics, out[i].error.value_or(""));
  return rows;
}

nlohmann::json sweep_config_json(const SweepConfig& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["path"] = s.path;
  j["trials"] = s.trials;
  j["mode"] = s.one_at_a_time ? "one_at_a_time" : "joint";
  j["distribution"] = name_of(kDistributionNames, s.distribution);
  j["levels"] = s.levels;
  j["rate_hz"] = s.rate_hz;
  j["pipelines"] = s.pipelines;
  nlohmann::json cases = nlohmann::json::array();
  for (size_t i = 0; i < s.cases.size(); ++i)
    cases.push_back({{"file", s.case_paths[i]}, {"name", s.cases[i].name}, {"params", params_to_json(s.cases[i].trajectory)},
                     {"rate_hz", s.cases[i].closed_loop.rate_hz},
                     {"integrator", plant_integrator_json(s.cases[i].closed_loop)},
                     {"sensing", sensing_json(s.cases[i].sensing)}});
  j["cases"] = cases;
  j["perturbations"] = spreads_json(app_groups(), s.spread);
  j["scenarios"] = scenarios_json(s.scenarios);
  return j;
}

SweepPlan sweep_plan(const SweepConfig& s) {
  const std::vector<Cell> cells = enumerate_cells(s);
  std::vector<PlanCell> plan;
  for (const Cell& c : cells)
    plan.push_back({c.id, s.pipelines[c.pipeline], s.cases[c.case_index].name, c.parameter, s.scenarios[c.scenario_index].name,
                    s.levels[c.level_index]});
  return {s.path, s.name, s.trials, std::move(plan), sweep_config_json(s),
          [&s, cells](int cell, int trial, std::uint64_t seed) { return run_trial(s, cells[cell], trial, seed); },
          [&s, cells](int cell, const std::vector<int>& trials, std::uint64_t seed, int lanes) {
            return run_trials(s, cells[cell], trials, seed, lanes);
          }};
}

}  // namespace swingup::mc
