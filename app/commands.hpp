#pragma once
// Subcommands of the swingup program. Each registers its options on a CLI11 App and
// returns a callback that the dispatcher runs; errors are exceptions, mapped to exit
// codes by main (ConfigError and usage errors: 2; anything else: 1).
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace swingup::cli {

/// Options every subcommand takes.
struct CommonOptions {
  std::string config;
  unsigned long long seed = 1;
  int threads = 0;  ///< 0: all cores
  bool quiet = false;
};
void add_common_options(CLI::App& sub, CommonOptions& o, bool config_required = true);
/// --seed's check: a decimal integer from 0 to 2^64 - 1 (CLI11 alone wraps -1 and 2^64).
CLI::Validator seed_range();

using Runner = std::function<int()>;
Runner register_evaluate(CLI::App& app);
Runner register_optimize(CLI::App& app);
Runner register_simulate(CLI::App& app);
Runner register_sweep(CLI::App& app);
Runner register_report(CLI::App& app);
Runner register_merge(CLI::App& app);
Runner register_roa(CLI::App& app);
Runner register_plant(CLI::App& app);
Runner register_realaigym(CLI::App& app);
Runner register_replay(CLI::App& app);
Runner register_bench_compare(CLI::App& app);
Runner register_collocate(CLI::App& app);

/// True when stderr is a terminal: progress is shown only then.
bool stderr_is_terminal();

}  // namespace swingup::cli
