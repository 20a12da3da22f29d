#pragma once
// The stationary LQR's region of attraction at the switch, estimated by simulation:
// start the balance controller at x* + offset on the real (nominal) plant and see if it
// settles. Per state direction: the largest recovered offset (bisection; deterministic).
// In norm: at each L1 radius, random directions (uniform on the L1 sphere, from the
// counter-based generator), the success fraction and its Wilson 95 % interval; the
// largest radius whose lower bound is at least 0.95 is "recovered with 95 % confidence".
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "swingup/io/config.hpp"

namespace swingup::mc {

struct RoaOptions {
  std::vector<double> radii = {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.2};  ///< L1 norms of the offset
  int samples = 100;        ///< directions per radius
  double max_offset = 4.0;  ///< bisection bracket per direction
  int bisections = 12;
  std::uint64_t seed = 1;
  int threads = 1;
};

/// JSON: {"per_direction": [{"state": "q1", "positive": a, "negative": b}, ...],
///        "radii": [{"radius": r, "samples": n, "recovered": k, "ci95": [lo, hi]}, ...],
///        "radius_95": r or null}
nlohmann::json region_of_attraction(const Config& cfg, const RoaOptions& o);

}  // namespace swingup::mc
