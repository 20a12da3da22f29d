#include "sweep_runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/gzip_file.hpp"
#include "swingup/files/json_file.hpp"
#include "sweep_files.hpp"
#include "swingup/numerics/parallel.hpp"

namespace swingup::mc {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

nlohmann::json sweep_manifest(const SweepPlan& s, std::uint64_t seed, int shard, int shards) {
  nlohmann::json cells = nlohmann::json::array();
  for (const PlanCell& c : s.cells) {
    cells.push_back({{"id", c.id},
                     {"pipeline", c.pipeline},
                     {"case", c.case_name},
                     {"parameter", c.parameter},
                     {"level", c.level},
                     {"scenario", c.scenario}});
    if (c.trials > 0) cells.back()["trials"] = c.trials;  // only where it is the cell's own
  }
  nlohmann::json m = {{"seed", seed}, {"code_revision", code_revision()}, {"config", s.config}, {"cells", cells}};
  m["run_id"] = run_identity(m);
  if (shards > 1) m["shard"] = {shard, shards};
  return m;
}

std::vector<std::pair<size_t, size_t>> trial_batches(const SweepPlan& s, const std::vector<std::pair<int, int>>& pending,
                                                     int threads) {
  std::vector<std::pair<size_t, size_t>> out;
  // Batches of up to kTrialsPerBatch, but small enough that every thread gets two (an
  // MPI chunk holds a few trials per thread), and never narrower than the lanes.
  const size_t per_thread = pending.size() / (2 * static_cast<size_t>(std::max(threads, 1)));
  const size_t most = s.run_cell && s.lanes > 1
                          ? std::clamp(per_thread, static_cast<size_t>(s.lanes), static_cast<size_t>(kTrialsPerBatch))
                          : 1;
  for (size_t i = 0; i < pending.size();) {
    size_t j = i + 1;
    while (j < pending.size() && j - i < most && pending[j].first == pending[i].first) ++j;
    out.push_back({i, j});
    i = j;
  }
  return out;
}

std::vector<nlohmann::json> run_batch(const SweepPlan& s, const std::vector<std::pair<int, int>>& pending,
                                      std::pair<size_t, size_t> b, std::uint64_t seed) {
  if (b.second - b.first == 1 || !s.run_cell) {
    std::vector<nlohmann::json> rows;
    for (size_t i = b.first; i < b.second; ++i) rows.push_back(s.run(pending[i].first, pending[i].second, seed));
    return rows;
  }
  std::vector<int> trials;
  for (size_t i = b.first; i < b.second; ++i) trials.push_back(pending[i].second);
  return s.run_cell(pending[b.first].first, trials, seed, s.lanes);
}

void run_trials_locally(const SweepPlan& s, const std::vector<std::pair<int, int>>& pending, std::uint64_t seed,
                        int threads, const RowSink& sink) {
  // A worker takes a batch of one cell's trials (trial_batches); each row is the one
  // the trial gives alone, so the batching changes no byte. A batch's rows reach the
  // sink (the journal) when the batch ends. The sink throws when the journal cannot be
  // written: the loop stops and rethrows.
  const std::vector<std::pair<size_t, size_t>> batches = trial_batches(s, pending, threads);
  parallel_for(static_cast<long>(batches.size()), threads, [&](long k) {
    std::vector<nlohmann::json> rows = run_batch(s, pending, batches[k], seed);
    for (size_t i = batches[k].first; i < batches[k].second; ++i)
      sink(pending[i].first, pending[i].second, std::move(rows[i - batches[k].first]));
  });
}

namespace {
std::string without_revision(nlohmann::json m) {
  m.erase("code_revision");
  m.erase("code_revisions");
  return m.dump();
}

// A resume must find the manifest it would write; a new directory gets it. Rows of
// another code revision are refused unless allowed, and then recorded as mixed.
void check_or_write_manifest(const std::string& out_dir, const nlohmann::json& manifest, bool allow_mixed) {
  const std::string path = out_dir + "/manifest.json";
  if (::access(path.c_str(), F_OK) != 0) {
    write_file_atomically(path, manifest.dump(2) + "\n");
    return;
  }
  nlohmann::json old = read_json_file(path);
  if (without_revision(old) != without_revision(manifest))
    throw ConfigError(out_dir, "", "holds a sweep of another config, seed or shard (manifest.json differs); use "
                                   "another --out directory or remove this one");
  const std::string was = old.is_object() ? old.value("code_revision", "none") : "none", now = manifest["code_revision"];
  if (was == now) return;
  if (!allow_mixed)
    throw ConfigError(path, "code_revision", "= \"" + was + "\": its rows come from another build than this one (\"" + now +
                                                 "\"); resume with that build, use another --out, or pass --allow-mixed-revisions");
  nlohmann::json seen = old.contains("code_revisions") ? old["code_revisions"] : nlohmann::json::array({was});
  if (std::find(seen.begin(), seen.end(), now) == seen.end()) seen.push_back(now);
  old["code_revision"] = "mixed";
  old["code_revisions"] = seen;
  write_file_atomically(path, old.dump(2) + "\n");
}

// The trials of this process's shard: where each one's row is once done (the rows stay
// in their files until the final write reads them back a cell at a time), and what is left.
struct Ledger {
  std::string run;                                ///< the run identity every row carries
  TrialIndex index;                               ///< each cell's trials and where they fall among all
  RowFiles files;                                 ///< the final rows of an earlier run (plain), journal.jsonl
  std::uint32_t journal_file = 0;
  std::vector<std::vector<RowRef>> done;          ///< [cell][trial]; length 0 while not done
  std::vector<std::pair<int, int>> pending;       ///< (cell, trial) still to run
  std::vector<long> left;                         ///< per cell: owned trials not done
  long total = 0, finished = 0, ran = 0, cells_done = 0;
  size_t journal_bytes = 0;                       ///< the journal's complete lines
  bool journal_torn = false;                      ///< its last line was cut short (a kill)
};

bool owned(const Ledger& L, const SweepRunOptions& o, int ci, int t) {
  return in_shard(L.index.global(static_cast<size_t>(ci), t), o.shard, o.shards);
}

// Where the rows of an earlier run are, into the ledger (a later row of a trial wins);
// a row of no cell or trial of this shard is an error.
JsonLines take_rows(const SweepRunOptions& o, const std::map<std::string, int>& cell_index,
                    const std::string& path, TornTail tail, Ledger& L) {
  const std::uint32_t file = L.files.add(path);
  if (tail == TornTail::Drop) L.journal_file = file;  // the journal: this run appends to it
  return scan_rows(path, tail, file, [&](nlohmann::json& r, long line, const RowRef& at) {
    check_row_run(r, L.run, line_of(path, line));  // a directory's rows are this run's, or refused
    const auto it = cell_index.find(r["cell"].get<std::string>());
    const long t = r["trial"].get<long>();
    if (it == cell_index.end() || t >= L.index.count[it->second] || !owned(L, o, it->second, static_cast<int>(t)))
      throw ConfigError(line_of(path, line), "", "trial " + std::to_string(t) + " of " + r["cell"].get<std::string>() +
                                                     " is not a trial of this sweep or shard");
    L.done[it->second][t] = at;
  });
}

// The final rows of an earlier run, as a plain file that RowFiles can read back at offsets:
// trials.jsonl.gz is unpacked into DIR/trials.resume.jsonl (removed by run_sweep at the
// end); a legacy plain trials.jsonl is read where it is.
std::string earlier_rows(const std::string& dir) {
  const std::string rows = final_rows_path(dir), plain = dir + "/" + kResumeRows;
  if (rows.size() < 3 || rows.compare(rows.size() - 3, 3, ".gz") != 0 || ::access(rows.c_str(), F_OK) != 0) return rows;
  // A bad gzip file is bad input (exit 2, naming it); a failed write of the copy is not.
  const auto reading = [&rows](const auto& read) {
    try {
      return read();
    } catch (const std::runtime_error& e) {
      throw ConfigError(rows, "", e.what());
    }
  };
  AtomicFileWriter out(plain);
  auto in = reading([&] { return std::make_unique<GzipReader>(rows); });
  for (std::string block; reading([&] { return in->next(block); });) out.write(block);
  out.commit();
  return plain;
}

// What is already done: the final rows of an earlier complete run, and the journal.
void load_ledger(const SweepPlan& s, const SweepRunOptions& o, const std::vector<PlanCell>& cells, const std::string& run, Ledger& L) {
  std::map<std::string, int> cell_index;
  for (size_t i = 0; i < cells.size(); ++i) cell_index[cells[i].id] = static_cast<int>(i);
  L.index = trial_index(s);
  L.run = run;
  L.done.resize(cells.size());
  for (size_t ci = 0; ci < cells.size(); ++ci) L.done[ci].resize(L.index.count[ci]);
  take_rows(o, cell_index, earlier_rows(o.out_dir), TornTail::Refuse, L);
  const JsonLines journal = take_rows(o, cell_index, o.out_dir + "/journal.jsonl", TornTail::Drop, L);
  L.journal_bytes = journal.complete_bytes;
  L.journal_torn = journal.torn_tail;
  L.left.assign(cells.size(), 0);
  for (int ci = 0; ci < static_cast<int>(cells.size()); ++ci)
    for (int t = 0; t < L.index.count[ci]; ++t) {
      if (!owned(L, o, ci, t)) continue;
      ++L.total;
      if (L.done[ci][t].length == 0) {
        L.pending.emplace_back(ci, t);
        ++L.left[ci];
      }
    }
  L.finished = L.total - static_cast<long>(L.pending.size());
  for (long l : L.left) L.cells_done += l == 0;
}

// Runs the pending trials, appending each row to journal.jsonl as it ends, or as its batch
// ends when the trials run in lanes (a crash loses no journaled row, only the batches in
// flight; a failed write stops the sweep at once) and reporting progress.
void run_pending(const SweepPlan& s, const SweepRunOptions& o, Ledger& L, std::chrono::steady_clock::time_point t0) {
  Journal journal(o.out_dir + "/journal.jsonl", L.journal_bytes, L.journal_torn);
  const long cells = static_cast<long>(L.left.size());
  std::mutex mu;
  if (o.progress) o.progress({L.finished, L.total, L.cells_done, cells, 0, 0.0});
  const RowSink sink = [&](int ci, int t, nlohmann::json row) {
    row["run"] = L.run;
    const std::string line = row.dump() + "\n";
    std::lock_guard<std::mutex> lock(mu);
    const std::uint64_t at = journal.append(line);  // throws on a failed write: the executor stops and rethrows
    L.done[ci][t] = RowRef{at, static_cast<std::uint32_t>(line.size() - 1), L.journal_file};
    ++L.finished;
    ++L.ran;
    if (--L.left[ci] == 0) ++L.cells_done;
    if (o.progress) o.progress({L.finished, L.total, L.cells_done, cells, L.ran, seconds_since(t0)});
  };
  (o.executor ? o.executor : TrialExecutor(run_trials_locally))(s, L.pending, o.seed, o.threads, sink);
  journal.close();
}
}  // namespace

SweepOutcome run_sweep(const SweepPlan& s, const SweepRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards)
    throw ConfigError("--shard", "", std::to_string(o.shard) + "/" + std::to_string(o.shards) + " is not a shard; allowed: K/N with 1 <= K <= N");
  ensure_dir(o.out_dir);
  const DirLock lock(o.out_dir);  // one process writes a directory at a time
  const nlohmann::json manifest = sweep_manifest(s, o.seed, o.shard, o.shards);
  check_or_write_manifest(o.out_dir, manifest, o.allow_mixed_revisions);
  Ledger L;
  load_ledger(s, o, s.cells, manifest["run_id"].get<std::string>(), L);
  run_pending(s, o, L, t0);

  SweepOutcome out;
  write_final_by_cell(o.out_dir, manifest, o.shards == 1, [&](size_t ci, const RowTaker& take) {
    for (int t = 0; t < L.index.count[ci]; ++t)
      if (owned(L, o, static_cast<int>(ci), t)) {
        const nlohmann::json row = L.files.read(L.done[ci][t]);
        out.successes += row.value("success", false);
        take(row);
      }
  });
  out.trials_total = L.total;
  out.trials_run = L.ran;
  out.seconds = seconds_since(t0);
  write_run(o.out_dir, {{"threads", o.threads}, {"lanes", s.run_cell ? s.lanes : 1}, {"trials_run", L.ran}, {"seconds", out.seconds},
                        {"trials_per_second", L.ran > 0 ? L.ran / std::max(out.seconds, 1e-9) : 0.0},
                        {"shard", {o.shard, o.shards}},
                        // The manifest keeps the path as given (shards on other machines
                        // compare it); the report reloads the config from any directory by this.
                        {"config_file", std::filesystem::absolute(s.path).lexically_normal().string()}});
  std::remove((o.out_dir + "/journal.jsonl").c_str());
  std::remove((o.out_dir + "/" + kResumeRows).c_str());
  return out;
}

}  // namespace swingup::mc
