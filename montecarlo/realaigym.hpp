#pragma once
// DFKI's RealAIGym robustness protocol as a swingup benchmark (docs/realaigym.md): the
// categories of a config (configs/realaigym/*.toml), each a grid of runs of one
// condition at a time, flown by simulation/realaigym_flight.hpp, scored by their rules.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swingup/control/chain_tvlqr.hpp"
#include "swingup/control/dfki_tvlqr.hpp"
#include "swingup/io/chain_nominal_file.hpp"
#include "swingup/model/chain_config.hpp"
#include "swingup/sensing/estimator.hpp"
#include "swingup/simulation/realaigym_flight.hpp"
#include "sweep_plan.hpp"

namespace swingup::mc {

/// One of their model parameters, varied one at a time: a factor on the nominal value or
/// an absolute value (docs/realaigym.md, 'Categories').
struct RealAiGymParameter {
  std::string name;  ///< Ir, m1r1, I1, I2, b1, b2, cf1, cf2, m2r2, m2
  std::vector<double> values;
};

struct RealAiGymConfig {
  std::string path, name;
  /// The files whose content decides the runs (the config, plant, nominal, pulses,
  /// trajectory): their digests are in the resolved config, so a resume or a merge of
  /// rows flown with other contents is refused (sweep_files.hpp's run identity).
  std::vector<std::string> inputs;
  std::string replay_file, trajectory_file;  ///< [perturbation] replay, [dfki_tvlqr] trajectory; "" if none
  std::string leaderboard;  ///< [realaigym] leaderboard: their published CSV, for the page; empty: none
  ChainPlantConfig plant;   ///< a double pendulum with one actuated joint
  /// "tvlqr": swingup's TVLQR on the chain nominal, then the goal's LQR; "dfki_tvlqr":
  /// the port of theirs on their stored trajectory (control/dfki_tvlqr.hpp).
  std::string controller = "tvlqr";
  ChainNominalFile<2> nominal;
  ChainLqrWeights weights;
  /// [balance]: the goal LQR's own weights (discrete, at the nominal's rate); none: the
  /// TVLQR's, whose terminal cost it is.
  std::optional<ChainLqrWeights> balance;
  /// [sensing] (swingup's TVLQR only): the estimator between the measurement and the
  /// controller, on the angles alone (docs/sensing.md); none: the measurement as it is.
  BasicSensingParams<2> sensing;
  DfkiTrajectory trajectory;
  DfkiTvlqrParams dfki;
  RealAiGymOptions run;
  int repetitions = 10;     ///< per noise level
  std::vector<RealAiGymParameter> model;
  std::vector<double> velocity_sigmas, torque_sigmas, responses, delays;  ///< [rad/s], [N m], k, [s]
  int perturbation_runs = 50, pulses_per_joint = 3;
  /// [perturbation] replay: the pulses of published runs (per run, per joint), replayed
  /// instead of drawn; empty: drawn by their recipe.
  std::vector<std::array<std::vector<TorquePulse>, 2>> replay;
  double pulse_min_distance = 1.0;        ///< [s] between pulse centres
  double pulse_sigma[2] = {0.05, 0.1};    ///< [s], uniform
  double pulse_amplitude[2] = {0.5, 5.0}; ///< |a| [N m], uniform, random sign
};

/// Reads and validates a RealAIGym config: ConfigError naming file, key and range.
RealAiGymConfig load_realaigym_config(const std::string& path);

/// The parameters of `p` with `name` at `value` (their semantics: m1r1 and m2r2 move r at
/// fixed m and pivot inertia, m2 keeps r2 and I2, Ir is both motors' rotor inertia).
ChainParams<2> realaigym_varied(const ChainParams<2>& p, const std::string& name, double value);

/// Their scores from the runs' successes: the fraction of successful runs, a level with
/// repetitions passing when more than half of its runs succeed.
double realaigym_score(const std::vector<std::vector<bool>>& levels);

/// Every category's runs on `threads` threads (the results do not depend on it): the
/// scores, the overall mean and each run's success, as JSON.
nlohmann::json run_realaigym(const RealAiGymConfig& c, std::uint64_t seed, int threads);

/// A run's result as the scores need it: consecutive runs of one (category, level) are
/// one scored level (a noise level's repetitions).
struct RealAiGymOutcome {
  std::string category;   ///< model, velocity_noise, torque_noise, response, delay, perturbation
  int level = 0;
  std::string parameter;  ///< model runs: the parameter varied
  bool success = false;
};
/// `head` with the scores, the overall mean, each category's successes by level and the
/// model's by parameter, from the runs in protocol order.
nlohmann::json realaigym_results(nlohmann::json head, const std::vector<RealAiGymOutcome>& runs);

/// Whether a config file is a RealAIGym protocol (a [realaigym] table), for `swingup
/// sweep`; false for a file that does not parse (its own reader says why).
bool is_realaigym_file(const std::string& path);
/// The protocol as a sweep (sweep_plan.hpp; docs/realaigym.md, 'As a sweep'): a cell per
/// model value, response and delay (one trial each), per noise level (its repetitions),
/// and one for the pulses (a trial per run). Trial t of cell k is run first(k) + t of
/// run_realaigym, with the same draws: the sweep's rows are its runs.
SweepPlan sweep_plan(const RealAiGymConfig& c);
SweepPlan sweep_plan(RealAiGymConfig&&) = delete;

}  // namespace swingup::mc
