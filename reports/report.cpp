#include "report.hpp"

#include <filesystem>
#include <map>
#include <optional>

#include "bench_trend.hpp"
#include "gnuplot.hpp"
#include "nights.hpp"
#include "report_input.hpp"
#include "sections.hpp"
#include "chain_sweep.hpp"
#include "realaigym.hpp"
#include "realaigym_page.hpp"
#include "sweep_config.hpp"
#include "swingup/files/atomic_file.hpp"

namespace swingup::report {

namespace fs = std::filesystem;
using nlohmann::json;

json compare_with_baseline(const json& now, const json& baseline) {
  std::map<std::string, const json*> old;
  for (const json& c : baseline["cells"]) old[c["id"]] = &c;
  json out = json::array();
  for (const json& c : now["cells"]) {
    const auto it = old.find(c["id"]);
    if (it == old.end()) continue;
    const json& b = *it->second;
    const bool moved = num(c["ci95"][0]) > num(b["ci95"][1]) || num(c["ci95"][1]) < num(b["ci95"][0]);
    out.push_back({{"id", c["id"]}, {"before", b["success_rate"]}, {"before_ci", b["ci95"]}, {"now", c["success_rate"]},
                   {"now_ci", c["ci95"]}, {"moved", moved}});
  }
  return out;
}

namespace {
// The benchmarks of the night: inside a nightly folder (DIR named YYYY-MM-DD) the last
// nights up to it; elsewhere the baseline's bench.json, if any, and DIR's.
std::vector<BenchNight> bench_history(const ReportOptions& o) {
  const fs::path dir = fs::absolute(o.sweep_dir).lexically_normal();
  const std::string name = (dir.has_filename() ? dir : dir.parent_path()).filename().string();
  if (is_night_name(name)) return read_bench_nights((dir / "..").lexically_normal().string(), name, o.bench_nights);
  std::vector<BenchNight> nights;
  const fs::path base = fs::path(o.baseline_dir) / "bench.json";
  if (!o.baseline_dir.empty() && fs::exists(base)) nights.push_back(read_bench_night(o.baseline_dir, base.string()));
  nights.push_back(read_bench_night(o.sweep_dir, (fs::path(o.sweep_dir) / "bench.json").string()));
  return nights;
}

// The sweep config named in the summary, for the example runs and the cases' actuator
// limits and sensing: by the absolute path run.json records, else as the summary names
// it (relative to where the sweep ran: a sweep from another machine); the report still
// renders (without them, and says so) when it has moved or changed.
template <class Config>
std::optional<Config> reload_sweep(const SweepInput& in, std::string& why, Config (*load)(const std::string&)) {
  const std::string given = in.summary["config"].value("path", "");
  const std::string recorded = in.run.is_object() ? in.run.value("config_file", "") : "";
  const bool use_recorded = !recorded.empty() && fs::exists(recorded);
  try {
    return load(use_recorded ? recorded : given);
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}
mc::SweepConfig load_app_sweep(const std::string& path) { return mc::load_sweep_config(path); }

// A RealAIGym protocol run as a sweep (docs/realaigym.md, 'As a sweep'): its scores from
// the rows, beside the leaderboard of its config (reloaded), the runs' grids, the cells.
void write_realaigym_report(const ReportOptions& o, const SweepInput& in) {
  std::string why;
  const std::optional<mc::RealAiGymConfig> c = reload_sweep(in, why, &mc::load_realaigym_config);
  std::map<const CellInfo*, int> index;
  for (const CellInfo& k : in.cells) index.emplace(&k, static_cast<int>(index.size()));
  std::vector<mc::RealAiGymOutcome> runs;
  for (size_t i = 0; i < in.trials.size(); ++i) {
    const CellInfo& k = *in.trials[i].cell;
    const bool pulses = k.scenario == "perturbation";  // each of its trials a run of its own
    runs.push_back({k.scenario, pulses ? in.trials[i].trial : index[&k], k.parameter, in.trials[i].success});
  }
  const json& config = in.summary["config"];
  const auto text = [&config](const char* k) { return config.contains(k) && config[k].is_string() ? config[k].get<std::string>() : std::string(); };
  const json result = mc::realaigym_results({{"benchmark", text("name")}, {"plant", text("plant")},
                                             {"controller", text("controller")}, {"seed", in.summary["seed"]},
                                             {"runs", runs.size()}},
                                            runs);
  Html h;
  if (!c) h.body << "<p class='warning'>The config could not be reloaded (" << html_escape(why) << "): no leaderboard beside the scores.</p>\n";
  realaigym_sections(h, result, c ? c->leaderboard : "");
  about_section(h, in);
  h.section("config", "Configuration");
  h.body << "<pre>" << html_escape(config.dump(2)) << "</pre>\n";
  write_file_atomically(o.out, html_page("swingup report: " + text("name"), h));
}
}  // namespace

void write_report(const ReportOptions& o) {
  const SweepInput in = load_sweep_input(o.sweep_dir);
  if (in.summary["config"].value("kind", "") == "realaigym") return write_realaigym_report(o, in);
  json base;
  if (!o.baseline_dir.empty()) base = read_summary(o.baseline_dir + "/summary.json");
  std::string why;
  // A chain sweep reloads as one (its examples); its limits are in the summary's cases.
  std::optional<mc::SweepConfig> sweep;
  std::optional<mc::ChainSweepConfig> chain;
  if (in.chain)
    chain = reload_sweep(in, why, &mc::load_chain_sweep_config);
  else
    sweep = reload_sweep(in, why, &load_app_sweep);
  const bool bench = fs::exists(fs::path(o.sweep_dir) / "bench.json");
  const std::vector<BenchNight> bench_nights = bench ? bench_history(o) : std::vector<BenchNight>{};
  TorqueLimits limits;
  SensingOf sensing;
  if (sweep)
    for (const Config& c : sweep->cases) {
      limits[c.name] = mc::torque_limit_of(*sweep, c);
      sensing[c.name] = c.sensing;
    }
  if (in.chain)
    for (const json& c : in.summary["config"]["cases"]) limits[c.value("name", "")] = num_at(c, "torque_limit");

  Html h;
  glance_section(h, in, o.baseline_dir.empty() ? nullptr : &base, o.baseline_dir, bench_nights, limits);
  about_section(h, in);
  const bool reloaded = sweep || chain;
  if (!reloaded)
    h.body << "<p class='warning'>The sweep config could not be reloaded (" << html_escape(why)
           << (in.chain ? "): the example runs are left out.</p>\n"
                        : "): the example runs and the cases' actuator limits and sensing settings are left out.</p>\n");
  if (!o.baseline_dir.empty()) trend_section(h, in, base, o.baseline_dir);
  success_section(h, in);
  distributions_section(h, in, limits);
  if (!in.chain) roa_section(h, in);  // the APP's balance LQR at t_s
  comparison_section(h, in);
  sensing_section(h, in, sensing);
  if (o.examples && sweep) examples_section(h, in, *sweep);
  if (o.examples && chain) chain_examples_section(h, *chain);
  if (o.examples && !reloaded) {
    h.section("examples", "Example runs (nominal plant)");
    h.body << "<p>Example runs skipped: " << html_escape(why) << "</p>\n";
  }
  if (bench) bench_section(h, bench_nights, o.bench_nights, SlowdownCriterion{});
  cells_section(h, in);
  h.section("config", "Configuration");
  h.body << "<pre>" << html_escape(in.summary["config"].dump(2)) << "</pre>\n";
  write_file_atomically(o.out, html_page("swingup report: " + in.summary["config"]["name"].get<std::string>(), h));
}

}  // namespace swingup::report
