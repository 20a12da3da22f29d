#pragma once
// A plant file (docs/plants.md, 'Plant files'): a [plant] table of one registered kind
// (plant.kind, "chain" when absent: model/plant_kinds.hpp) and the [case] it is flown in
// (start, target, torque limit). A chain's number of links is the length of plant.mass;
// every other per-link array must match.
#include <string>
#include <variant>
#include <vector>

#include "swingup/model/plant_kinds.hpp"

namespace swingup {

/// Hanging at rest to upright at rest, with a torque limit on each actuated joint.
struct ChainCase {
  std::vector<double> start, target;  ///< [q, dq], 2N each
  double torque_limit = 0;            ///< [N m] on every actuated joint; 0: none
  double T_min = 3.0, T_max = 6.0;    ///< [s]: the window of the swing-up time (collocation)
};

struct ChainPlantConfig {
  std::string file;   ///< as given
  std::string name;   ///< plant.name
  AnyPlantParams params;
  ChainCase chain_case;
};

/// Reads and validates a plant file; a ConfigError (exit 2) names the file, the key and
/// the allowed range, also for a parameter that validate() refuses.
ChainPlantConfig load_chain_config(const std::string& path);

/// True when `path` is a TOML file whose [plant] table has `actuated` and `kind` or
/// `mass` (a plant file, not a case config of the APP, whose [plant] has none of them; a
/// case config with a mistyped `mass` stays a case config and is refused for that key);
/// false also when it cannot be parsed (its reader then reports why).
bool is_chain_plant_file(const std::string& path);
/// ConfigError (exit 2) if `path` is a plant file: for the readers of the APP's case and
/// sweep configs, whose stages (eq. 6, eq. 10, NFTSMC, SMC, the sweeps) fly the APP only.
void refuse_plant_file(const std::string& path, const std::string& command_kind);

}  // namespace swingup
