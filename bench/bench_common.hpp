#pragma once
// What the benchmark files share: the case-2 config (loaded once) and the paper's
// printed vector (32), defined in bench_main.cpp.
#include "swingup/io/config.hpp"

namespace swingup::bench {
const Config& case2();
/// The paper's printed vector (32): the passive links tumble at 30-40 rad/s, the
/// expensive end of what the optimiser visits.
TrajectoryParams paper_vector_32();
}  // namespace swingup::bench
