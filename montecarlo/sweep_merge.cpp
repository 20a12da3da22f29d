#include "sweep_merge.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>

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

// Every trial's row in (cell, trial) order; throws unless each shard holds exactly its own trials.
std::vector<nlohmann::json> gather_rows(ShardSet& set) {
  const TrialIndex ix = trial_index(set.common);
  const int n = set.n;
  std::map<std::string, int> cell_index;
  for (const nlohmann::json& c : set.common["cells"]) cell_index[c["id"]] = static_cast<int>(cell_index.size());
  std::vector<nlohmann::json> rows(ix.total);
  std::vector<int> cell_of(ix.total);
  for (size_t ci = 0; ci < ix.count.size(); ++ci) std::fill_n(cell_of.begin() + ix.first[ci], ix.count[ci], static_cast<int>(ci));
  std::vector<char> have(rows.size(), 0);
  for (int k = 1; k <= n; ++k) {
    const std::string& d = set.by_shard[k];
    const std::string rows_file = final_rows_path(d);
    JsonLines lines = read_rows(rows_file, TornTail::Refuse);
    for (size_t i = 0; i < lines.rows.size(); ++i) {
      nlohmann::json& r = lines.rows[i];
      const std::string at = line_of(rows_file, lines.lines[i]), cell = r["cell"];
      const auto it = cell_index.find(cell);
      const long t = r["trial"].get<long>();
      if (it == cell_index.end() || t >= ix.count[it->second])
        throw ConfigError(at, "", "holds a row of no cell or trial of this sweep: " + cell);
      const long g = ix.global(it->second, t);
      if (!in_shard(g, k, n))
        throw ConfigError(at, "", "holds trial " + std::to_string(t) + " of " + cell + ", which belongs to another shard");
      if (have[g]) throw ConfigError(at, "", "repeats trial " + std::to_string(t) + " of " + cell);
      have[g] = 1;
      rows[g] = std::move(r);
    }
  }
  for (size_t g = 0; g < rows.size(); ++g)
    if (!have[g]) {
      const int k = static_cast<int>(g % n) + 1;
      const int ci = cell_of[g];
      throw ConfigError(set.by_shard[k], kFinalRows, "is missing trial " + std::to_string(g - ix.first[ci]) + " of " +
                                                             set.common["cells"][ci]["id"].get<std::string>() +
                                                             " (is shard " + std::to_string(k) + " finished?)");
    }
  return rows;
}
}  // namespace

SweepOutcome merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir, bool allow_mixed_revisions) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dirs.empty()) throw ConfigError("merge", "", "no shard directories given");
  ShardSet set = read_shards(dirs, allow_mixed_revisions);
  const std::vector<nlohmann::json> rows = gather_rows(set);
  const nlohmann::json manifest = merged_manifest(set);
  const FinalFiles files = render_final(manifest, rows, true);  // every check before --out is touched
  ensure_dir(out_dir);
  const DirLock lock(out_dir);
  write_file_atomically(out_dir + "/manifest.json", manifest.dump(2) + "\n");
  write_final(out_dir, files);
  SweepOutcome out;
  out.trials_total = static_cast<long>(rows.size());
  for (const nlohmann::json& r : rows) out.successes += r.value("success", false);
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
