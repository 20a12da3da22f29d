#pragma once
// A trajectory in DFKI's CSV format (docs/realaigym.md, 'Their TVLQR'): a header whose
// first columns are time,pos1,pos2,vel1,vel2,tau1,tau2 (further columns, their gains, are
// read past), then one row per sample, times evenly spaced and increasing.
#include <string>

#include "swingup/control/dfki_tvlqr.hpp"

namespace swingup {

/// ConfigError (exit 2) naming the file and the line for anything else: not a regular
/// file, over 64 MB or 1,000,000 rows, a missing column, a number that is not finite,
/// times that do not increase evenly.
DfkiTrajectory read_dfki_trajectory(const std::string& path);

}  // namespace swingup
