#pragma once
// swingup collocate on a plant file (docs/plants.md, 'Swing-up'): the chain's swing-up,
// verified, written as a chain nominal file.
#include <string>

#include "swingup/control/chain_robust_nominal.hpp"

namespace swingup::cli {

struct ChainCollocateRequest {
  std::string config, out, summary;
  double torque_limit = -1, rate_hz = -1;  ///< < 0: the case's limit; 500 Hz
  int steps = 4, free_steps = 1, segment = 10, print_level = 0;
  int coarse = -1;  ///< < 0: ChainCollocationOptions' default
  std::string objective = "effort";
  double smoothness = 0, guess_noise = -1,  ///< guess_noise < 0: ChainCollocationOptions' default
       max_defect = 1e-6, max_seconds = 600, objective_scaling = -1;
  bool fast_free_directions = true, keep_failed = false, quiet = false;
  unsigned long long seed = 0;
  ChainRobustOptions robust = [] {  // members 0: no ensemble (docs/plants.md, 'Robust nominals')
    ChainRobustOptions r;
    r.members = 0;
    return r;
  }();
};

int run_collocate_chain(const ChainCollocateRequest& q);

}  // namespace swingup::cli
