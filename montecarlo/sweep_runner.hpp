#pragma once
// Runs a sweep into a directory, resumably:
//   manifest.json  seed and the resolved config (a resume must match it)
//   journal.jsonl  one line per finished trial, appended as trials end (crash-safe:
//                  a torn last line is ignored on resume)
//   trials.jsonl   the final rows, sorted by (cell, trial)
//   summary.json   per cell: success rate, Wilson 95 % interval, metric percentiles
//   run.json       this run's timing, threads, machine and git revision
// The final files are a pure function of (config, seed): thread count, interruptions
// and resumes do not change a byte of trials.jsonl or summary.json.
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "sweep_config.hpp"

namespace swingup::mc {

struct SweepProgress {
  long done, total;       ///< trials, including those found done on resume
  long cells_done, cells;
  long ran;               ///< trials run by this process
  double seconds;         ///< since this process started the sweep
};

struct SweepRunOptions {
  std::string out_dir;
  int threads = 1;
  std::uint64_t seed = 1;
  std::function<void(const SweepProgress&)> progress;  ///< called on the calling thread or under a lock
};

struct SweepOutcome {
  long trials_total = 0, trials_run = 0, successes = 0;
  double seconds = 0;
};

/// The resolved config as JSON (what summary.json calls "config").
nlohmann::json sweep_config_json(const SweepConfig& s);

/// Throws ConfigError if out_dir holds a sweep of another config or seed.
SweepOutcome run_sweep(const SweepConfig& s, const SweepRunOptions& o);

/// Summary of complete rows (also used by tests and reports).
nlohmann::json summarise(const SweepConfig& s, const std::vector<nlohmann::json>& rows, std::uint64_t seed);

}  // namespace swingup::mc
