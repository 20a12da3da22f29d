#pragma once
// A case config file (configs/case*.toml): [case], [plant], [integrator],
// [trajectory], [actuator], and the tables of later stages. One schema, validated on load.
#include <memory>
#include <string>

#include "swingup/control/pipeline.hpp"
#include "swingup/control/registry.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/io/nominal_file.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "swingup/numerics/integrator.hpp"
#include "swingup/model/problem.hpp"
#include "swingup/trajectory/trajectory.hpp"
#include "swingup/optimisation/trajectory_optimizer.hpp"

namespace swingup {

struct Config {
  std::string path;
  std::string name;
  SwingUpProblem problem;
  IntegratorOptions integrator;         ///< the optimiser's (working) tolerance
  IntegratorOptions verify_integrator;  ///< tighter tolerance that results are re-checked at
  TrajectoryParams trajectory;
  /// [trajectory] nominal: a nominal file (docs/collocation.md) that the pipelines follow
  /// instead of eq. (6); eq. (6) stays the optimiser's and the collocation's start.
  std::string nominal_path;
  std::shared_ptr<const NominalTrajectory> nominal;
  OptimizerOptions optimizer;           ///< [optimizer], optional
  PipelineSpec pipeline;                ///< [simulation] controller, balance, switch
  ControllerSettings controllers;       ///< one table per registered controller ([nftsmc], [lqr], ...)
  ClosedLoopOptions closed_loop;        ///< [simulation], [actuator], [[disturbance]]
  SensingParams sensing;                ///< [sensing], optional: encoders, sensor delay, the estimator
};

/// Loads and validates a whole config file; every table of the format is checked,
/// whichever subcommand asked, so a bad key never goes unnoticed. Throws ConfigError.
Config load_config(const std::string& path);
/// ConfigError(file, key) unless rate_hz x (ts + t_after) <= kMaxSamplesPerTrial.
void check_trial_length(const std::string& file, const std::string& key, double rate_hz, double ts, double t_after);

/// A [sensing] table (docs/sensing.md) for a case whose controller runs as `cl` says;
/// a sweep's [[sensing]] entries use it too. Throws ConfigError.
SensingParams parse_sensing(TableReader& t, const ClosedLoopOptions& cl);

/// What the case's swing-up follows: its nominal file if it has one, else eq. (6) `traj`.
SwingUpReference reference_of(const Config& c, const TrajectoryParams& traj);
/// What a nominal must fit to fly case `c` (nominal_file.hpp's check_nominal_fits).
NominalCase nominal_case(const Config& c);

/// The case's pipeline `spec`, designed on its nominal model for reference_of(c, traj).
Pipeline design_pipeline(const Config& c, const PipelineSpec& spec, const TrajectoryParams& traj);
/// The pipeline the case config names, for its own [trajectory].
inline Pipeline design_pipeline(const Config& c) { return design_pipeline(c, c.pipeline, c.trajectory); }

/// Reads a trajectory table with flat keys ts, A1.., t1.., s1.., k (and optional
/// "gaussians", default 2), checking each against the problem's meaning.
TrajectoryParams parse_trajectory(TableReader& t);

}  // namespace swingup
