#include "sweep_merge.hpp"

#include <chrono>
#include <map>

#include "swingup/io/atomic_file.hpp"
#include "sweep_files.hpp"
#include "sweep_runner.hpp"

namespace swingup::mc {

namespace {
// The shards of one split: their common manifest (without "shard") and directory by
// shard number.
struct ShardSet {
  nlohmann::json common;
  int n = 0;
  std::vector<std::string> by_shard;  ///< [1..n]
};

// Reads every shard's manifest; throws unless they are the n shards of one sweep, each once.
ShardSet read_shards(const std::vector<std::string>& dirs) {
  ShardSet set;
  for (const std::string& d : dirs) {
    nlohmann::json m;
    try {
      m = nlohmann::json::parse(read_file(d + "/manifest.json"));
    } catch (const std::exception& e) {
      throw ConfigError(d, "manifest.json", std::string("cannot read a sweep manifest: ") + e.what());
    }
    if (!m.contains("shard")) throw ConfigError(d, "manifest.json", "is not a shard (run with --shard K/N)");
    const int k = m["shard"][0], nn = m["shard"][1];
    nlohmann::json rest = m;
    rest.erase("shard");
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

// Every trial's row in (cell, trial) order; throws unless each shard holds exactly its own trials.
std::vector<nlohmann::json> gather_rows(ShardSet& set) {
  const int trials = set.common["config"]["trials"], n = set.n;
  std::map<std::string, int> cell_index;
  for (const nlohmann::json& c : set.common["cells"]) cell_index[c["id"]] = static_cast<int>(cell_index.size());
  std::vector<nlohmann::json> rows(cell_index.size() * trials);
  std::vector<char> have(rows.size(), 0);
  for (int k = 1; k <= n; ++k) {
    const std::string& d = set.by_shard[k];
    for (nlohmann::json& r : read_rows(d + "/trials.jsonl")) {
      const auto it = cell_index.find(r.value("cell", ""));
      const int t = r.value("trial", -1);
      if (it == cell_index.end() || t < 0 || t >= trials)
        throw ConfigError(d, "trials.jsonl", "holds a row of no cell of this sweep: " + r.value("cell", "?"));
      const long g = static_cast<long>(it->second) * trials + t;
      if (!in_shard(g, k, n))
        throw ConfigError(d, "trials.jsonl", "holds trial " + std::to_string(t) + " of " + it->first +
                                                 ", which belongs to another shard");
      if (have[g]) throw ConfigError(d, "trials.jsonl", "repeats trial " + std::to_string(t) + " of " + it->first);
      have[g] = 1;
      rows[g] = std::move(r);
    }
  }
  for (size_t g = 0; g < rows.size(); ++g)
    if (!have[g]) {
      const int k = static_cast<int>(g % n) + 1;
      throw ConfigError(set.by_shard[k], "trials.jsonl", "is missing trial " + std::to_string(g % trials) + " of " +
                                                             set.common["cells"][g / trials]["id"].get<std::string>() +
                                                             " (is shard " + std::to_string(k) + " finished?)");
    }
  return rows;
}
}  // namespace

SweepOutcome merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dirs.empty()) throw ConfigError("merge", "", "no shard directories given");
  ShardSet set = read_shards(dirs);
  const std::vector<nlohmann::json> rows = gather_rows(set);
  ensure_dir(out_dir);
  write_file_atomically(out_dir + "/manifest.json", set.common.dump(2) + "\n");
  write_final(out_dir, set.common, rows, true);
  SweepOutcome out;
  out.trials_total = static_cast<long>(rows.size());
  for (const nlohmann::json& r : rows) out.successes += r.value("success", false);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_run(out_dir, {{"merged_from", dirs}, {"seconds", out.seconds}});
  return out;
}

}  // namespace swingup::mc
