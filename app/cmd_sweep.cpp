// swingup sweep: a Monte Carlo robustness sweep (montecarlo/), resumable.
#include <omp.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "swingup/files/config_reader.hpp"
#include "sweep_merge.hpp"
#include "chain_sweep.hpp"
#include "realaigym.hpp"
#include "sweep_runner.hpp"
#include "trial.hpp"
#ifdef SWINGUP_HAVE_MPI
#include "mpi_executor.hpp"
#endif

namespace swingup::cli {

namespace {
struct SweepOptions {
  CommonOptions common;
  std::string out, shard;
  bool allow_mixed = false;
  int lanes = kDefaultLanes;
};

// "K/N" with 1 <= K <= N.
void parse_shard(const std::string& text, int& k, int& n) {
  const size_t slash = text.find('/');
  try {
    size_t a = 0, b = 0;
    k = std::stoi(text.substr(0, slash), &a);
    n = std::stoi(text.substr(slash + 1), &b);
    if (slash == std::string::npos || a != slash || b != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (...) {
    throw ConfigError("--shard", "", "= \"" + text + "\" is not K/N; allowed: 1 <= K <= N, e.g. 2/8");
  }
  if (k < 1 || k > n) throw ConfigError("--shard", "", "= \"" + text + "\": allowed 1 <= K <= N");
}

int processes() {
#ifdef SWINGUP_HAVE_MPI
  return mc::mpi_size();
#else
  return 1;
#endif
}

int run_sweep_command(const SweepOptions& o) {
  // Every error before any trial: an APP sweep, a chain sweep ([[case]] plant files), or
  // a RealAIGym protocol ([realaigym]).
  std::unique_ptr<mc::SweepConfig> app;
  std::unique_ptr<mc::ChainSweepConfig> chain;
  std::unique_ptr<mc::RealAiGymConfig> realaigym;
  if (mc::is_realaigym_file(o.common.config))
    realaigym = std::make_unique<mc::RealAiGymConfig>(mc::load_realaigym_config(o.common.config));
  else if (mc::is_chain_sweep_file(o.common.config))
    chain = std::make_unique<mc::ChainSweepConfig>(mc::load_chain_sweep_config(o.common.config));
  else
    app = std::make_unique<mc::SweepConfig>(mc::load_sweep_config(o.common.config));
  mc::SweepPlan plan = realaigym ? mc::sweep_plan(*realaigym) : chain ? mc::sweep_plan(*chain) : mc::sweep_plan(*app);
  plan.lanes = o.lanes;
  mc::SweepRunOptions ro;
  ro.out_dir = o.out;
  ro.seed = o.common.seed;
  ro.allow_mixed_revisions = o.allow_mixed;
  ro.threads = o.common.threads > 0 ? o.common.threads : omp_get_max_threads();
  if (!o.shard.empty()) parse_shard(o.shard, ro.shard, ro.shards);
#ifdef SWINGUP_HAVE_MPI
  if (mc::mpi_size() > 1) {
    if (mc::mpi_rank() != 0) {  // a worker: rank 0 owns the directory and the files
      mc::mpi_worker(plan, ro.seed, ro.threads);
      return 0;
    }
    ro.executor = mc::mpi_master_executor();
  }
#endif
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
  const mc::SweepOutcome r = mc::run_sweep(plan, ro);
  if (show) std::fprintf(stderr, "\n");
  if (!o.common.quiet)
    std::printf("%s: %ld trials (%ld run now, %.1f s, %.1f trials/s on %d threads x %d processes), %ld successes -> "
                "%s\n", plan.name.c_str(), r.trials_total, r.trials_run, r.seconds, r.trials_run / std::max(r.seconds, 1e-9),
                ro.threads, processes(), r.successes, o.out.c_str());
  return 0;
}
}  // namespace

Runner register_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "Monte Carlo robustness sweep over perturbed plants (resumable)");
  add_common_options(*sub, o->common);
  sub->add_option("--out", o->out, "output directory (trials.jsonl.gz, summary.json; rerun to resume)")->required();
  sub->add_option("--shard", o->shard, "run only the K-th of N disjoint, balanced subsets of the trials (K/N); "
                                       "combine the shard directories with `swingup merge`");
  sub->add_flag("--allow-mixed-revisions", o->allow_mixed,
                "resume a directory whose rows come from another code revision (recorded as mixed)");
  sub->add_option("--lanes", o->lanes, "APP trials side by side in the closed loop: 4, or 1 for one at a time (the rows "
                                       "are the same bytes either way; docs/performance.md, 'Trials in lanes')")
      ->check(CLI::IsMember({1, 4}))
      ->capture_default_str();
  return [o] { return run_sweep_command(*o); };
}

Runner register_merge(CLI::App& app) {
  struct MergeOptions {
    std::vector<std::string> dirs;
    std::string out;
    bool quiet = false, allow_mixed = false;
  };
  auto o = std::make_shared<MergeOptions>();
  CLI::App* sub = app.add_subcommand("merge", "merge shard directories into one sweep directory (validated)");
  sub->add_option("dirs", o->dirs, "shard directories (swingup sweep --shard K/N)")->required();
  sub->add_option("--out", o->out, "merged sweep directory (equal to a single-process run's)")->required();
  sub->add_flag("--quiet", o->quiet, "no summary line");
  sub->add_flag("--allow-mixed-revisions", o->allow_mixed, "merge shards run by different code revisions");
  return [o] {
    const mc::SweepOutcome r = mc::merge_sweeps(o->dirs, o->out, o->allow_mixed);
    if (!o->quiet)
      std::printf("merged %zu shards: %ld trials, %ld successes, %.2f s -> %s/summary.json\n", o->dirs.size(),
                  r.trials_total, r.successes, r.seconds, o->out.c_str());
    return 0;
  };
}

}  // namespace swingup::cli
