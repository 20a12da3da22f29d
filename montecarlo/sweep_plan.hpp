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

/// The trials any sweep may hold (merge and report stream them; the bound keeps a
/// directory's files and a run's work finite).
inline constexpr long kMaxSweepTrials = 500000;

/// A cell as the manifest and the summary name it.
struct PlanCell {
  std::string id;  ///< "pipeline/case/parameter/level/scenario": stable, keys the randomness
  std::string pipeline, case_name, parameter, scenario;
  double level = 0;
  int trials = 0;  ///< this cell's trials; 0: the plan's (a RealAIGym protocol's cells differ)
};

struct SweepPlan {
  std::string path;             ///< the sweep's config file
  std::string name;
  int trials = 0;               ///< per cell, unless the cell says otherwise
  std::vector<PlanCell> cells;
  nlohmann::json config;        ///< the resolved config (manifest.json and summary.json's "config")
  /// The row of trial `trial` of cell `cell`; thread-safe, never throws for numerical trouble.
  std::function<nlohmann::json(int cell, int trial, std::uint64_t seed)> run;
  /// Optional: the rows of several trials of one cell, `lanes` at a time side by side,
  /// each row byte for byte run's (the APP's: trial.hpp's run_trials). Unset: run.
  std::function<std::vector<nlohmann::json>(int cell, const std::vector<int>& trials, std::uint64_t seed, int lanes)>
      run_cell;
  int lanes = 1;  ///< how the executors call run_cell: not part of the run's identity
};

/// The trials a worker takes at once when the plan can run a cell's trials side by side:
/// enough for the lanes to refill from (a lane whose trial ends takes the next).
inline constexpr int kTrialsPerBatch = 16;

/// Consecutive (cell, trial) pairs of `pending` in batches of one cell's trials, at most
/// kTrialsPerBatch and about pending / (2 threads) (one pair each without run_cell or with
/// one lane), as [begin, end) indices.
std::vector<std::pair<size_t, size_t>> trial_batches(const SweepPlan& s, const std::vector<std::pair<int, int>>& pending,
                                                     int threads);
/// The rows of pending[b.first, b.second): run_cell's, or run's one by one.
std::vector<nlohmann::json> run_batch(const SweepPlan& s, const std::vector<std::pair<int, int>>& pending,
                                      std::pair<size_t, size_t> b, std::uint64_t seed);

/// FNV-1a (64 bits) of a text: cell ids' stream keys (trial.hpp's cell_key) and run
/// identities (sweep_files.hpp) hash with it.
inline std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

/// Each cell's trial count and the index of its first trial among all the sweep's: shards
/// deal trials by that index (global % shards), so it must be the same wherever it is made.
struct TrialIndex {
  std::vector<int> count;
  std::vector<long> first;
  long total = 0;
  long global(size_t cell, long trial) const { return first[cell] + trial; }
  /// Appends a cell of n trials.
  void add(int n) {
    count.push_back(n), first.push_back(total);
    total += n;
  }
};
inline TrialIndex trial_index(const SweepPlan& s) {
  TrialIndex ix;
  for (const PlanCell& c : s.cells) ix.add(c.trials > 0 ? c.trials : s.trials);
  return ix;
}

}  // namespace swingup::mc
