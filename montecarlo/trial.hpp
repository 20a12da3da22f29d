#pragma once
// One Monte Carlo trial: draw the perturbed plant, imperfections, torque limit, initial
// error and disturbances from the counter-based generator keyed by (seed, cell id, trial), run
// the closed loop, and return its row. A pure function of its arguments.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "sweep_config.hpp"
#include "sweep_plan.hpp"

namespace swingup::mc {

struct TrialDraw {
  PlantParams plant;
  Imperfections imperfections;
  Vec6 x0;
  std::vector<StepDisturbance> disturbances;
  double torque_limit = 0;  ///< the actuator's [N m]; 0: none
  double rate_hz = 0;       ///< the control rate a delay is quantised to
  nlohmann::json sampled;  ///< every drawn value, by name
};

TrialDraw draw_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed);

/// The trial's row: ids, sampled values, success, failure reason and metrics. Never
/// throws for numerical trouble: a failed trial is a row with its reason.
nlohmann::json run_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed);

/// The rows of several trials of one cell, `lanes` (1 or 4) of them side by side in the
/// closed loop (simulate_closed_loop_lanes): each row is run_trial's, byte for byte.
std::vector<nlohmann::json> run_trials(const SweepConfig& s, const Cell& cell, const std::vector<int>& trials,
                                       std::uint64_t seed, int lanes);

/// A scenario's steps drawn for one trial (streams from 1000, 8 per step, of `rng`),
/// each drawn value recorded in `sampled` (step1_joint, step1_amplitude, ...).
std::vector<StepDisturbance> draw_scenario(const Scenario& sc, const CounterRng& rng, int trial, nlohmann::json& sampled);
/// The scenarios as the manifest records them.
nlohmann::json scenarios_json(const std::vector<Scenario>& scenarios);

/// The resolved config as JSON (what manifest.json and summary.json call "config").
nlohmann::json sweep_config_json(const SweepConfig& s);
/// The APP sweep as the runner sees it; `s` must outlive the plan (its trials read it; a
/// temporary cannot bind).
SweepPlan sweep_plan(const SweepConfig& s);
SweepPlan sweep_plan(SweepConfig&&) = delete;

/// FNV-1a of a cell id: the key half that makes a cell's stream independent of the
/// cell's position in the grid (so shards and grid edits do not move randomness).
std::uint64_t cell_key(const std::string& id);

}  // namespace swingup::mc
