// Options and helpers every subcommand shares (swingup and swingup-collocate).
#include <unistd.h>

#include "commands.hpp"

namespace swingup::cli {

void add_common_options(CLI::App& sub, CommonOptions& o, bool config_required) {
  auto* c = sub.add_option("--config", o.config, "config file (TOML), e.g. configs/case2.toml");
  if (config_required) c->required();
  sub.add_option("--seed", o.seed, "random seed (same seed, same numbers)")->capture_default_str();
  sub.add_option("--threads", o.threads, "OpenMP threads (0: all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  sub.add_flag("--quiet", o.quiet, "no progress or summary on the terminal");
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace swingup::cli
