// swingup realaigym: DFKI's RealAIGym robustness protocol on a double pendulum
// (docs/realaigym.md): every category's runs, their scores and the overall one.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "realaigym.hpp"
#include "realaigym_page.hpp"
#include "swingup/files/atomic_file.hpp"

namespace swingup::cli {

Runner register_realaigym(CLI::App& app) {
  struct Cmd {
    CommonOptions common;
    std::string out, report;
  };
  auto o = std::make_shared<Cmd>();
  CLI::App* sub = app.add_subcommand("realaigym", "RealAIGym's robustness protocol (configs/realaigym/*.toml): six category scores and the overall one");
  add_common_options(*sub, o->common);
  sub->add_option("--out", o->out, "write the scores and every run's success as JSON");
  sub->add_option("--report", o->report, "write an HTML page: the scores beside the config's leaderboard, every run's success");
  return [o] {
    const mc::RealAiGymConfig c = mc::load_realaigym_config(o->common.config);
    const int threads = o->common.threads > 0 ? o->common.threads : omp_get_max_threads();
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::json r = mc::run_realaigym(c, o->common.seed, threads);
    r["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r["threads"] = threads;
    if (!o->common.quiet) {
      std::printf("%s on %s: %d runs in %.2f s on %d threads\n", c.name.c_str(), c.plant.name.c_str(), r["runs"].get<int>(),
                  r["seconds"].get<double>(), threads);
      for (const auto& [k, v] : r["scores"].items()) std::printf("  %-15s %.3f\n", k.c_str(), v.get<double>());
    }
    if (!o->out.empty()) write_file_atomically(o->out, r.dump(2) + "\n");
    if (!o->report.empty()) write_file_atomically(o->report, report::realaigym_page(r, c.leaderboard));
    return 0;
  };
}

}  // namespace swingup::cli
