#include "sweep_runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include "swingup/io/atomic_file.hpp"
#include "swingup/io/params_json.hpp"
#include "sweep_files.hpp"
#include "trial.hpp"

namespace swingup::mc {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

nlohmann::json sweep_config_json(const SweepConfig& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["path"] = s.path;
  j["trials"] = s.trials;
  j["mode"] = s.one_at_a_time ? "one_at_a_time" : "joint";
  j["distribution"] = name_of(kDistributionNames, s.distribution);
  j["levels"] = s.levels;
  j["rate_hz"] = s.rate_hz;
  j["pipelines"] = s.pipelines;
  nlohmann::json cases = nlohmann::json::array();
  for (size_t i = 0; i < s.cases.size(); ++i)
    cases.push_back({{"file", s.case_paths[i]}, {"name", s.cases[i].name}, {"params", params_to_json(s.cases[i].trajectory)},
                     {"rate_hz", s.cases[i].closed_loop.rate_hz}});
  j["cases"] = cases;
  nlohmann::json spread;
  for (const std::string& n : parameter_names()) spread[n] = spread_of(s.spread, n);
  j["perturbations"] = spread;
  nlohmann::json sc = nlohmann::json::array();
  for (const Scenario& x : s.scenarios) {
    nlohmann::json steps = nlohmann::json::array();
    for (const DisturbanceDraw& d : x.steps)
      steps.push_back({{"joint", d.joint + 1},
                       {"amplitude", {d.amplitude_lo, d.amplitude_hi}},
                       {"onset", {d.onset_lo, d.onset_hi}},
                       {"duration", {d.duration_lo, d.duration_hi}}});
    sc.push_back({{"name", x.name}, {"steps", steps}});
  }
  j["scenarios"] = sc;
  return j;
}

nlohmann::json sweep_manifest(const SweepConfig& s, std::uint64_t seed, int shard, int shards) {
  nlohmann::json cells = nlohmann::json::array();
  for (const Cell& c : enumerate_cells(s))
    cells.push_back({{"id", c.id},
                     {"pipeline", s.pipelines[c.pipeline]},
                     {"case", s.cases[c.case_index].name},
                     {"parameter", c.parameter},
                     {"level", s.levels[c.level_index]},
                     {"scenario", s.scenarios[c.scenario_index].name}});
  nlohmann::json m = {{"seed", seed}, {"config", sweep_config_json(s)}, {"cells", cells}};
  if (shards > 1) m["shard"] = {shard, shards};
  return m;
}

void run_trials_locally(const SweepConfig& s, const std::vector<std::pair<int, int>>& pending, std::uint64_t seed,
                        int threads, const RowSink& sink) {
  const std::vector<Cell> cells = enumerate_cells(s);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < static_cast<long>(pending.size()); ++i) {
    const auto [ci, t] = pending[i];
    sink(ci, t, run_trial(s, cells[ci], t, seed));
  }
}

namespace {
// A resume must find the manifest it would write; a new directory gets it.
void check_or_write_manifest(const std::string& out_dir, const nlohmann::json& manifest) {
  const std::string path = out_dir + "/manifest.json";
  std::ifstream in(path);
  if (!in) {
    write_file_atomically(path, manifest.dump(2) + "\n");
    return;
  }
  nlohmann::json old;
  try {
    in >> old;
  } catch (...) {
    old = nullptr;
  }
  if (old != manifest)
    throw ConfigError(out_dir, "", "holds a sweep of another config, seed or shard (manifest.json differs); use "
                                   "another --out directory or remove this one");
}

// The trials of this process's shard: each one's row once done, and what is left.
struct Ledger {
  std::vector<std::vector<nlohmann::json>> done;  ///< [cell][trial]
  std::vector<std::pair<int, int>> pending;       ///< (cell, trial) still to run
  std::vector<long> left;                         ///< per cell: owned trials not done
  long total = 0, finished = 0, ran = 0, cells_done = 0;
};

bool owned(const SweepConfig& s, const SweepRunOptions& o, int ci, int t) {
  return in_shard(static_cast<long>(ci) * s.trials + t, o.shard, o.shards);
}

// What is already done: the final rows of an earlier complete run, and the journal.
Ledger load_ledger(const SweepConfig& s, const SweepRunOptions& o, const std::vector<Cell>& cells) {
  std::map<std::string, int> cell_index;
  for (const Cell& c : cells) cell_index[c.id] = c.index;
  Ledger L;
  L.done.assign(cells.size(), std::vector<nlohmann::json>(s.trials));
  std::vector<std::vector<char>> have(cells.size(), std::vector<char>(s.trials, 0));
  for (const std::string& p : {o.out_dir + "/trials.jsonl", o.out_dir + "/journal.jsonl"})
    for (nlohmann::json& r : read_rows(p)) {
      const auto it = cell_index.find(r.value("cell", ""));
      const int t = r.value("trial", -1);
      if (it == cell_index.end() || t < 0 || t >= s.trials || !owned(s, o, it->second, t)) continue;
      L.done[it->second][t] = std::move(r);
      have[it->second][t] = 1;
    }
  L.left.assign(cells.size(), 0);
  for (const Cell& c : cells)
    for (int t = 0; t < s.trials; ++t) {
      if (!owned(s, o, c.index, t)) continue;
      ++L.total;
      if (!have[c.index][t]) {
        L.pending.emplace_back(c.index, t);
        ++L.left[c.index];
      }
    }
  L.finished = L.total - static_cast<long>(L.pending.size());
  for (long l : L.left) L.cells_done += l == 0;
  return L;
}

// Runs the pending trials, appending each row to journal.jsonl as it ends (flushed, so
// a crash loses no finished trial) and reporting progress.
void run_pending(const SweepConfig& s, const SweepRunOptions& o, Ledger& L, std::chrono::steady_clock::time_point t0) {
  const std::string journal_path = o.out_dir + "/journal.jsonl";
  std::FILE* journal = std::fopen(journal_path.c_str(), "a");
  if (!journal) throw std::runtime_error("cannot append to " + journal_path);
  const long cells = static_cast<long>(L.left.size());
  std::mutex mu;
  if (o.progress) o.progress({L.finished, L.total, L.cells_done, cells, 0, 0.0});
  const RowSink sink = [&](int ci, int t, nlohmann::json row) {
    const std::string line = row.dump() + "\n";
    std::lock_guard<std::mutex> lock(mu);
    std::fwrite(line.data(), 1, line.size(), journal);
    std::fflush(journal);
    L.done[ci][t] = std::move(row);
    ++L.finished;
    ++L.ran;
    if (--L.left[ci] == 0) ++L.cells_done;
    if (o.progress) o.progress({L.finished, L.total, L.cells_done, cells, L.ran, seconds_since(t0)});
  };
  (o.executor ? o.executor : TrialExecutor(run_trials_locally))(s, L.pending, o.seed, o.threads, sink);
  ::fsync(::fileno(journal));
  std::fclose(journal);
}
}  // namespace

SweepOutcome run_sweep(const SweepConfig& s, const SweepRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards)
    throw ConfigError("--shard", "", std::to_string(o.shard) + "/" + std::to_string(o.shards) + " is not a shard; allowed: K/N with 1 <= K <= N");
  ensure_dir(o.out_dir);
  const nlohmann::json manifest = sweep_manifest(s, o.seed, o.shard, o.shards);
  check_or_write_manifest(o.out_dir, manifest);
  const std::vector<Cell> cells = enumerate_cells(s);
  Ledger L = load_ledger(s, o, cells);
  run_pending(s, o, L, t0);

  std::vector<nlohmann::json> rows;
  rows.reserve(L.total);
  SweepOutcome out;
  for (const Cell& c : cells)
    for (int t = 0; t < s.trials; ++t)
      if (owned(s, o, c.index, t)) {
        out.successes += L.done[c.index][t].value("success", false);
        rows.push_back(std::move(L.done[c.index][t]));
      }
  write_final(o.out_dir, manifest, rows, o.shards == 1);
  out.trials_total = L.total;
  out.trials_run = L.ran;
  out.seconds = seconds_since(t0);
  write_run(o.out_dir, {{"threads", o.threads}, {"trials_run", L.ran}, {"seconds", out.seconds},
                        {"trials_per_second", L.ran > 0 ? L.ran / std::max(out.seconds, 1e-9) : 0.0},
                        {"shard", {o.shard, o.shards}}});
  std::remove((o.out_dir + "/journal.jsonl").c_str());
  return out;
}

}  // namespace swingup::mc
