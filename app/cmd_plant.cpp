// swingup plant: what a plant file describes (docs/plants.md), its LQR at the goal, and
// that LQR's balance from a seeded offset on the full plant.
#include <omp.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swingup/files/atomic_file.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/io/chain_nominal_file.hpp"
#include "swingup/io/dfki_trajectory_file.hpp"
#include "swingup/simulation/chain_balance.hpp"
#include "swingup/simulation/chain_flight.hpp"
#include "statistics.hpp"

namespace swingup::cli {

namespace {

struct PlantCmd {
  CommonOptions common;
  std::string out, nominal, export_dfki;
  ChainBalanceOptions flight;
  ChainLqrWeights weights;
  ChainFlightOptions tvlqr;  ///< with --nominal
  long trials = 200;
};

// The nominal of --nominal flown under its TVLQR: on the nominal plant, then on `trials`
// perturbed plants (docs/plants.md, 'TVLQR').
template <class Plant, int N = Plant::kDof>
nlohmann::json fly_nominal(const PlantCmd& o, const ChainPlantConfig& cfg, const Plant& c) {
  const ChainNominalFile<N> nom = read_chain_nominal_file<N>(o.nominal, cfg.name, cfg.chain_case);
  int joint = 0;
  try {
    joint = single_actuated_joint(c);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(cfg.file, "plant.actuated", e.what());
  }
  ChainFlightOptions fo = o.tvlqr;
  fo.seed = o.common.seed, fo.steps = nom.steps;
  const ChainTvlqr<N> K = design_chain_tvlqr(c, joint, nom.samples, nom.steps, o.weights);
  if (!o.export_dfki.empty()) {
    if constexpr (std::is_same_v<Plant, ChainModel<2>>) {
      if (c.params.zero != AngleZero::Hanging)
        throw ConfigError(cfg.file, "plant.angle_zero", "is \"upright\"; --export-dfki writes their convention, q = 0 hanging: allowed \"hanging\"");
      write_dfki_trajectory(o.export_dfki, nom.samples, K, joint);
    } else {
      throw ConfigError(cfg.file, "plant", "is not a double pendulum; --export-dfki writes DFKI's double-pendulum CSV: allowed a chain of 2 links");
    }
  }
  ChainFlightOptions nominal_plant = fo;
  nominal_plant.spread = 0;
  const ChainFlightResult f0 = fly_chain_nominal(c, joint, cfg.chain_case, nom.samples, K, nominal_plant);
  const int threads = o.common.threads > 0 ? o.common.threads : omp_get_max_threads();
  const std::vector<ChainFlightResult> rs =
      fly_chain_trials<Plant>(c.params, joint, cfg.chain_case, nom.samples, K, fo, o.trials, threads);
  long ok = 0;
  for (const ChainFlightResult& r : rs) ok += r.success ? 1 : 0;
  const auto ci = mc::wilson95(ok, o.trials);
  return {{"nominal", o.nominal},
          {"nominal_plant", {{"success", f0.success}, {"final_angle_error", f0.final_angle_error},
                             {"final_velocity", f0.final_velocity}, {"max_torque", f0.max_torque}}},
          {"spread", fo.spread}, {"balance_seconds", fo.balance}, {"trials", o.trials}, {"successes", ok},
          {"success_rate", static_cast<double>(ok) / o.trials}, {"ci95", {ci.first, ci.second}}};
}

nlohmann::json complex_list(const Eigen::VectorXcd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back({v(i).real(), v(i).imag()});
  return a;
}

template <class Plant, int N = Plant::kDof>
nlohmann::json describe(const ChainPlantConfig& cfg, const Plant& c, const ChainLqr& lqr) {
  Eigen::Matrix<double, 2 * N, 1> start, goal;
  for (int i = 0; i < 2 * N; ++i) start(i) = cfg.chain_case.start[i], goal(i) = cfg.chain_case.target[i];
  nlohmann::json actuated = nlohmann::json::array();
  for (int j = 0; j < N; ++j)
    if (c.select(j) != 0) actuated.push_back(j + 1);
  nlohmann::json K = nlohmann::json::array();
  for (Eigen::Index a = 0; a < lqr.K.rows(); ++a) {
    std::vector<double> row(lqr.K.cols());
    for (Eigen::Index i = 0; i < lqr.K.cols(); ++i) row[i] = lqr.K(a, i);
    K.push_back(row);
  }
  return {{"plant", cfg.name},
          {"kind", Plant::kKind},
          {"links", N},
          {"actuated", actuated},
          {"energy_start", total_energy(c, start.template head<N>(), start.template tail<N>())},
          {"energy_goal", total_energy(c, goal.template head<N>(), goal.template tail<N>())},
          {"lqr", {{"K", K},
                   {"open_loop_eigenvalues", complex_list(lqr.open_loop_eigenvalues)},
                   {"closed_loop_eigenvalues", complex_list(lqr.closed_loop_eigenvalues)},
                   {"riccati_relative_residual", lqr.riccati_relative_residual}}}};
}

int run(const PlantCmd& o) {
  try {
    o.flight.validate();
    o.weights.validate();
    o.tvlqr.validate();
  } catch (const std::invalid_argument& e) {  // name the flag that set the field
    const std::string what = e.what();
    const char* flags[][2] = {{"ChainBalanceOptions.offset", "--offset"}, {"ChainBalanceOptions.duration", "--duration"},
                              {"ChainBalanceOptions.step", "--step"},     {"ChainLqrWeights.angle", "--q-angle"},
                              {"ChainLqrWeights.velocity", "--q-velocity"}, {"ChainLqrWeights.input", "--r"},
                              {"ChainFlightOptions.spread", "--spread"}, {"ChainFlightOptions.balance", "--balance"}};
    std::string flag;
    for (const auto& f : flags)
      if (what.rfind(f[0], 0) == 0) flag = f[1];
    throw ConfigError("command line", flag, what);
  }
  const ChainPlantConfig cfg = load_chain_config(o.common.config);
  ChainBalanceOptions flight = o.flight;
  flight.seed = o.common.seed;
  const AnyPlantModel model = make_any_plant_model(cfg.params);
  nlohmann::json r;
  ChainLqr lqr;
  std::visit(
      [&](const auto& c) {
        constexpr int N = std::decay_t<decltype(c)>::kDof;
        Eigen::Matrix<double, 2 * N, 1> goal;
        for (int i = 0; i < 2 * N; ++i) goal(i) = cfg.chain_case.target[i];
        lqr = design_chain_lqr(c, goal, o.weights);
        r = describe(cfg, c, lqr);
        if (!o.nominal.empty()) r["tvlqr"] = fly_nominal(o, cfg, c);
      },
      model);
  const ChainBalanceResult b = fly_chain_balance(model, cfg.chain_case, lqr, flight);
  r["balance"] = {{"success", b.success},       {"start", b.start},
                  {"final_state", b.final_state}, {"final_angle_error", b.final_angle_error},
                  {"final_velocity", b.final_velocity}, {"max_torque", b.max_torque},
                  {"torque_limit", cfg.chain_case.torque_limit}, {"steps", b.steps},
                  {"step", flight.step},        {"offset", flight.offset}, {"seed", flight.seed}};
  if (!o.common.quiet) {
    std::printf("%s (%s): %d coordinates, actuated %s; E(start) = %.6g J, E(goal) = %.6g J\n", cfg.name.c_str(),
                r["kind"].get<std::string>().c_str(), r["links"].get<int>(),
                r["actuated"].dump().c_str(), r["energy_start"].get<double>(), r["energy_goal"].get<double>());
    std::printf("LQR at the goal: K = %s, Riccati residual %.2g\n", r["lqr"]["K"].dump().c_str(), lqr.riccati_relative_residual);
    std::printf("balance from an offset of up to %g rad, %g s at %g ms: %s (final angle error %.3g rad, |dq| %.3g rad/s, max |tau| %.3g N m)\n",
                flight.offset, flight.duration, 1e3 * flight.step, b.success ? "stabilised" : "FAILED", b.final_angle_error,
                b.final_velocity, b.max_torque);
  }
  if (!o.common.quiet && r.contains("tvlqr")) {
    const nlohmann::json& t = r["tvlqr"];
    std::printf("TVLQR on %s: nominal plant %s; +-%g %% on every mass, length and inertia: %ld of %ld trials stabilised "
                "(%.1f %%, 95 %% interval [%.1f, %.1f] %%)\n",
                o.nominal.c_str(), t["nominal_plant"]["success"].get<bool>() ? "stabilised" : "FAILED",
                100 * t["spread"].get<double>(), t["successes"].get<long>(), o.trials, 100 * t["success_rate"].get<double>(),
                100 * t["ci95"][0].get<double>(), 100 * t["ci95"][1].get<double>());
  }
  if (!o.out.empty()) write_file_atomically(o.out, r.dump(2) + "\n");
  const bool tvlqr_ok = !r.contains("tvlqr") || r["tvlqr"]["nominal_plant"]["success"].get<bool>();
  return b.success && tvlqr_ok ? 0 : 1;
}

}  // namespace

Runner register_plant(CLI::App& app) {
  auto o = std::make_shared<PlantCmd>();
  CLI::App* sub = app.add_subcommand("plant", "a plant file (configs/plants/*.toml): its model, its LQR at the goal, that LQR's balance");
  add_common_options(*sub, o->common);
  sub->add_option("--out", o->out, "write the description and the balance as JSON");
  sub->add_option("--offset", o->flight.offset, "largest initial angle error of each joint [rad]")->capture_default_str();
  sub->add_option("--duration", o->flight.duration, "flight time [s]")->capture_default_str();
  sub->add_option("--step", o->flight.step, "RK4 step, torque held over it [s]")->capture_default_str();
  sub->add_option("--q-angle", o->weights.angle, "LQR weight of each joint angle")->capture_default_str();
  sub->add_option("--q-velocity", o->weights.velocity, "LQR weight of each joint velocity")->capture_default_str();
  sub->add_option("--r", o->weights.input, "LQR weight of each actuated joint's torque")->capture_default_str();
  sub->add_option("--nominal", o->nominal, "also fly this chain nominal (swingup collocate on the plant file) under its TVLQR");
  sub->add_option("--export-dfki", o->export_dfki, "with --nominal: write it and its TVLQR as DFKI's trajectory CSV (docs/realaigym.md, 'Interop')")
      ->needs("--nominal");
  sub->add_option("--trials", o->trials, "perturbed plants the TVLQR flies the nominal on")->check(in_range(1L, 1000000L))->capture_default_str();
  sub->add_option("--spread", o->tvlqr.spread, "relative spread of every mass, length and inertia (uniform)")->capture_default_str();
  sub->add_option("--balance", o->tvlqr.balance, "seconds of the goal's LQR after the nominal's end")->capture_default_str();
  return [o] { return run(*o); };
}

}  // namespace swingup::cli
