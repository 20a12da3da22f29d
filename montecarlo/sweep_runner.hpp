#pragma once
// Runs a sweep into a directory, resumably:
//   manifest.json  seed, code revision, the resolved config and the run's identity
//                  (run_id; a resume must match it, and every row carries it as "run")
//   journal.jsonl  one line per finished trial, appended as trials end (crash-safe:
//                  a torn last line is ignored on resume)
//   trials.jsonl.gz  the final rows, sorted by (cell, trial), gzip (JSON Lines inside;
//                  an earlier build wrote them plain, trials.jsonl, which is still read)
//   summary.json   per cell: success rate, Wilson 95 % interval, metric percentiles
//   run.json       this run's timing, threads, machine and git revision
//   .lock          held (flock) by the process writing the directory
// The final files are a pure function of (config, seed): thread count, interruptions,
// resumes, shards merged afterwards, or MPI ranks do not change a byte of trials.jsonl.gz
// or summary.json. A shard's directory holds its own rows and no summary.
// summary.json is written by sweep_summary.hpp's summarise; shards are merged by
// sweep_merge.hpp.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep_plan.hpp"

namespace swingup::mc {

struct SweepProgress {
  long done, total;       ///< trials, including those found done on resume
  long cells_done, cells;
  long ran;               ///< trials run by this process
  double seconds;         ///< since this process started the sweep
};

/// Receives one finished trial's row; the runner calls it under its lock.
using RowSink = std::function<void(int cell, int trial, nlohmann::json row)>;
/// Runs the given (cell, trial) pairs and hands every row to the sink. The default runs
/// them with OpenMP on this process; the MPI build spreads them over ranks.
using TrialExecutor = std::function<void(const SweepPlan& s, const std::vector<std::pair<int, int>>& pending,
                                         std::uint64_t seed, int threads, const RowSink& sink)>;
void run_trials_locally(const SweepPlan& s, const std::vector<std::pair<int, int>>& pending, std::uint64_t seed,
                        int threads, const RowSink& sink);

struct SweepRunOptions {
  std::string out_dir;
  int threads = 1;
  std::uint64_t seed = 1;
  int shard = 1, shards = 1;  ///< run the shard-th (1-based) of `shards` disjoint, interleaved subsets
  std::function<void(const SweepProgress&)> progress;  ///< called on the calling thread or under a lock
  TrialExecutor executor;     ///< empty: run_trials_locally
  bool allow_mixed_revisions = false;  ///< resume rows of another code revision (recorded as "mixed")
};

struct SweepOutcome {
  long trials_total = 0, trials_run = 0, successes = 0;
  double seconds = 0;
};

/// manifest.json: seed, code revision, config, the cell list, and for a shard its [k, n].
nlohmann::json sweep_manifest(const SweepPlan& s, std::uint64_t seed, int shard = 1, int shards = 1);
/// Whether global trial index (cell x trials + trial) belongs to shard k of n.
inline bool in_shard(long global, int k, int n) { return global % n == k - 1; }

/// Throws ConfigError if out_dir holds a sweep of another config, seed or code revision
/// (unless allow_mixed_revisions), or another process is writing it (DIR/.lock);
/// std::runtime_error at the first journal write that fails.
SweepOutcome run_sweep(const SweepPlan& s, const SweepRunOptions& o);

}  // namespace swingup::mc
