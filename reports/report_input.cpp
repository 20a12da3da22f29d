#include "report_input.hpp"

#include <unistd.h>

#include <sys/stat.h>

#include <algorithm>
#include <tuple>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/json_file.hpp"
#include "sweep_files.hpp"

namespace swingup::report {

using nlohmann::json;

namespace {

json parse_file(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception& e) {
    throw ConfigError(path, "", std::string(e.what()) + " (is this a finished sweep directory?)");
  }
  return parse_json(text, path);
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// A name of the sweep's (docs/architecture.md, 'Rules the code keeps'): a sweep
// directory's files are input like any other, and these reach HTML and gnuplot.
std::string need_name(const json& j, const std::string& key, const std::string& file, const std::string& at) {
  const std::string s = need_as<std::string>(j, key, file, at);
  if (!is_plain_name(s)) throw ConfigError(file, at + key, "is not a name; " + plain_name_rule());
  return s;
}

std::vector<std::string> names(const json& list, const std::string& file, const std::string& where) {
  if (!list.is_array()) throw ConfigError(file, where, "must be an array");
  std::vector<std::string> out;
  for (size_t i = 0; i < list.size(); ++i)
    out.push_back(need_name(list[i], "name", file, where + "[" + std::to_string(i) + "]."));
  return out;
}

CellInfo read_cell(const json& c, const std::string& file, const std::string& at) {
  CellInfo k;
  k.json = &c;
  k.id = need_name(c, "id", file, at);
  k.pipeline = need_name(c, "pipeline", file, at);
  k.case_name = need_name(c, "case", file, at);
  k.parameter = need_name(c, "parameter", file, at);
  k.scenario = need_name(c, "scenario", file, at);
  k.level = need_as<double>(c, "level", file, at);
  // Counts a sweep can hold (kMaxSweepTrials), so that sums over cells and nights cannot overflow.
  k.trials = need_integer(c, "trials", 0, 100000000, file, at);
  k.successes = need_integer(c, "successes", 0, k.trials, file, at);
  k.rate = need_as<double>(c, "success_rate", file, at);
  const auto ci = need_as<std::vector<double>>(c, "ci95", file, at);
  if (ci.size() != 2) throw ConfigError(file, at + "ci95", "must hold two numbers");
  k.lo = ci[0];
  k.hi = ci[1];
  need(c, "metrics", file, at);
  need(c, "failures", file, at);
  return k;
}

// The summary and the manifest beside it are of one run: a sweep or merge stopped between
// its writes leaves them apart, and then nothing in the directory is trusted.
void check_run_identity(const SweepInput& in, const std::string& dir) {
  if (in.summary.contains("run_id") && !in.summary["run_id"].is_string())
    throw ConfigError(dir + "/summary.json", "run_id", "is not a string");
  const std::string manifest = dir + "/manifest.json";
  if (::access(manifest.c_str(), F_OK) != 0) return;
  const json m = parse_file(manifest);
  const std::string ours = in.summary.contains("run_id") ? in.summary["run_id"].get<std::string>() : "";
  const std::string theirs = m.is_object() && m.contains("run_id") && m["run_id"].is_string() ? m["run_id"].get<std::string>() : "";
  if (ours != theirs)
    throw ConfigError(manifest, "run_id", "is not summary.json's run (" + (ours.empty() ? std::string("none") : ours) +
                                              "): a sweep or merge was stopped between its writes; rerun it");
}

// A row as the report keeps it (TrialInfo).
TrialInfo trial_of(const json& r, const CellInfo* cell) {
  TrialInfo t;
  t.cell = cell, t.success = r["success"].get<bool>(), t.trial = static_cast<int>(r["trial"].get<long>());
  const json& m = r["metrics"];
  if (!m.is_object()) return t;
  t.has_metrics = true;
  const auto number = [&m](const char* k) { return m.contains(k) && m[k].is_number() ? m[k].get<double>() : NAN; };
  t.max_torque = number("max_torque"), t.max_applied_torque = number("max_applied_torque");
  t.state_error_at_switch_l1 = number("state_error_at_switch_l1"), t.settle_time = number("settle_time");
  if (m.contains("fluctuation") && m["fluctuation"].is_array())
    for (size_t j = 0; j < t.fluctuation_delta.size() && j < m["fluctuation"].size(); ++j) {
      const json& f = m["fluctuation"][j];
      if (f.is_object() && f.contains("delta") && f["delta"].is_number()) t.fluctuation_delta[j] = f["delta"].get<double>();
    }
  return t;
}

void read_trials(SweepInput& in, const std::string& file) {
  std::map<std::string, const CellInfo*> by_id;
  for (const CellInfo& c : in.cells) by_id[c.id] = &c;
  // A row at a time, each checked (a cut-short last line refused), kept as a TrialInfo.
  for_each_json_line(file, TornTail::Refuse, true, [&](json& r, long line, size_t, size_t) {
    mc::check_row(r, file, line);
    const auto it = by_id.find(r["cell"].get<std::string>());
    if (it == by_id.end()) throw ConfigError(line_of(file, line), "cell", "names a cell that summary.json does not hold");
    if (in.summary.contains("run_id"))  // rows of another run beside this summary are refused
      mc::check_row_run(r, in.summary["run_id"].get<std::string>(), line_of(file, line));
    else if (r.contains("run"))  // a summary of an earlier build beside rows of a run
      throw ConfigError(line_of(file, line), "run", "is a run's identity, but summary.json has none: the rows are not its run's");
    in.trials.push_back(trial_of(r, it->second));
  });
}

// Keys the report reads with a default (value()): each, when present, of the type it is read as.
void check_optional(const json& j, const std::string& file, std::initializer_list<const char*> strings,
                    std::initializer_list<const char*> numbers) {
  if (!j.is_object()) throw ConfigError(file, "", "must be a JSON object");
  for (const char* k : strings)
    if (j.contains(k)) need_as<std::string>(j, k, file);
  for (const char* k : numbers)
    if (j.contains(k)) need_as<double>(j, k, file);
}

// roa.json (swingup roa --out): what the roa section reads, with the types it assumes.
void check_roa(const json& roa, const std::string& file) {
  need(roa, "radius_95", file);
  const json& radii = need(roa, "radii", file);
  const json& dirs = need(roa, "per_direction", file);
  if (!radii.is_array()) throw ConfigError(file, "radii", "must be an array");
  if (!dirs.is_array()) throw ConfigError(file, "per_direction", "must be an array");
  for (size_t i = 0; i < radii.size(); ++i) {
    const std::string at = "radii[" + std::to_string(i) + "].";
    if (!radii[i].is_object()) throw ConfigError(file, at, "must be an object");
    if (radii[i].contains("ci95") && need_as<std::vector<double>>(radii[i], "ci95", file, at).size() != 2)
      throw ConfigError(file, at + "ci95", "must hold two numbers");
  }
  for (size_t i = 0; i < dirs.size(); ++i) need_as<std::string>(dirs[i], "state", file, "per_direction[" + std::to_string(i) + "].");
  if (roa.contains("norm")) need_as<std::string>(roa, "norm", file);
}

int index_of(const std::vector<std::string>& v, const std::string& s) {
  const auto it = std::find(v.begin(), v.end(), s);
  return it == v.end() ? static_cast<int>(v.size()) : static_cast<int>(it - v.begin());
}
}  // namespace

json read_summary(const std::string& path) {
  json s = parse_file(path);
  const json& config = need(s, "config", path);
  need_name(config, "name", path, "config.");
  if (config.contains("path")) need_as<std::string>(config, "path", path, "config.");  // the report shows and reloads it
  check_optional(s, path, {"git_revision", "interval"}, {});
  need(s, "seed", path);
  const std::vector<std::string> pipelines = need_as<std::vector<std::string>>(config, "pipelines", path, "config.");
  for (size_t i = 0; i < pipelines.size(); ++i)
    if (!is_plain_name(pipelines[i])) throw ConfigError(path, "config.pipelines[" + std::to_string(i) + "]", "is not a name; " + plain_name_rule());
  if (!need(s, "cells", path).is_array()) throw ConfigError(path, "cells", "must be an array");
  for (size_t i = 0; i < s["cells"].size(); ++i) read_cell(s["cells"][i], path, "cells[" + std::to_string(i) + "].");
  return s;
}

SweepInput load_sweep_input(const std::string& dir) {
  SweepInput in;
  in.dir = dir;
  const std::string sp = dir + "/summary.json";
  in.summary = read_summary(sp);
  const json& config = in.summary["config"];
  in.pipelines = config["pipelines"].get<std::vector<std::string>>();
  in.cases = names(need(config, "cases", sp, "config."), sp, "config.cases");
  for (size_t i = 0; i < config["cases"].size(); ++i)  // a unit reaches the axes' labels: one of the program's own
    if (const json& c = config["cases"][i]; c.contains("input_unit") && !(c["input_unit"] == "N m" || c["input_unit"] == "N"))
      throw ConfigError(sp, "config.cases[" + std::to_string(i) + "].input_unit", "is not a unit of this program; allowed: \"N m\" or \"N\"");
  in.scenarios = names(need(config, "scenarios", sp, "config."), sp, "config.scenarios");
  if (config.contains("kind")) in.chain = need_as<std::string>(config, "kind", sp, "config.") == "chain";
  for (size_t i = 0; i < in.summary["cells"].size(); ++i)
    in.cells.push_back(read_cell(in.summary["cells"][i], sp, "cells[" + std::to_string(i) + "]."));
  check_run_identity(in, dir);
  read_trials(in, mc::final_rows_path(dir));
  if (exists(dir + "/run.json")) {
    in.run = parse_file(dir + "/run.json");
    check_optional(in.run, dir + "/run.json", {"machine", "config_file"}, {"trials_run", "seconds", "threads", "trials_per_second"});
  }
  if (exists(dir + "/roa.json")) {
    in.roa = parse_file(dir + "/roa.json");
    check_roa(in.roa, dir + "/roa.json");
  }
  return in;
}

int SweepInput::case_index(const std::string& n) const { return index_of(cases, n); }
int SweepInput::scenario_index(const std::string& n) const { return index_of(scenarios, n); }
int SweepInput::pipeline_index(const std::string& n) const { return index_of(pipelines, n); }

std::string SweepInput::input_unit(const std::string& n) const {
  const nlohmann::json& cs = summary.contains("config") ? summary["config"].value("cases", nlohmann::json::array()) : nlohmann::json::array();
  for (const nlohmann::json& c : cs)
    if (c.is_object() && c.value("name", std::string()) == n && c.contains("input_unit") && c["input_unit"].is_string())
      return c["input_unit"].get<std::string>();
  return "N m";
}

std::string SweepInput::input_unit() const {
  std::string all;
  for (const std::string& c : cases)
    if (const std::string u = input_unit(c); all.find(u) == std::string::npos) all += (all.empty() ? "" : " | ") + u;
  return all.empty() ? "N m" : all;
}

bool SweepInput::before(const CellInfo& a, const CellInfo& b) const {
  return std::make_tuple(case_index(a.case_name), a.parameter, a.level, scenario_index(a.scenario),
                         pipeline_index(a.pipeline)) <
         std::make_tuple(case_index(b.case_name), b.parameter, b.level, scenario_index(b.scenario),
                         pipeline_index(b.pipeline));
}

}  // namespace swingup::report
