// swingup roa: the stationary LQR's region of attraction at the case's target.
#include <omp.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "roa.hpp"
#include "swingup/model/chain_config.hpp"
#include "swingup/files/atomic_file.hpp"

namespace swingup::cli {

Runner register_roa(CLI::App& app) {
  struct RoaCmd {
    CommonOptions common;
    std::string out;
    int samples = 100;
  };
  auto o = std::make_shared<RoaCmd>();
  CLI::App* sub = app.add_subcommand("roa", "region of attraction of the balancing LQR (per direction and in norm)");
  add_common_options(*sub, o->common);
  sub->add_option("--samples", o->samples, "random directions per radius")->check(in_range(10, 1000000))->capture_default_str();
  sub->add_option("--out", o->out, "write the estimate as JSON");
  return [o] {
    mc::RoaOptions ro;
    ro.samples = o->samples;
    ro.seed = o->common.seed;
    ro.threads = o->common.threads > 0 ? o->common.threads : omp_get_max_threads();
    // A plant file (docs/plants.md): its LQR at the goal, on the full plant; else a case config.
    nlohmann::json r;
    std::string what;
    if (is_chain_plant_file(o->common.config)) {
      const ChainPlantConfig plant = load_chain_config(o->common.config);
      r = mc::region_of_attraction(plant, ChainLqrWeights{}, ChainBalanceOptions{}, ro);
      what = plant.name + "'s goal (its LQR, the torque held over 2 ms steps)";
    } else {
      const Config cfg = load_config(o->common.config);
      r = mc::region_of_attraction(cfg, ro);
      char rate[32];
      std::snprintf(rate, sizeof rate, "%g", cfg.closed_loop.rate_hz);
      what = cfg.name + "'s target (LQR controller at " + rate + " Hz)";
    }
    if (!o->common.quiet) {
      std::printf("LQR region of attraction at %s:\n", what.c_str());
      for (const auto& d : r["per_direction"])
        std::printf("  %-4s recovered up to +%.3f / -%.3f\n", d["state"].get<std::string>().c_str(),
                    d["positive"].get<double>(), d["negative"].get<double>());
      for (const auto& x : r["radii"])
        std::printf("  |offset|_1 = %-5g %3ld/%ld recovered, 95 %% interval [%.2f, %.2f]\n", x["radius"].get<double>(),
                    x["recovered"].get<long>(), x["samples"].get<long>(), x["ci95"][0].get<double>(), x["ci95"][1].get<double>());
      std::printf("  recovered with 95 %% confidence up to |offset|_1 = %s\n",
                  r["radius_95"].is_null() ? "none of the radii" : std::to_string(r["radius_95"].get<double>()).c_str());
    }
    if (!o->out.empty()) write_file_atomically(o->out, r.dump(2) + "\n");
    return 0;
  };
}

}  // namespace swingup::cli
