// swingup: reproduce, stress and time the APP swing-up pipeline.
#include <iostream>
#include <vector>

#include <unistd.h>

#include "commands.hpp"
#include "swingup/io/config_reader.hpp"
#include "swingup/control/lqr.hpp"
#ifdef SWINGUP_HAVE_MPI
#include "mpi_executor.hpp"
#endif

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

namespace {
int dispatch(int argc, char** argv) {
  using namespace swingup::cli;
  CLI::App app{"swingup: swing-up and balance of the APP manipulator (trajectory optimisation, "
               "NFTSMC/SMC tracking, LQR balance), reproduced and stressed"};
  app.require_subcommand(1);
  const std::vector<std::pair<std::string, Runner>> runners = {
      {"evaluate", register_evaluate(app)}, {"optimize", register_optimize(app)}, {"simulate", register_simulate(app)},
      {"sweep", register_sweep(app)},       {"merge", register_merge(app)},       {"report", register_report(app)},
      {"roa", register_roa(app)},           {"collocate", register_collocate(app)},
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const auto& [name, run] : runners)
      if (app.got_subcommand(name)) return run();
  } catch (const swingup::ConfigError& e) {
    std::cerr << "swingup: error: " << e.what() << "\n";
    return 2;
  } catch (const swingup::RiccatiError& e) {
    std::cerr << "swingup: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "swingup: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
#ifdef SWINGUP_HAVE_MPI
  if (swingup::mc::launched_by_mpi()) swingup::mc::mpi_start(&argc, &argv);
  const int code = dispatch(argc, argv);
  // A failing rank must not leave the others waiting for messages that never come.
  if (code != 0 && swingup::mc::mpi_size() > 1) swingup::mc::mpi_abort(code);
  swingup::mc::mpi_stop();
  return code;
#else
  return dispatch(argc, argv);
#endif
}
