#pragma once
// A log of DFKI's real double pendulum (docs/realaigym.md, 'The real machine'): their
// trajectory.csv of an experiment (plain or gzip), columns by name: time, pos_meas1,
// pos_meas2, vel_meas1, vel_meas2, tau_meas1, tau_meas2 (others read past); irregular
// time stamps, increasing.
#include <string>

#include "swingup/simulation/log_replay.hpp"

namespace swingup {

/// ConfigError (exit 2) naming the file and the line for a missing column, a number that
/// is not finite, times that do not increase, over 256 MB or 2,000,000 rows.
HardwareLog read_hardware_log(const std::string& path);

}  // namespace swingup
