#include "sweep_config.hpp"

#include <unistd.h>

#include "chain_sweep.hpp"
#include "swingup/model/chain_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "swingup/files/config_reader.hpp"

namespace swingup::mc {

std::vector<std::string> parameter_names() {
  std::vector<std::string> n;
  for (const AppGroup& g : app_groups()) n.push_back(g.name);
  return n;
}

std::string level_id(double level) {
  char lv[32];
  std::snprintf(lv, sizeof lv, "%g", level);
  return lv;
}

namespace {
std::string case_id(const SweepConfig& s, size_t c) {
  return s.cases[c].name.empty() ? "case" + std::to_string(c) : s.cases[c].name;
}

// Cell ids must be unique: each pipeline once, levels distinct as the ids print them.
void check_distinct(TableReader& t, const SweepConfig& c) {
  if (c.pipelines.empty()) t.fail("pipelines", "is empty; expected at least one swing-up controller, e.g. [\"nftsmc\"]");
  for (size_t i = 1; i < c.pipelines.size(); ++i)
    if (std::find(c.pipelines.begin(), c.pipelines.begin() + static_cast<long>(i), c.pipelines[i]) !=
        c.pipelines.begin() + static_cast<long>(i))
      t.fail("pipelines", "names \"" + c.pipelines[i] + "\" twice; allowed: each pipeline once");
  for (size_t i = 1; i < c.levels.size(); ++i)
    if (level_id(c.levels[i]) == level_id(c.levels[i - 1]))
      t.fail("levels", "holds two levels that are both \"" + level_id(c.levels[i]) +
                           "\" in cell ids; allowed: distinct levels that differ in their first 6 significant digits");
}

void parse_sweep_table(TableReader t, SweepConfig& c) {
  c.name = t.name_or("name", "sweep");
  c.trials = static_cast<int>(t.integer("trials", 1, 10000000));
  c.rate_hz = t.number_or("rate_hz", -1.0, Range::closed(-1.0, 1e7));
  c.torque_limit = t.number_or("torque_limit", -1.0, Range::closed(-1.0, 1e300));
  if (c.torque_limit < 0 && c.torque_limit != -1.0)
    t.fail("torque_limit", "= " + std::to_string(c.torque_limit) + "; allowed: -1 (keep the cases'), 0 (none) or > 0 [N m]");
  if (t.has("integrator")) c.plant_integrator = t.enum_or("integrator", PlantIntegrator::Fixed, kPlantIntegratorNames);
  c.steps_per_sample = static_cast<int>(t.integer_or("steps_per_sample", -1, 1, kMaxStepsPerSample));
  c.balance_steps_per_sample = static_cast<int>(t.integer_or("balance_steps_per_sample", -1, 1, kMaxStepsPerSample));
  c.rtol = t.number_or("rtol", -1.0, Range::closed(1e-14, 1e-2));
  c.atol = t.number_or("atol", -1.0, Range::closed(1e-16, 1e-2));
  c.success_tolerance_dq = t.number_or("success_tolerance_dq", -1.0, Range::non_negative());
  c.one_at_a_time = t.choice_or("mode", "joint", {"joint", "one_at_a_time"}) == "one_at_a_time";
  c.distribution = t.enum_or("distribution", Distribution::Uniform, kDistributionNames);
  c.pipelines = t.strings_or("pipelines", {NftsmcController::name, SmcController::name}, controller_names(kSwingUp));
  c.case_paths = t.strings_or("cases", {}, {});
  c.case_files = t.paths_or("cases", {});
  if (c.case_paths.empty()) t.fail("cases", "is empty; expected at least one case config file");
  c.levels = t.number_list("levels", Range::closed(0.0, 100.0));
  std::sort(c.levels.begin(), c.levels.end());
  if (c.levels.empty()) t.fail("levels", "is empty; expected perturbation levels in % (e.g. [0, 5, 10])");
  check_distinct(t, c);
  t.finish();
}

void load_cases(const std::string& path, SweepConfig& c) {
  for (size_t i = 0; i < c.case_paths.size(); ++i) {
    const std::string& file = c.case_files[i];
    if (::access(file.c_str(), R_OK) != 0)  // not an ifstream: a FIFO would block it
      throw ConfigError(path, "sweep.cases[" + std::to_string(i) + "]",
                        "names " + file + ", which cannot be read; expected a case config (relative to the file that lists it)");
    c.cases.push_back(load_config(file));
    const std::string key = "sweep.cases[" + std::to_string(i) + "]", name = case_id(c, i);
    if (name.find('/') != std::string::npos)
      throw ConfigError(path, key, "names " + file + ", whose [case] name \"" + name +
                                       "\" contains '/'; allowed: a name without '/' (cell ids are separated by '/')");
    for (size_t j = 0; j < i; ++j)
      if (case_id(c, j) == name)
        throw ConfigError(path, key, "is the case \"" + name + "\" again (sweep.cases[" + std::to_string(j) +
                                         "]); allowed: each case once, with distinct [case] names");
  }
}

// A pipeline whose law keeps per-run data needs a digital loop (control/controller.hpp).
void check_stateful_pipelines(const std::string& path, const SweepConfig& c, const Config& cc) {
  if (cc.closed_loop.rate_hz > 0) return;
  for (const std::string& pipeline : c.pipelines)
    if (controller_keeps_state(pipeline))
      throw ConfigError(path, "sweep.pipelines",
                        "names \"" + pipeline + "\", which keeps a per-run state updated once per control sample, but the case \"" +
                            cc.name + "\" runs a continuous controller (rate_hz = 0); allowed: a digital rate for that case");
}

// [[sensing]] entries: each case runs once per entry, as the case "<name>@<entry>" with
// the entry's sensors and estimator in place of its own [sensing].
void expand_sensing(TableReader& root, SweepConfig& c) {
  std::vector<TableReader> entries = root.array_of_tables("sensing");
  if (entries.empty()) return;
  std::vector<Config> cases;
  std::vector<std::string> paths, files;
  std::vector<std::string> names;
  for (size_t e = 0; e < entries.size(); ++e) {
    const std::string name = entries[e].name_or("name", "");
    if (name.empty() || name.find_first_of("/@") != std::string::npos)
      entries[e].fail("name", "= \"" + name + "\"; expected a non-empty name without '/' or '@'");
    if (std::find(names.begin(), names.end(), name) != names.end())
      entries[e].fail("name", "= \"" + name + "\" is used twice; sensing entries must have distinct names");
    names.push_back(name);
  }
  for (size_t i = 0; i < c.cases.size(); ++i)
    for (size_t e = 0; e < entries.size(); ++e) {
      Config cc = c.cases[i];
      cc.sensing = parse_sensing(entries[e], cc.closed_loop);  // re-read per case: its rate bounds cutoff_hz
      cc.name = case_id(c, i) + "@" + names[e];
      cases.push_back(std::move(cc));
      paths.push_back(c.case_paths[i]);
      files.push_back(c.case_files[i]);
    }
  c.cases = std::move(cases);
  c.case_paths = std::move(paths);
  c.case_files = std::move(files);
}

// A [lo, hi] range of a [[scenario.step]].
std::pair<double, double> draw_range(TableReader& d, const char* key, Range r) {
  const auto v = d.numbers(key, 2, r);
  if (v[0] > v[1]) d.fail(key, "is a reversed range; expected [lo, hi] with lo <= hi");
  return {v[0], v[1]};
}

// What the simulator refuses must be refused now, before any trial runs.
void check_cases_can_run(const std::string& path, const SweepConfig& c) {
  const bool digital_only = needs_digital(app_groups(), c.spread);
  for (const Config& cc : c.cases) {
    const double rate = cc.closed_loop.rate_hz;  // the sweep's, when it sets one (load_sweep_config)
    if (rate <= 0 && digital_only)
      throw ConfigError(path, "perturbations", "noise, delay and lag need a digital controller, but " + cc.path +
                                                   " runs a continuous one (rate_hz = 0)");
    if (rate <= 0 && cc.closed_loop.actuator.rate_limit > 0)
      throw ConfigError(path, "sweep.rate_hz", "= 0 (continuous) cannot run " + cc.path +
                                                   ", whose [actuator] rate_limit needs a digital controller");
    if (c.rate_hz >= 0) check_trial_length(path, "sweep.rate_hz", c.rate_hz, cc.trajectory.ts, cc.closed_loop.t_after);
  }
}

// Unique cell ids, and the sweep's size within the bounds, before anything is allocated.
void check_cells_and_work(const std::string& path, const SweepConfig& c) {
  const std::vector<Cell> cells = enumerate_cells(c);
  std::set<std::string> ids;
  for (const Cell& x : cells)
    if (!ids.insert(x.id).second)
      throw ConfigError(path, "", "two cells have the id \"" + x.id + "\"; allowed: distinct pipelines, cases, levels and scenarios");
  const double trials = static_cast<double>(cells.size()) * c.trials;
  double samples = 0;
  for (const Cell& x : cells) {
    const Config& cc = c.cases[x.case_index];
    samples += c.trials * cc.closed_loop.rate_hz * (cc.trajectory.ts + cc.closed_loop.t_after);
  }
  const std::string size = std::to_string(c.trials) + " over " + std::to_string(cells.size()) + " cells is ";
  if (trials > kMaxSweepTrials)
    throw ConfigError(path, "sweep.trials", "= " + size + std::to_string(static_cast<long>(trials)) +
                                                " trials; allowed: cells x trials <= 500000 (split the grid into several sweeps)");
  if (samples > kMaxSweepSamples)
    throw ConfigError(path, "sweep.trials", "= " + size + std::to_string(samples) +
                                                " control samples; allowed: at most 1e11 per sweep (fewer trials, a lower rate_hz or a shorter t_after)");
}
}  // namespace

Scenario parse_scenario(TableReader& t, int joints) {
  Scenario s;
  s.name = t.name_or("name", "");
  if (s.name.empty()) t.fail("name", "missing; expected a scenario name");
  if (s.name.find('/') != std::string::npos)
    t.fail("name", "= \"" + s.name + "\" contains '/'; allowed: a name without '/' (cell ids are separated by '/')");
  for (TableReader& d : t.array_of_tables("step")) {
    DisturbanceDraw dd;
    dd.joint = static_cast<int>(d.integer("joint", 1, joints)) - 1;
    std::tie(dd.amplitude_lo, dd.amplitude_hi) = draw_range(d, "amplitude", Range::any());
    std::tie(dd.onset_lo, dd.onset_hi) = draw_range(d, "onset", Range::non_negative());
    std::tie(dd.duration_lo, dd.duration_hi) = draw_range(d, "duration", Range::positive());
    s.steps.push_back(dd);
    d.finish();
  }
  t.finish();
  return s;
}

SweepConfig load_sweep_config(const std::string& path, bool design) {
  refuse_plant_file(path, "a sweep config (a plant is swept by a chain sweep config whose [[case]] names it, docs/plants.md 'Sweeps')");
  if (is_chain_sweep_file(path))
    throw ConfigError(path, "case", "makes this a chain sweep (docs/plants.md, 'Sweeps'), which `swingup sweep` runs; "
                                    "this reader takes the APP's sweeps ([sweep] cases = [...])");
  TomlDocument doc(path);
  TableReader root = doc.root();
  SweepConfig c;
  c.path = path;
  parse_sweep_table(root.table("sweep"), c);
  load_cases(path, c);
  // The sweep's rate and integrator override the cases' here, once, so that designs,
  // trials and the manifest all see what runs; a continuous controller (rate 0) has
  // no samples to step between and always runs on the reference integrator.
  for (Config& cc : c.cases) {
    if (c.rate_hz >= 0) cc.closed_loop.rate_hz = c.rate_hz;
    if (c.plant_integrator) cc.closed_loop.plant_integrator = *c.plant_integrator;
    if (cc.closed_loop.rate_hz <= 0) cc.closed_loop.plant_integrator = PlantIntegrator::Reference;
    if (c.steps_per_sample > 0) cc.closed_loop.steps_per_sample = c.steps_per_sample;
    if (c.balance_steps_per_sample > 0) cc.closed_loop.balance_steps_per_sample = c.balance_steps_per_sample;
    if (c.rtol > 0) cc.closed_loop.integrator.rtol = c.rtol;
    if (c.atol > 0) cc.closed_loop.integrator.atol = c.atol;
    if (c.success_tolerance_dq >= 0) cc.closed_loop.success_tolerance_dq = c.success_tolerance_dq;
    try {
      cc.closed_loop.validate();
    } catch (const InvalidOption& e) {
      throw ConfigError(path, "sweep", "makes the case \"" + cc.name + "\" invalid: " + e.what());
    }
    const double rate = cc.closed_loop.rate_hz;
    check_stateful_pipelines(path, c, cc);
    if (cc.sensing.active() && (rate <= 0 || cc.sensing.cutoff_hz > rate / 2))
      throw ConfigError(path, "sweep.rate_hz",
                        "= " + std::to_string(rate) + " Hz, but the case \"" + cc.name + "\" has [sensing] (cutoff_hz " +
                            std::to_string(cc.sensing.cutoff_hz) + " Hz); allowed: a digital rate of at least 2 x cutoff_hz");
  }
  expand_sensing(root, c);  // after the rate override: an entry's cutoff_hz is bounded by the rate that runs
  read_spreads(root.table("perturbations", true), app_groups(), c.levels.back(), c.distribution, c.spread);
  for (TableReader& t : root.array_of_tables("scenario")) {
    Scenario s = parse_scenario(t, 3);
    for (const Scenario& o : c.scenarios)
      if (o.name == s.name) t.fail("name", "= \"" + s.name + "\" is used twice; scenario names must be unique");
    c.scenarios.push_back(std::move(s));
  }
  if (c.scenarios.empty()) c.scenarios.push_back({"none", {}});
  root.finish();
  check_cases_can_run(path, c);
  check_cells_and_work(path, c);
  if (!design) return c;
  // Designed once per (pipeline, case) on the case's nominal model, for the rate the
  // trials run at (the reference is tabulated at its samples); trials share them.
  for (const std::string& name : c.pipelines)
    for (const Config& cc : c.cases) {
      PipelineSpec spec = cc.pipeline;
      spec.swing_up = name;
      c.designed.push_back(design_pipeline(cc, spec, cc.trajectory));
      c.designed.back().estimator.torque_limit = torque_limit_of(c, cc);  // the limit the trials' arm has
    }
  return c;
}

double torque_limit_of(const SweepConfig& s, const Config& c) {
  return s.torque_limit >= 0 ? s.torque_limit : c.closed_loop.actuator.torque_limit;
}

std::vector<Cell> enumerate_cells(const SweepConfig& s) {
  const std::vector<std::string> params = perturbed_groups(app_groups(), s.spread, s.one_at_a_time);
  std::vector<Cell> cells;
  for (size_t p = 0; p < s.pipelines.size(); ++p)
    for (size_t c = 0; c < s.cases.size(); ++c)
      for (const std::string& par : params)
        for (size_t l = 0; l < s.levels.size(); ++l)
          for (size_t sc = 0; sc < s.scenarios.size(); ++sc) {
            Cell cell{static_cast<int>(cells.size()),
                      s.pipelines[p] + "/" + case_id(s, c) + "/" + par + "/" + level_id(s.levels[l]) + "/" +
                          s.scenarios[sc].name,
                      static_cast<int>(p), static_cast<int>(c), static_cast<int>(l), static_cast<int>(sc), par};
            cells.push_back(cell);
          }
  return cells;
}

}  // namespace swingup::mc
