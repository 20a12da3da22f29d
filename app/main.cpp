// swingup: reproduce, stress and time the APP swing-up pipeline.
#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <vector>

#include <unistd.h>

#include "commands.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/numerics/riccati.hpp"
#ifdef SWINGUP_HAVE_MPI
#include "mpi_executor.hpp"
#endif

namespace swingup::cli {

// `swingup collocate` runs in a program of its own, swingup-collocate beside this one:
// Ipopt's sequential MUMPS exports stub MPI_Init, MPI_Comm_rank, ... that would take
// the place of OpenMPI's in a process that also runs MPI sweeps.
Runner register_collocate_forward(CLI::App& app, int argc, char** argv) {
  CLI::App* sub = app.add_subcommand("collocate", "torque-limited swing-up by direct multiple shooting (RK4, "
                                                  "Ipopt), written as a nominal file (swingup collocate --help)");
  sub->prefix_command();
  sub->set_help_flag();
  return [argc, argv]() -> int {
    char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    std::string dir = n > 0 ? std::string(self, static_cast<size_t>(n)) : std::string(argv[0]);
    dir = dir.substr(0, dir.find_last_of('/') + 1);
    const std::string helper = dir + "swingup-collocate";
    std::vector<char*> args{const_cast<char*>(helper.c_str())};
    for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
    args.push_back(nullptr);
    ::execv(helper.c_str(), args.data());
    throw std::runtime_error("cannot run " + helper + ": " + std::strerror(errno));
  };
}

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
      {"roa", register_roa(app)},           {"collocate", register_collocate_forward(app, argc, argv)},
      {"bench-compare", register_bench_compare(app)}, {"plant", register_plant(app)}, {"realaigym", register_realaigym(app)}, {"replay", register_replay(app)},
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
  } catch (const swingup::InvalidOption& e) {  // an options struct's check, reached from a flag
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
