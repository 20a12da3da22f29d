#pragma once
// The chain nominal file `swingup collocate` writes for a plant file (docs/plants.md,
// 'Swing-up'), read back and checked: its kind, its plant's name and links, the sample
// counts, finite numbers, and against the plant file's case: the start, the target and
// the torque limit.
#include <string>

#include "swingup/model/chain_config.hpp"
#include "swingup/trajectory/samples.hpp"

namespace swingup {

template <int N>
struct ChainNominalFile {
  std::string plant;
  double rate_hz = 0;
  int steps = 4;  ///< RK4 steps per sample it was solved with
  Samples<2 * N> samples;
};

/// ConfigError (exit 2) naming the file and the key for anything that does not fit a
/// chain of N links named `plant` flying case `cs`.
template <int N>
ChainNominalFile<N> read_chain_nominal_file(const std::string& path, const std::string& plant, const ChainCase& cs);

}  // namespace swingup
