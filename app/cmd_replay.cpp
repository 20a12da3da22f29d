// swingup replay: a double-pendulum plant file against logs of the real machine
// (docs/realaigym.md, 'The real machine'): open-loop prediction errors over horizons, for
// the plant as given and with its rotor inertia, viscous and Coulomb friction taken out.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "gnuplot.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/io/hardware_log_file.hpp"
#include "swingup/model/chain_config.hpp"

namespace swingup::cli {

namespace {

struct Variant {
  const char* name;
  bool rotor, viscous, coulomb;  ///< kept
};
constexpr Variant kVariants[] = {{"as given", true, true, true},
                                 {"no rotor inertia", false, true, true},
                                 {"no viscous friction", true, false, true},
                                 {"no Coulomb friction", true, true, false},
                                 {"none of them", false, false, false}};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// One figure per horizon: the error along the log from each start, the plant as given
// and without its motor and friction terms.
void plot(const std::string& dir, size_t index, const std::string& log, const std::vector<std::vector<ReplayHorizon>>& by_variant) {
  std::filesystem::create_directories(dir);
  for (size_t h = 0; h < by_variant[0].size(); ++h) {
    std::vector<report::Series> s;
    for (size_t v : {size_t(0), size_t(4)}) {
      report::Series x{kVariants[v].name, {}};
      const ReplayHorizon& r = by_variant[v][h];
      for (size_t k = 0; k < r.t_start.size(); ++k) x.rows.push_back({r.t_start[k], r.angle_error[k]});
      s.push_back(x);
    }
    char title[96];
    std::snprintf(title, sizeof title, "set title 'open loop for %g s from each start'\n", by_variant[0][h].horizon);
    const std::string svg = report::gnuplot_svg(
        std::string(title) + "set xlabel 'start in the log [s]'\nset ylabel 'max |q - measured q| [rad]'\nset logscale y\nset key inside bottom right\n",
        "plot $0 u 1:2 w l lw 1.5 t 'as given', $1 u 1:2 w l lw 1.5 t 'no rotor inertia, no friction'", s, 720, 320);
    char horizon[32];
    std::snprintf(horizon, sizeof horizon, "-h%.3g.svg", by_variant[0][h].horizon);
    // The log's place in the command and its name: their logs are all called trajectory.csv.
    write_file_atomically(dir + "/" + std::to_string(index + 1) + "-" + std::filesystem::path(log).stem().stem().string() + horizon, svg);
  }
}

}  // namespace

Runner register_replay(CLI::App& app) {
  struct Cmd {
    CommonOptions common;
    std::vector<std::string> logs;
    std::string out, plots;
    ReplayOptions replay;
  };
  auto o = std::make_shared<Cmd>();
  CLI::App* sub = app.add_subcommand("replay", "a double-pendulum plant file against logs of the real machine: open-loop prediction errors");
  add_common_options(*sub, o->common);
  sub->add_option("--log", o->logs, "a log (their trajectory.csv, plain or .gz); repeatable")->required();
  sub->add_option("--horizons", o->replay.horizons, "prediction horizons [s]")->check(in_range(1e-3, 10.0))->capture_default_str();
  sub->add_option("--every", o->replay.start_every, "seconds between start points")->check(in_range(1e-3, 100.0))->capture_default_str();
  sub->add_option("--out", o->out, "write the errors' quantiles as JSON");
  sub->add_option("--plots", o->plots, "write one SVG per log and horizon into this folder");
  return [o] {
    const ChainPlantConfig cfg = load_chain_config(o->common.config);
    if (!std::holds_alternative<ChainParams<2>>(cfg.params))
      throw ConfigError(o->common.config, "plant", "is not a double pendulum; allowed: a chain of 2 links");
    const ChainParams<2>& p = std::get<ChainParams<2>>(cfg.params);
    nlohmann::json r = {{"plant", cfg.name}, {"horizons", o->replay.horizons}, {"logs", nlohmann::json::object()}};
    for (size_t n = 0; n < o->logs.size(); ++n) {
      const std::string& path = o->logs[n];
      const HardwareLog log = read_hardware_log(path);
      std::vector<std::vector<ReplayHorizon>> all;
      for (const Variant& v : kVariants) {
        ChainParams<2> q = p;
        if (!v.rotor) q.rotor_inertia.setZero();
        if (!v.viscous) q.viscous.setZero();
        if (!v.coulomb) q.coulomb.setZero();
        all.push_back(replay_log(make_chain_model(q), log, o->replay));
        for (const ReplayHorizon& h : all.back()) {
          char key[32];
          std::snprintf(key, sizeof key, "%g", h.horizon);
          r["logs"][path][v.name][key] = {{"median", quantile(h.angle_error, 0.5)}, {"p90", quantile(h.angle_error, 0.9)},
                                          {"starts", h.angle_error.size()}};
        }
      }
      if (!o->common.quiet) {
        std::printf("%s (%zu samples, %.1f s) on %s: median max |q - q_meas| [rad] at", path.c_str(), log.t.size(), log.t.back() - log.t.front(), cfg.name.c_str());
        for (double h : o->replay.horizons) std::printf(" %g s", h);
        std::printf("\n");
        for (size_t v = 0; v < all.size(); ++v) {
          std::printf("  %-20s", kVariants[v].name);
          for (const ReplayHorizon& h : all[v]) std::printf(" %9.4f", quantile(h.angle_error, 0.5));
          std::printf("\n");
        }
      }
      if (!o->plots.empty()) plot(o->plots, n, path, all);
    }
    if (!o->out.empty()) write_file_atomically(o->out, r.dump(2) + "\n");
    return 0;
  };
}

}  // namespace swingup::cli
