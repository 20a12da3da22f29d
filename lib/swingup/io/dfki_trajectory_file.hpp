#pragma once
// A trajectory in DFKI's CSV format (docs/realaigym.md, 'Their TVLQR'): a header whose
// first columns are time,pos1,pos2,vel1,vel2,tau1,tau2 (further columns, their gains, are
// read past), then one row per sample, times evenly spaced and increasing.
#include <string>

#include "swingup/control/chain_tvlqr.hpp"
#include "swingup/control/dfki_tvlqr.hpp"
#include "swingup/trajectory/samples.hpp"

namespace swingup {

/// ConfigError (exit 2) naming the file and the line for anything else: not a regular
/// file, over 64 MB or 1,000,000 rows, a missing column, a number that is not finite,
/// times that do not increase evenly.
DfkiTrajectory read_dfki_trajectory(const std::string& path);

/// A double pendulum's chain nominal with its TVLQR in their full CSV format
/// (time,pos1,pos2,vel1,vel2,tau1,tau2,K11..K14,K21..K24,k1,k2; docs/realaigym.md,
/// 'Interop'), for their TrajectoryController with kK_stabilization, whose law is
/// u = tau + K (x - x_ref): K is swingup's gain negated, the goal's discrete LQR on the last
/// row (their controller holds the last row after the trajectory), k = 0. Written atomically.
void write_dfki_trajectory(const std::string& path, const Samples<4>& nominal, const ChainTvlqr<2>& tvlqr, int joint);

}  // namespace swingup
