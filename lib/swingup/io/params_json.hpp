#pragma once
// The "params" object shared by evaluate, optimize and simulate:
//   {"ts": x, "A1": x, "A2": x, "t1": x, "t2": x, "s1": x, "s2": x, "k": x}
// (A3, t3, s3, ... when the trajectory has more Gaussian terms).
#include <string>

#include <nlohmann/json.hpp>

#include "swingup/files/config_reader.hpp"
#include "swingup/trajectory/trajectory.hpp"

namespace swingup {

/// Allowed range of packed entry i ("ts", "A1", ..., "k"): the config's [trajectory]
/// table and a params file share it.
Range trajectory_param_range(int i, int n_gauss);
/// Allowed range of each terminal-correction coefficient.
inline Range correction_range() { return Range::closed(-1e3, 1e3); }

nlohmann::json params_to_json(const TrajectoryParams& p);
/// Validates like the config's [trajectory] table; throws ConfigError naming
/// `file` and the key "params.<name>".
TrajectoryParams params_from_json(const nlohmann::json& j, const std::string& file);
/// Reads a JSON file that holds a "params" object (an optimize or evaluate output).
TrajectoryParams load_params_file(const std::string& path);

}  // namespace swingup
