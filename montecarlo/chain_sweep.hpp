#pragma once
// A sweep of chain plants (docs/plants.md, 'Sweeps'): the plant files of configs/plants/
// with their chain nominals, flown under each nominal's TVLQR (or its torques alone, the
// feedforward pipeline) on perturbed plants, with measurement noise and delay, torque noise
// and initial errors, on the same runner as the APP's sweeps (sweep_plan.hpp): the same
// directory, resume, shards, merge, MPI and summary. Cells: pipeline x plant x group (one
// at a time) x level x scenario (torque steps on any joint, passive ones too).
#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "perturbation_groups.hpp"
#include "sweep_config.hpp"
#include "sweep_plan.hpp"
#include "swingup/control/chain_tvlqr.hpp"
#include "swingup/io/chain_nominal_file.hpp"
#include "swingup/simulation/chain_flight.hpp"

namespace swingup::mc {

/// Spread of each group at level 100 % (chain_sweep.cpp's table gives kind and bound).
struct ChainSpread {
  double mass = 0, length = 0, com = 0, inertia = 0, gravity = 0;  // relative, per link
  double viscous = 0, coulomb = 0;                                 // added, in [0, spread], per joint
  double q_noise = 0, dq_noise = 0, torque_noise = 0;              // sigmas
  double delay = 0;                                                // [s], whole samples
  double initial_error = 0;                                        // [rad] on each angle, +-
  double torque_limit = 0;                                         // relative
  double lag = 0;                                                  // [s] actuator time constant, in [0, spread]
};

/// A case's nominal values, which relative draws multiply (inertia: the body's own).
struct ChainNominalValues : PlantNominalValues {
  double torque_limit = 0;
};

/// One trial's draws, before they meet a plant of N links.
struct ChainTrialDraw {
  ChainNominalValues nominal;
  PlantVariation variation;
  std::array<double, 4> q0_offset{};
  double torque_limit_factor = 1;
  double q_noise = 0, dq_noise = 0, torque_noise = 0;
  int delay_samples = 0;
  double lag = 0;
  double sample_hz = 0;  ///< the nominal's sample rate a delay is quantised to
  std::vector<StepDisturbance> steps;  ///< the cell's scenario, drawn (trial.hpp's draw_scenario)
  nlohmann::json sampled = nlohmann::json::object();
};
using ChainGroup = PerturbationGroup<ChainSpread, ChainTrialDraw>;
const std::vector<ChainGroup>& chain_groups();

/// The pipelines a chain sweep flies, and their one-line summaries (the report's legend).
inline const std::vector<std::string> kChainPipelines = {"tvlqr", "feedforward"};
inline const char* chain_pipeline_summary(const std::string& name) {
  return name == "tvlqr"         ? "the chain nominal under its discrete TVLQR (docs/plants.md, 'TVLQR')"
         : name == "feedforward" ? "the chain nominal's torques alone"
                                 : "(not a chain pipeline)";
}

/// What a case designs once and every trial shares.
template <class Plant>
struct ChainDesign {
  static constexpr int N = Plant::kDof;
  Plant model;
  int joint = 0;
  ChainNominalFile<N> nominal;
  ChainTvlqr<N> tvlqr;
  Eigen::Matrix<double, 2 * N, 1> goal;
  /// [[sensing]]: the entry's encoders and estimator on the nominal chain, at the
  /// nominal's sample rate (inactive without an entry: the controller reads the state).
  BasicEstimatorDesign<PlantEstimatorModel<Plant>> estimator;
};
using AnyChainDesign = OverPlants<ChainDesign>;

struct ChainSweepCase {
  std::string plant_path, nominal_path;  ///< as written
  std::string name;                      ///< the plant's name, "<plant>@<entry>" for a [[sensing]] entry
  ChainPlantConfig plant;
  AnyChainDesign design;
};

struct ChainSweepConfig {
  std::string path, name;
  int trials = 20;
  std::vector<double> levels;
  bool one_at_a_time = false;
  Distribution distribution = Distribution::Uniform;
  std::vector<std::string> pipelines;
  ChainSpread spread;
  ChainFlightOptions flight;  ///< balance seconds and the success tolerances (seed and steps unused)
  ChainLqrWeights weights;    ///< the TVLQR's
  double rate_limit = 0;      ///< [actuator] rate_limit [N m/s] on the actuated joint; 0: none
  std::vector<ChainSweepCase> cases;
  std::vector<Scenario> scenarios;  ///< [[scenario]]: torque steps on any joint; "none" when there is none
};

/// True when `path` is a TOML file with [[case]] tables (a chain sweep); false also when
/// it cannot be parsed (the APP's reader then says why).
bool is_chain_sweep_file(const std::string& path);
/// Reads, validates and designs a chain sweep: ConfigError naming file, key and range for
/// anything wrong, before any trial runs.
ChainSweepConfig load_chain_sweep_config(const std::string& path);

/// The nominal plant of case `c` under `pipeline`, from the nominal's start, traced: the
/// report's example runs. `reference` holds the nominal's own samples.
struct ChainExample {
  std::string plant, pipeline;
  int links = 0, actuated_joint = 0;  ///< coordinates; 0-based
  std::array<bool, 4> angle{true, true, true, true};  ///< coordinate i an angle [rad] or a position [m]
  double switch_time = 0, torque_limit = 0;
  ChainFlightResult result;
  std::vector<ChainTraceRow> trace, reference;
};
ChainExample chain_example(const ChainSweepConfig& s, size_t c, const std::string& pipeline);

/// The sweep as the runner sees it; `s` must outlive the plan (a temporary cannot bind). A trial's row holds its
/// ids, the sampled values, success, failure and the metrics of fly_chain.
SweepPlan sweep_plan(const ChainSweepConfig& s);
SweepPlan sweep_plan(ChainSweepConfig&&) = delete;

}  // namespace swingup::mc
