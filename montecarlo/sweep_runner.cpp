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
#include "swingup/atomic_file.hpp"
#include "swingup/params_json.hpp"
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
  nlohmann::json p = nlohmann::json::array();
  for (TrackingLaw l : s.pipelines) p.push_back(to_string(l));
  j["pipelines"] = p;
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

nlohmann::json summarise(const SweepConfig& s, const std::vector<nlohmann::json>& rows, std::uint64_t seed) {
  const std::vector<Cell> cells = enumerate_cells(s);
  std::map<std::string, std::vector<const nlohmann::json*>> by_cell;
  for (const auto& r : rows) by_cell[r.at("cell").get<std::string>()].push_back(&r);
  // metric name -> how to read it from a row's metrics object
  const std::vector<std::pair<std::string, std::function<nlohmann::json(const nlohmann::json&)>>> metrics = {
      {"max_torque", [](const nlohmann::json& m) { return m["max_torque"]; }},
      {"max_torque_tracking", [](const nlohmann::json& m) { return m["max_torque_tracking"]; }},
      {"state_error_at_switch_l1", [](const nlohmann::json& m) { return m["state_error_at_switch_l1"]; }},
      {"final_error_l1", [](const nlohmann::json& m) { return m["final_error_l1"]; }},
      {"settle_time", [](const nlohmann::json& m) { return m["settle_time"]; }},
      {"delta_q1", [](const nlohmann::json& m) { return m["fluctuation"][0]["delta"]; }},
      {"delta_q2", [](const nlohmann::json& m) { return m["fluctuation"][1]["delta"]; }},
      {"delta_q3", [](const nlohmann::json& m) { return m["fluctuation"][2]["delta"]; }},
      {"peak_tracking_error", [](const nlohmann::json& m) { return m["peak_tracking_error"]; }},
      {"peak_disturbed_error", [](const nlohmann::json& m) { return m["peak_disturbed_error"]; }},
      {"recovery_time", [](const nlohmann::json& m) { return m["recovery_time"]; }},
  };
  nlohmann::json out;
  out["seed"] = seed;
  out["config"] = sweep_config_json(s);
  out["git_revision"] = SWINGUP_GIT_REVISION;
  out["interval"] = "Wilson score, 95 %";
  nlohmann::json jc = nlohmann::json::array();
  for (const Cell& c : cells) {
    const auto& rs = by_cell[c.id];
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
    cell["id"] = c.id;
    cell["pipeline"] = to_string(s.pipelines[c.pipeline]);
    cell["case"] = s.cases[c.case_index].name;
    cell["parameter"] = c.parameter;
    cell["level"] = s.levels[c.level_index];
    cell["scenario"] = s.scenarios[c.scenario_index].name;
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

SweepOutcome run_sweep(const SweepConfig& s, const SweepRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  ::mkdir(o.out_dir.c_str(), 0755);
  struct stat st;
  if (::stat(o.out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw std::runtime_error("cannot create the output directory " + o.out_dir);
  const std::string manifest_path = o.out_dir + "/manifest.json", journal_path = o.out_dir + "/journal.jsonl",
                    trials_path = o.out_dir + "/trials.jsonl";
  nlohmann::json manifest = {{"seed", o.seed}, {"config", sweep_config_json(s)}};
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
        throw ConfigError(o.out_dir, "", "holds a sweep of another config or seed (manifest.json differs); use another "
                                          "--out directory or remove this one");
    } else {
      write_file_atomically(manifest_path, manifest.dump(2) + "\n");
    }
  }
  const std::vector<Cell> cells = enumerate_cells(s);
  std::map<std::string, int> cell_index;
  for (const Cell& c : cells) cell_index[c.id] = c.index;
  // What is already done: the final rows of an earlier complete run, and the journal.
  std::vector<std::vector<nlohmann::json>> done(cells.size(), std::vector<nlohmann::json>(s.trials));
  std::vector<std::vector<char>> have(cells.size(), std::vector<char>(s.trials, 0));
  for (const std::string& p : {trials_path, journal_path})
    for (nlohmann::json& r : read_rows(p)) {
      const auto it = cell_index.find(r.value("cell", ""));
      const int t = r.value("trial", -1);
      if (it == cell_index.end() || t < 0 || t >= s.trials) continue;
      done[it->second][t] = std::move(r);
      have[it->second][t] = 1;
    }
  std::vector<std::pair<int, int>> pending;
  std::vector<long> left(cells.size(), 0);
  for (const Cell& c : cells)
    for (int t = 0; t < s.trials; ++t)
      if (!have[c.index][t]) {
        pending.emplace_back(c.index, t);
        ++left[c.index];
      }
  const long total = static_cast<long>(cells.size()) * s.trials;
  long finished = total - static_cast<long>(pending.size()), ran = 0;
  long cells_done = 0;
  for (long l : left) cells_done += l == 0;
  std::FILE* journal = std::fopen(journal_path.c_str(), "a");
  if (!journal) throw std::runtime_error("cannot append to " + journal_path);
  std::mutex mu;
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (o.progress) o.progress({finished, total, cells_done, static_cast<long>(cells.size()), 0, 0.0});
#pragma omp parallel for schedule(dynamic, 1) num_threads(o.threads)
  for (long i = 0; i < static_cast<long>(pending.size()); ++i) {
    const auto [ci, t] = pending[i];
    nlohmann::json row = run_trial(s, cells[ci], t, o.seed);
    const std::string line = row.dump() + "\n";
    std::lock_guard<std::mutex> lock(mu);
    std::fwrite(line.data(), 1, line.size(), journal);
    std::fflush(journal);
    done[ci][t] = std::move(row);
    ++finished;
    ++ran;
    if (--left[ci] == 0) ++cells_done;
    if (o.progress) o.progress({finished, total, cells_done, static_cast<long>(cells.size()), ran, seconds()});
  }
  ::fsync(::fileno(journal));
  std::fclose(journal);

  std::vector<nlohmann::json> rows;
  rows.reserve(total);
  std::ostringstream lines;
  SweepOutcome out;
  for (const Cell& c : cells)
    for (int t = 0; t < s.trials; ++t) {
      lines << done[c.index][t].dump() << '\n';
      out.successes += done[c.index][t].value("success", false);
      rows.push_back(std::move(done[c.index][t]));
    }
  write_file_atomically(trials_path, lines.str());
  write_file_atomically(o.out_dir + "/summary.json", summarise(s, rows, o.seed).dump(2) + "\n");
  out.trials_total = total;
  out.trials_run = ran;
  out.seconds = seconds();
  nlohmann::json run = {{"threads", o.threads},
                        {"trials_run", ran},
                        {"seconds", out.seconds},
                        {"trials_per_second", ran > 0 ? ran / std::max(out.seconds, 1e-9) : 0.0},
                        {"machine", machine_text()},
                        {"git_revision", SWINGUP_GIT_REVISION}};
  write_file_atomically(o.out_dir + "/run.json", run.dump(2) + "\n");
  std::remove(journal_path.c_str());
  return out;
}

}  // namespace swingup::mc
