#pragma once
// The stationary LQR's region of attraction at the switch, estimated by simulation:
// start the balance controller at x* + offset on the real (nominal) plant and see if it
// settles. Per state direction: the largest recovered offset (bisection; deterministic).
// In norm: at each L1 radius, random directions (uniform on the L1 sphere, from the
// counter-based generator), the success fraction and its Wilson 95 % interval; the
// largest radius whose lower bound is at least 0.95 is "recovered with 95 % confidence".
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swingup/io/config.hpp"
#include "swingup/simulation/chain_balance.hpp"

namespace swingup::mc {

struct RoaOptions {
  std::vector<double> radii = {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2};  ///< L1 norms of the offset
  int samples = 100;        ///< directions per radius
  double max_offset = 4.0;  ///< bisection bracket per direction
  int bisections = 12;
  std::uint64_t seed = 1;
  int threads = 1;
  /// Throws InvalidOption naming the field, its value and range; region_of_attraction calls it.
  void validate() const;
};

/// JSON: {"per_direction": [{"state": "q1", "positive": a, "negative": b}, ...],
///        "radii": [{"radius": r, "samples": n, "recovered": k, "ci95": [lo, hi]}, ...],
///        "radius_95": r or null}
nlohmann::json region_of_attraction(const Config& cfg, const RoaOptions& o);

/// The same estimate for any state of `names.size()` dimensions: `recovers(offset)` says
/// whether the controller settles from the target plus `offset` (thread-safe). The APP's
/// and the chains' estimates are this one with their own flights.
nlohmann::json region_of_attraction(const std::vector<std::string>& names,
                                    const std::function<bool(const std::vector<double>& offset)>& recovers,
                                    const RoaOptions& o);

/// A chain plant's LQR at its goal (docs/plants.md, 'Region of attraction'), flown by
/// fly_chain_balance_from on the full plant with the case's limit.
nlohmann::json region_of_attraction(const ChainPlantConfig& plant, const ChainLqrWeights& w, const ChainBalanceOptions& b,
                                    const RoaOptions& o);

}  // namespace swingup::mc
