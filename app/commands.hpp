#pragma once
// Subcommands of the swingup program. Each registers its options on a CLI11 App and
// returns a callback that the dispatcher runs; errors are exceptions, mapped to exit
// codes by main (ConfigError and usage errors: 2; anything else: 1).
#include <functional>
#include <string>
#include <type_traits>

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

/// Every numeric flag's range check, as the config keys': a value outside [lo, hi], NaN and
/// the infinities are refused with the flag's name (CLI11's own Range and PositiveNumber let
/// NaN through). The help shows "FLOAT in [lo - hi]" or "INT in [lo - hi]", as CLI11's.
CLI::Validator in_range_of(double lo, double hi, bool integer, bool lo_open = false);
template <class T>
CLI::Validator in_range(T lo, T hi) {
  return in_range_of(static_cast<double>(lo), static_cast<double>(hi), std::is_integral_v<T>);
}
/// (0, 1e300] and [0, 1e300]: CLI11's PositiveNumber and NonNegativeNumber without NaN.
inline CLI::Validator positive() { return in_range_of(0.0, 1e300, false, true); }
inline CLI::Validator non_negative() { return in_range_of(0.0, 1e300, false).description("NONNEGATIVE"); }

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
