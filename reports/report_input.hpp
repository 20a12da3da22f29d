#pragma once
// What a report reads from a sweep directory, checked once up front so that a bad file
// fails with its name and the offending key before anything is drawn.
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace swingup::report {

/// One cell of summary.json with the keys every section relies on.
struct CellInfo {
  const nlohmann::json* json = nullptr;  ///< the whole cell (metrics percentiles, failures)
  std::string id, pipeline, case_name, parameter, scenario;
  double level = 0;
  long trials = 0, successes = 0;
  double rate = 0, lo = 0, hi = 1;  ///< success rate and its 95 % interval
};

/// What the report draws of one row of trials.jsonl.gz, kept as it is read (a few dozen
/// bytes a trial, not the row). NaN where the row has no such metric. A section that draws
/// another metric adds its field here and in report_input.cpp's trial_of.
struct TrialInfo {
  const CellInfo* cell = nullptr;
  bool success = false;
  bool has_metrics = false;  ///< false when the trial raised an error (metrics null)
  int trial = 0;
  double max_torque = NAN, max_applied_torque = NAN, state_error_at_switch_l1 = NAN, settle_time = NAN;
  std::array<double, 3> fluctuation_delta{NAN, NAN, NAN};  ///< the APP's joints' delta after the switch (eq. 37)
};

struct SweepInput {
  SweepInput() = default;
  SweepInput(const SweepInput&) = delete;  // cells and trials point into the JSON held here
  SweepInput(SweepInput&&) = default;
  std::string dir;
  nlohmann::json summary, run, roa;  ///< run, roa: null when the file is absent
  std::vector<std::string> pipelines, cases, scenarios;  ///< in the sweep config's order
  bool chain = false;  ///< a chain sweep (config.kind "chain", docs/plants.md 'Sweeps'): no fluctuation, no RoA
  std::vector<CellInfo> cells;
  std::vector<TrialInfo> trials;

  int case_index(const std::string& name) const;
  int scenario_index(const std::string& name) const;
  int pipeline_index(const std::string& name) const;
  /// The unit of case `name`'s actuated input, from the config's cases: "N m" for a joint
  /// torque (the APP's, a chain's), "N" for a cart's force.
  std::string input_unit(const std::string& name) const;
  /// Every case's one unit, or both joined ("N m | N") when the cases mix them.
  std::string input_unit() const;
  /// Cell order for tables: case, parameter, level (numerically), scenario, pipeline.
  bool before(const CellInfo& a, const CellInfo& b) const;
};

/// Reads summary.json, trials.jsonl and, when present, run.json and roa.json.
/// Throws ConfigError naming the file and the key on anything missing or malformed.
SweepInput load_sweep_input(const std::string& dir);

/// summary.json alone (the nightly index needs no trials): ConfigError as above.
nlohmann::json read_summary(const std::string& path);

}  // namespace swingup::report
