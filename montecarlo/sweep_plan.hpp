#pragma once
// What the sweep runner needs of a sweep, whatever its plant (docs/architecture.md,
// 'Sweeps of any plant'): the cells, the trials per cell, the resolved config the manifest
// records, and the trial itself, a pure function of (cell, trial, seed). The APP's sweeps
// (trial.hpp's sweep_plan) and the chains' (chain_sweep.hpp) each make one; the runner,
// the MPI executor, shards, merges and the summary see nothing else.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace swingup::mc {

/// A cell as the manifest and the summary name it.
struct PlanCell {
  std::string id;  ///< "pipeline/case/parameter/level/scenario": stable, keys the randomness
  std::string pipeline, case_name, parameter, scenario;
  double level = 0;
};

struct SweepPlan {
  std::string path;             ///< the sweep's config file
  std::string name;
  int trials = 0;               ///< per cell
  std::vector<PlanCell> cells;
  nlohmann::json config;        ///< the resolved config (manifest.json and summary.json's "config")
  /// The row of trial `trial` of cell `cell`; thread-safe, never throws for numerical trouble.
  std::function<nlohmann::json(int cell, int trial, std::uint64_t seed)> run;
};

}  // namespace swingup::mc
