#include "sweep_runner.hpp"

#include <omp.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "statistics.hpp"
#include "swingup/io/atomic_file.hpp"
#include "swingup/io/params_json.hpp"
#include "trial.hpp"

#ifndef SWINGUP_GIT_REVISION
#define SWINGUP_GIT_REVISION "unknown"
#endif

namespace swingup::mc {

namespace {
const char* distribution_name(Distribution d) { return d == Distribution::Uniform ? "uniform" : "normal"; }

// Lines of a JSON Lines file that parse completely; a torn last line is skipped.
std::vector<nlohmann::json> read_rows(const std::string& path) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(path);
  if (!in) return rows;
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t start = 0;
  while (start < all.size()) {
    const size_t nl = all.find('\n', start);
    if (nl == std::string::npos) break;  // no newline: the write was cut short
    try {
      rows.push_back(nlohmann::json::parse(all.begin() + start, all.begin() + nl));
    } catch (const nlohmann::json::parse_error&) {
    }
    start = nl + 1;
  }
  return rows;
}

std::string machine_text() {
  struct utsname u;
  std::string s = ::uname(&u) == 0 ? std::string(u.sysname) + " " + u.release + " " + u.machine : "unknown";
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      s += ", " + line.substr(line.find(':') + 2);
      break;
    }
  return s + ", " + std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)) + " cores";
}

std::string failure_class(const std::string& f) {
  const size_t at = f.find(" at t =");
  return at == std::string::npos ? f : f.substr(0, at);
}
}  // namespace

nlohmann::json sweep_config_json(const SweepConfig& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["path"] = s.path;
  j["trials"] = s.trials;
  j["mode"] = s.one_at_a_time ? "one_at_a_time" : "joint";
  j["distribution"] = distribution_name(s.distribution);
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

nlohmann::json summarise(const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows) {
  std::map<std::string, std::vector<const nlohmann::json*>> by_cell;
  for (const auto& r : rows) by_cell[r.at("cell").get<std::string>()].push_back(&r);
  // metric name -> how to read it from a row's metrics object
  const std::vector<std::pair<std::string, std::function<nlohmann::json(const nlohmann::json&)>>> metrics = {
      {"max_torque", [](const nlohmann::json& m) { return m["max_torque"]; }},
      {"max_torque_tracking", [](const nlohmann::json& m) { return m["max_torque_tracking"]; }},
      {"state_error_at_switch_l1", [](const nlohmann::json& m) { return m["state_error_at_switch_l1"]; }},
      {"final_error_l1", [](const nlohmann::json& m) { return m["final_error_l1"]; }},
      {"deviation_from_prediction_l1", [](const nlohmann::json& m) { return m["deviation_from_prediction_l1"]; }},
      {"settle_time", [](const nlohmann::json& m) { return m["settle_time"]; }},
      {"delta_q1", [](const nlohmann::json& m) { return m["fluctuation"][0]["delta"]; }},
      {"delta_q2", [](const nlohmann::json& m) { return m["fluctuation"][1]["delta"]; }},
      {"delta_q3", [](const nlohmann::json& m) { return m["fluctuation"][2]["delta"]; }},
      {"peak_tracking_error", [](const nlohmann::json& m) { return m["peak_tracking_error"]; }},
      {"peak_disturbed_error", [](const nlohmann::json& m) { return m["peak_disturbed_error"]; }},
      {"recovery_time", [](const nlohmann::json& m) { return m["recovery_time"]; }},
  };
  nlohmann::json out;
  out["seed"] = manifest["seed"];
  out["config"] = manifest["config"];
  out["git_revision"] = SWINGUP_GIT_REVISION;
  out["interval"] = "Wilson score, 95 %";
  nlohmann::json jc = nlohmann::json::array();
  for (const nlohmann::json& c : manifest["cells"]) {
    const auto& rs = by_cell[c["id"].get<std::string>()];
    long ok = 0;
    std::map<std::string, long> failures;
    std::vector<std::vector<double>> values(metrics.size());
    for (const nlohmann::json* r : rs) {
      if (r->at("success").get<bool>()) ++ok;
      else failures[failure_class(r->at("failure").get<std::string>())]++;
      const nlohmann::json& m = r->at("metrics");
      if (m.is_null()) continue;
      for (size_t k = 0; k < metrics.size(); ++k) {
        const nlohmann::json v = metrics[k].second(m);
        if (v.is_number()) values[k].push_back(v.get<double>());
      }
    }
    const long n = static_cast<long>(rs.size());
    const auto ci = wilson95(ok, n);
    nlohmann::json cell;
    for (const char* k : {"id", "pipeline", "case", "parameter", "level", "scenario"}) cell[k] = c[k];
    cell["trials"] = n;
    cell["successes"] = ok;
    cell["success_rate"] = n ? static_cast<double>(ok) / n : 0.0;
    cell["ci95"] = {ci.first, ci.second};
    nlohmann::json jm;
    for (size_t k = 0; k < metrics.size(); ++k) {
      auto pc = [&](double q) {
        const double v = percentile(values[k], q);
        return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
      };
      jm[metrics[k].first] = {{"p5", pc(5)}, {"p50", pc(50)}, {"p95", pc(95)}, {"n", values[k].size()}};
    }
    cell["metrics"] = jm;
    cell["failures"] = failures;
    jc.push_back(cell);
  }
  out["cells"] = jc;
  return out;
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
void ensure_dir(const std::string& d) {
  ::mkdir(d.c_str(), 0755);
  struct stat st;
  if (::stat(d.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw std::runtime_error("cannot create the directory " + d);
}

// Final files of a directory: its rows in (cell, trial) order, and a summary when the
// rows are a whole sweep.
void write_final(const std::string& dir, const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows,
                 bool whole) {
  std::ostringstream lines;
  for (const nlohmann::json& r : rows) lines << r.dump() << '\n';
  write_file_atomically(dir + "/trials.jsonl", lines.str());
  if (whole) write_file_atomically(dir + "/summary.json", summarise(manifest, rows).dump(2) + "\n");
}

void write_run(const std::string& dir, nlohmann::json run) {
  run["machine"] = machine_text();
  run["git_revision"] = SWINGUP_GIT_REVISION;
  write_file_atomically(dir + "/run.json", run.dump(2) + "\n");
}
}  // namespace

SweepOutcome run_sweep(const SweepConfig& s, const SweepRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards)
    throw ConfigError("--shard", "", std::to_string(o.shard) + "/" + std::to_string(o.shards) + " is not a shard; allowed: K/N with 1 <= K <= N");
  ensure_dir(o.out_dir);
  const std::string manifest_path = o.out_dir + "/manifest.json", journal_path = o.out_dir + "/journal.jsonl",
                    trials_path = o.out_dir + "/trials.jsonl";
  const nlohmann::json manifest = sweep_manifest(s, o.seed, o.shard, o.shards);
  {
    std::ifstream in(manifest_path);
    if (in) {
      nlohmann::json old;
      try {
        in >> old;
      } catch (...) {
        old = nullptr;
      }
      if (old != manifest)
        throw ConfigError(o.out_dir, "", "holds a sweep of another config, seed or shard (manifest.json differs); use "
                                          "another --out directory or remove this one");
    } else {
      write_file_atomically(manifest_path, manifest.dump(2) + "\n");
    }
  }
  const std::vector<Cell> cells = enumerate_cells(s);
  std::map<std::string, int> cell_index;
  for (const Cell& c : cells) cell_index[c.id] = c.index;
  auto owned = [&](int ci, int t) { return in_shard(static_cast<long>(ci) * s.trials + t, o.shard, o.shards); };
  // What is already done: the final rows of an earlier complete run, and the journal.
  std::vector<std::vector<nlohmann::json>> done(cells.size(), std::vector<nlohmann::json>(s.trials));
  std::vector<std::vector<char>> have(cells.size(), std::vector<char>(s.trials, 0));
  for (const std::string& p : {trials_path, journal_path})
    for (nlohmann::json& r : read_rows(p)) {
      const auto it = cell_index.find(r.value("cell", ""));
      const int t = r.value("trial", -1);
      if (it == cell_index.end() || t < 0 || t >= s.trials || !owned(it->second, t)) continue;
      done[it->second][t] = std::move(r);
      have[it->second][t] = 1;
    }
  std::vector<std::pair<int, int>> pending;
  std::vector<long> left(cells.size(), 0);
  long total = 0;
  for (const Cell& c : cells)
    for (int t = 0; t < s.trials; ++t) {
      if (!owned(c.index, t)) continue;
      ++total;
      if (!have[c.index][t]) {
        pending.emplace_back(c.index, t);
        ++left[c.index];
      }
    }
  long finished = total - static_cast<long>(pending.size()), ran = 0, cells_done = 0;
  for (long l : left) cells_done += l == 0;
  std::FILE* journal = std::fopen(journal_path.c_str(), "a");
  if (!journal) throw std::runtime_error("cannot append to " + journal_path);
  std::mutex mu;
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (o.progress) o.progress({finished, total, cells_done, static_cast<long>(cells.size()), 0, 0.0});
  const RowSink sink = [&](int ci, int t, nlohmann::json row) {
    const std::string line = row.dump() + "\n";
    std::lock_guard<std::mutex> lock(mu);
    std::fwrite(line.data(), 1, line.size(), journal);
    std::fflush(journal);
    done[ci][t] = std::move(row);
    ++finished;
    ++ran;
    if (--left[ci] == 0) ++cells_done;
    if (o.progress) o.progress({finished, total, cells_done, static_cast<long>(cells.size()), ran, seconds()});
  };
  (o.executor ? o.executor : TrialExecutor(run_trials_locally))(s, pending, o.seed, o.threads, sink);
  ::fsync(::fileno(journal));
  std::fclose(journal);

  std::vector<nlohmann::json> rows;
  rows.reserve(total);
  SweepOutcome out;
  for (const Cell& c : cells)
    for (int t = 0; t < s.trials; ++t)
      if (owned(c.index, t)) {
        out.successes += done[c.index][t].value("success", false);
        rows.push_back(std::move(done[c.index][t]));
      }
  write_final(o.out_dir, manifest, rows, o.shards == 1);
  out.trials_total = total;
  out.trials_run = ran;
  out.seconds = seconds();
  write_run(o.out_dir, {{"threads", o.threads}, {"trials_run", ran}, {"seconds", out.seconds},
                        {"trials_per_second", ran > 0 ? ran / std::max(out.seconds, 1e-9) : 0.0},
                        {"shard", {o.shard, o.shards}}});
  std::remove(journal_path.c_str());
  return out;
}

SweepOutcome merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dirs.empty()) throw ConfigError("merge", "", "no shard directories given");
  nlohmann::json common;
  int n = 0;
  std::vector<std::string> by_shard;
  std::vector<nlohmann::json> manifests;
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
    if (common.is_null()) {
      common = rest;
      n = nn;
      by_shard.assign(n + 1, "");
    } else if (rest != common) {
      throw ConfigError(d, "manifest.json", "has another config or seed than " + dirs.front());
    } else if (nn != n) {
      throw ConfigError(d, "manifest.json", "is shard " + std::to_string(k) + "/" + std::to_string(nn) + ", but " +
                                                dirs.front() + " splits into " + std::to_string(n));
    }
    if (!by_shard[k].empty()) throw ConfigError(d, "manifest.json", "repeats shard " + std::to_string(k) + "/" +
                                                                        std::to_string(n) + " of " + by_shard[k]);
    by_shard[k] = d;
  }
  for (int k = 1; k <= n; ++k)
    if (by_shard[k].empty())
      throw ConfigError(dirs.front(), "", "shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing from the merge");
  const int trials = common["config"]["trials"];
  std::map<std::string, int> cell_index;
  for (const nlohmann::json& c : common["cells"]) cell_index[c["id"]] = static_cast<int>(cell_index.size());
  std::vector<nlohmann::json> rows(cell_index.size() * trials);
  std::vector<char> have(rows.size(), 0);
  for (int k = 1; k <= n; ++k) {
    const std::string& d = by_shard[k];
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
      throw ConfigError(by_shard[k], "trials.jsonl", "is missing trial " + std::to_string(g % trials) + " of " +
                                                         common["cells"][g / trials]["id"].get<std::string>() +
                                                         " (is shard " + std::to_string(k) + " finished?)");
    }
  ensure_dir(out_dir);
  write_file_atomically(out_dir + "/manifest.json", common.dump(2) + "\n");
  write_final(out_dir, common, rows, true);
  SweepOutcome out;
  out.trials_total = static_cast<long>(rows.size());
  for (const nlohmann::json& r : rows) out.successes += r.value("success", false);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_run(out_dir, {{"merged_from", dirs}, {"seconds", out.seconds}});
  return out;
}

}  // namespace swingup::mc
