// swingup-collocate: the `swingup collocate` subcommand in a process of its own (see
// register_collocate_forward in main.cpp: Ipopt's MUMPS must not share a process with MPI).
#include <iostream>

#include "commands.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/invalid_option.hpp"

int main(int argc, char** argv) {
  CLI::App app{"swingup collocate: torque-limited swing-up by direct collocation"};
  const swingup::cli::Runner run = swingup::cli::register_collocate(app);
  app.require_subcommand(0);
  // Parse as the collocate subcommand itself: its options are the program's.
  CLI::App* sub = app.get_subcommand("collocate");
  try {
    sub->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = sub->exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return run();
  } catch (const swingup::ConfigError& e) {
    std::cerr << "swingup: error: " << e.what() << "\n";
    return 2;
  } catch (const swingup::InvalidOption& e) {  // an options struct's check, reached from a flag
    std::cerr << "swingup: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "swingup: error: " << e.what() << "\n";
    return 1;
  }
}
