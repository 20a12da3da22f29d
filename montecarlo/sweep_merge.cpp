#include "sweep_merge.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/json_file.hpp"
#include "sweep_files.hpp"
#include "sweep_runner.hpp"

namespace swingup::mc {

namespace {
// The shards of one split: their common manifest (without "shard" and the revision) and
// directory by shard number.
struct ShardSet {
  nlohmann::json common;
  int n = 0;
  std::vector<std::string> by_shard;  ///< [1..n]
  std::vector<std::string> revisions;  ///< distinct code revisions, in the order met
};

// A shard's manifest with its [K, N] checked: 1 <= K <= N <= the directories given (so
// a forged N allocates nothing).
nlohmann::json read_shard_manifest(const std::string& d, size_t dirs, int& k, int& n) {
  const std::string mp = d + "/manifest.json";
  nlohmann::json m = read_json_file(mp);
  check_manifest(m, mp);
  if (!m.contains("shard")) throw ConfigError(mp, "shard", "missing: this is not a shard (run with --shard K/N)");
  const nlohmann::json& sh = m["shard"];
  if (!sh.is_array() || sh.size() != 2) throw ConfigError(mp, "shard", "must be [K, N]");
  n = static_cast<int>(need_integer(sh[1], "", 1, 1000000, mp, "shard[1]"));
  k = static_cast<int>(need_integer(sh[0], "", 1, n, mp, "shard[0]"));
  if (static_cast<size_t>(n) > dirs)
    throw ConfigError(mp, "shard", "= [" + std::to_string(k) + ", " + std::to_string(n) + "]: the sweep splits into " +
                                       std::to_string(n) + " shards, but only " + std::to_string(dirs) +
                                       " directories are given (shards are missing)");
  m.erase("shard");
  return m;
}

// Reads every shard's manifest; throws unless they are the n shards of one sweep, each once.
ShardSet read_shards(const std::vector<std::string>& dirs, bool allow_mixed) {
  ShardSet set;
  for (const std::string& d : dirs) {
    int k = 0, nn = 0;
    nlohmann::json rest = read_shard_manifest(d, dirs.size(), k, nn);
    const std::string rev = rest.value("code_revision", "none");
    rest.erase("code_revision");
    if (set.common.is_null()) {
      set.common = rest;
      set.n = nn;
      set.by_shard.assign(set.n + 1, "");
    } else if (rest != set.common) {
      throw ConfigError(d, "manifest.json", "has another config or seed than " + dirs.front());
    } else if (nn != set.n) {
      throw ConfigError(d, "manifest.json", "is shard " + std::to_string(k) + "/" + std::to_string(nn) + ", but " +
                                                dirs.front() + " splits into " + std::to_string(set.n));
    }
    if (std::find(set.revisions.begin(), set.revisions.end(), rev) == set.revisions.end()) set.revisions.push_back(rev);
    if (set.revisions.size() > 1 && !allow_mixed)
      throw ConfigError(d + "/manifest.json", "code_revision", "= \"" + rev + "\", but " + dirs.front() + " has \"" +
                                                  set.revisions.front() + "\": shards of two builds; pass --allow-mixed-revisions to merge them");
    if (!set.by_shard[k].empty())
      throw ConfigError(d, "manifest.json", "repeats shard " + std::to_string(k) + "/" + std::to_string(set.n) +
                                                " of " + set.by_shard[k]);
    set.by_shard[k] = d;
  }
  for (int k = 1; k <= set.n; ++k)
    if (set.by_shard[k].empty())
      throw ConfigError(dirs.front(), "", "shard " + std::to_string(k) + "/" + std::to_string(set.n) +
                                              " is missing from the merge");
  return set;
}

// The merged manifest: the shards' common one with their revision ("mixed" and the list
// when several were allowed).
nlohmann::json merged_manifest(const ShardSet& set) {
  nlohmann::json m = set.common;
  m["code_revision"] = set.revisions.size() == 1 ? set.revisions.front() : "mixed";
  if (set.revisions.size() > 1) m["code_revisions"] = set.revisions;
  return m;
}

// One shard's rows file read a row at a time, each checked (a merge holds one row per
// shard, whatever the sweep's size: docs/architecture.md, 'Rules the code keeps').
class ShardRows {
 public:
  explicit ShardRows(const std::string& dir) : in_(final_rows_path(dir), TornTail::Refuse) {}
  // The next row, checked; false at the end of the file.
  bool next(nlohmann::json& row, std::string& where) {
    long line = 0;
    size_t offset = 0, length = 0;
    if (!in_.next(row, line, offset, length)) return false;
    check_row(row, in_.path(), line);
    where = line_of(in_.path(), line);
    return true;
  }

 private:
  JsonLineReader in_;
};

// Every trial's row in (cell, trial) order, streamed into `take` a cell at a time: trial g
// (the global index) is the next row of shard g % n + 1, so each shard is read once, in
// order. Throws unless each shard holds exactly its own trials, of this run.
void stream_rows(const ShardSet& set, const std::function<void(const std::function<void(size_t, const RowTaker&)>&)>& write) {
  const TrialIndex ix = trial_index(set.common);
  const int n = set.n;
  const std::string run = set.common.value("run_id", "");
  std::vector<std::unique_ptr<ShardRows>> shards(n + 1);
  for (int k = 1; k <= n; ++k) shards[k] = std::make_unique<ShardRows>(set.by_shard[k]);
  const nlohmann::json& cells = set.common["cells"];
  write([&](size_t ci, const RowTaker& take) {
    const std::string id = cells[ci]["id"].get<std::string>();
    for (long t = 0; t < ix.count[ci]; ++t) {
      const long g = ix.global(ci, t);
      const int k = static_cast<int>(g % n) + 1;
      nlohmann::json r;
      std::string at;
      if (!shards[k]->next(r, at))
        throw ConfigError(set.by_shard[k], kFinalRows, "is missing trial " + std::to_string(t) + " of " + id + " (is shard " + std::to_string(k) + " finished?)");
      if (!run.empty()) check_row_run(r, run, at);
      if (r["cell"].get<std::string>() != id || r["trial"].get<long>() != t)
        throw ConfigError(at, "", "holds trial " + r["trial"].dump() + " of " + r["cell"].get<std::string>() + " where shard " + std::to_string(k) +
                                      "'s next trial is " + std::to_string(t) + " of " + id + " (a row of another shard, repeated or out of order)");
      take(r);
    }
  });
  for (int k = 1; k <= n; ++k) {
    nlohmann::json r;
    std::string at;
    if (shards[k]->next(r, at)) throw ConfigError(at, "", "holds a row beyond this shard's trials: " + r["cell"].dump());
  }
}
}  // namespace

SweepOutcome merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir, bool allow_mixed_revisions) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dirs.empty()) throw ConfigError("merge", "", "no shard directories given");
  ShardSet set = read_shards(dirs, allow_mixed_revisions);
  const nlohmann::json manifest = merged_manifest(set);
  // Every row checked before --out is touched (a first pass, reading each shard once; the
  // merge holds one row per shard, not the sweep).
  stream_rows(set, [&](const std::function<void(size_t, const RowTaker&)>& rows_of) {
    for (size_t ci = 0; ci < manifest["cells"].size(); ++ci) rows_of(ci, [](const nlohmann::json&) {});
  });
  ensure_dir(out_dir);
  const DirLock lock(out_dir);
  // The rows and the summary go to temporaries, renamed only once every row is checked;
  // the manifest last, so a merge stopped before it leaves the older result whole.
  SweepOutcome out;
  stream_rows(set, [&](const std::function<void(size_t, const RowTaker&)>& rows_of) {
    write_final_by_cell(out_dir, manifest, true, [&](size_t ci, const RowTaker& take) {
      rows_of(ci, [&](const nlohmann::json& r) {
        ++out.trials_total, out.successes += r.value("success", false);
        take(r);
      });
    });
  });
  write_file_atomically(out_dir + "/manifest.json", manifest.dump(2) + "\n");
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json run = {{"merged_from", dirs}, {"seconds", out.seconds}};
  // The first shard's config path, for the report (shards from other machines: theirs).
  const std::string first_run = set.by_shard[1] + "/run.json";
  if (std::filesystem::exists(first_run)) {
    const nlohmann::json r = read_json_file(first_run);
    if (r.is_object() && r.contains("config_file") && r["config_file"].is_string()) run["config_file"] = r["config_file"];
  }
  write_run(out_dir, run);
  return out;
}

}  // namespace swingup::mc
