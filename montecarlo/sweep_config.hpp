#pragma once
// A sweep (configs/nightly.toml, configs/smoke.toml): a grid of cells
//   pipeline x case x perturbation level x disturbance scenario [x parameter]
// with N trials each. Perturbations apply to the simulated plant only; the
// controllers keep the nominal model of the case config.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "perturbation_groups.hpp"
#include "sweep_plan.hpp"
#include "swingup/io/config.hpp"

namespace swingup::mc {

/// Spread of each perturbation at level 100 %; a cell at level p uses p / 100 of it.
/// Relative ones scale the nominal value: m_i (1 + spread p/100 u), u in [-1, 1]
/// (uniform) or standard normal. Absolute ones are drawn in [0, spread p/100]
/// (friction, delay, lag) or are a sigma (noises) or a +- range (initial error).
struct PerturbationSpread {
  double mass = 0, inertia = 0, com = 0, length = 0, gravity = 0;  // relative, per link
  double viscous = 0;       // [N m s/rad], every joint
  double coulomb = 0;       // [N m], every joint
  double q_noise = 0;       // sigma [rad]
  double dq_noise = 0;      // sigma [rad/s]
  double torque_noise = 0;  // sigma [N m]
  double delay = 0;         // [s], quantised to whole control periods
  double lag = 0;           // actuator time constant [s]
  double initial_error = 0; // [rad] on each q_i, +-
  double torque_limit = 0;  // relative, of the case's [actuator] torque_limit (or the sweep's)
};
struct TrialDraw;  // trial.hpp
/// The APP's perturbation groups (perturbation_groups.hpp), defined with their draws in
/// trial.cpp; their order keys the random streams.
using AppGroup = PerturbationGroup<PerturbationSpread, TrialDraw>;
const std::vector<AppGroup>& app_groups();
/// Names of the groups, in table order.
std::vector<std::string> parameter_names();

/// Step disturbance drawn per trial: joint, amplitude, onset, duration in ranges.
struct DisturbanceDraw {
  int joint = 0;  // 0-based
  double amplitude_lo = 0.5, amplitude_hi = 0.5;
  double onset_lo = 1.0, onset_hi = 1.0;
  double duration_lo = 1.0, duration_hi = 1.0;
};
struct Scenario {
  std::string name;  ///< "none" has no disturbance
  std::vector<DisturbanceDraw> steps;
};

/// Reads a [[scenario]] table with its [[scenario.step]]s on joints 1 .. `joints`
/// (ConfigError naming the key); the APP's and the chain sweeps' readers share it.
Scenario parse_scenario(TableReader& t, int joints);

struct SweepConfig {
  std::string path, name;
  std::vector<std::string> case_paths;  ///< as written (the manifest records these)
  std::vector<std::string> case_files;  ///< the same, relative to the sweep file that lists them
  std::vector<Config> cases;            ///< one per case file, or per (case file, [[sensing]] entry)
  std::vector<std::string> pipelines;   ///< swing-up controllers (registry names), each + the case's balance stage
  std::vector<double> levels;           ///< [%]
  bool one_at_a_time = false;           ///< a cell per non-zero parameter group
  Distribution distribution = Distribution::Uniform;
  PerturbationSpread spread;
  std::vector<Scenario> scenarios;
  int trials = 20;
  double rate_hz = -1;                  ///< override of the cases' [simulation].rate_hz (-1: keep), applied to `cases` on load
  double torque_limit = -1;             ///< override of the cases' [actuator].torque_limit (-1: keep, 0: none)
  std::optional<PlantIntegrator> plant_integrator;  ///< override of the cases' [simulation].integrator
  int steps_per_sample = -1;            ///< override of the cases' [simulation].steps_per_sample (-1: keep)
  int balance_steps_per_sample = -1;    ///< override of the cases' [simulation].balance_steps_per_sample (-1: keep)
  double rtol = -1, atol = -1;          ///< override of the cases' [simulation].rtol, atol (-1: keep)
  double success_tolerance_dq = -1;     ///< override of the cases' [simulation].success_tolerance_dq (-1: keep)
  /// Designed once on each case's nominal model and shared read-only by all trials:
  /// designed[pipeline * cases.size() + case].
  std::vector<Pipeline> designed;
  const Pipeline& pipeline(int pipeline_index, int case_index) const {
    return designed[static_cast<size_t>(pipeline_index) * cases.size() + static_cast<size_t>(case_index)];
  }
};

/// Loads and validates the sweep and every case it names (ConfigError on any problem),
/// then designs its pipelines (design = false skips that: the fuzz harness checks the
/// reader alone, since a TVLQR design takes seconds under the sanitizers).
SweepConfig load_sweep_config(const std::string& path, bool design = true);
/// The torque limit a trial of case c starts from (before the torque_limit group's draw).
double torque_limit_of(const SweepConfig& s, const Config& c);

/// Bounds checked before any work starts: trials of a sweep (cells x trials, at most
/// kMaxSweepTrials, sweep_plan.hpp; the runner keeps 16 bytes per trial, merge one row per
/// shard) and control samples of a sweep (the sum over its trials of rate_hz x (t_s + t_after)).
inline constexpr double kMaxSweepSamples = 1e11;
/// A level as it appears in cell ids ("%g": 6 significant digits).
std::string level_id(double level);

struct Cell {
  int index;
  std::string id;         ///< "nftsmc/case2/mass/5/none": stable, keys the randomness
  int pipeline, case_index, level_index, scenario_index;
  std::string parameter;  ///< "all" (joint perturbation) or one group's name
};
std::vector<Cell> enumerate_cells(const SweepConfig& s);

}  // namespace swingup::mc
