// swingup sweep: a Monte Carlo robustness sweep (montecarlo/), resumable.
#include <omp.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "sweep_runner.hpp"

namespace swingup::cli {

namespace {
struct SweepOptions {
  CommonOptions common;
  std::string out;
};

int run_sweep_command(const SweepOptions& o) {
  const mc::SweepConfig s = mc::load_sweep_config(o.common.config);  // every error before any trial
  mc::SweepRunOptions ro;
  ro.out_dir = o.out;
  ro.seed = o.common.seed;
  ro.threads = o.common.threads > 0 ? o.common.threads : omp_get_max_threads();
  const bool show = !o.common.quiet && stderr_is_terminal();
  double last = -1;
  if (show)
    ro.progress = [&last](const mc::SweepProgress& p) {
      if (p.seconds - last < 0.2 && p.done < p.total) return;  // at most 5 redraws a second
      last = p.seconds;
      const double rate = p.ran / std::max(p.seconds, 1e-9);
      const double eta = rate > 0 ? (p.total - p.done) / rate : 0;
      const int width = 30, fill = static_cast<int>(width * p.done / std::max(1L, p.total));
      std::fprintf(stderr, "\r[%.*s%*s] cells %ld/%ld  trials %ld/%ld  %.1f trials/s  ETA %.0f s ", fill,
                   "##############################", width - fill, "", p.cells_done, p.cells, p.done, p.total, rate, eta);
    };
  const mc::SweepOutcome r = mc::run_sweep(s, ro);
  if (show) std::fprintf(stderr, "\n");
  if (!o.common.quiet)
    std::printf("%s: %ld trials (%ld run now, %.1f s, %.1f trials/s on %d threads), %ld successes -> %s/summary.json\n",
                s.name.c_str(), r.trials_total, r.trials_run, r.seconds, r.trials_run / std::max(r.seconds, 1e-9),
                ro.threads, r.successes, o.out.c_str());
  return 0;
}
}  // namespace

Runner register_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "Monte Carlo robustness sweep over perturbed plants (resumable)");
  add_common_options(*sub, o->common);
  sub->add_option("--out", o->out, "output directory (trials.jsonl, summary.json; rerun to resume)")->required();
  return [o] { return run_sweep_command(*o); };
}

}  // namespace swingup::cli
