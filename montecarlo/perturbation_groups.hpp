#pragma once
// Perturbation groups as one table (docs/architecture.md, 'Sweeps of any plant'): a row is a
// group's name, the spread it reads, how its value is drawn from that spread, whether it is
// drawn once or per link (joint), its bound, whether it needs a digital controller, and how
// the drawn value applies to a trial. The APP's sweep (trial.cpp) and the chains'
// (chain_sweep.cpp) each have a table; the readers, the cells of one-at-a-time sweeps, the
// draws and the manifest all loop over it. A row's position keys its random streams
// (16 g + i for link i of row g): new rows go last.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swingup/enum_names.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/numerics/counter_rng.hpp"

namespace swingup::mc {

enum class Distribution { Uniform, Normal };  ///< +-p % uniform, or normal with sigma p %, truncated at kNormalLimit sigma
inline constexpr double kNormalLimit = 4.0;   ///< normal draws lie within +-4 sigma (redrawn beyond)
inline constexpr Named<Distribution> kDistributionNames[] = {{Distribution::Uniform, "uniform"},
                                                             {Distribution::Normal, "normal"}};

/// How a group's value v is drawn from its spread s (the spread at level 100 % times level / 100).
enum class GroupDraw {
  Relative,   ///< a factor v = 1 + s u, u uniform in [-1, 1] or standard normal (the sweep's distribution)
  Uniform,    ///< v = s u, u uniform in [0, 1] (friction, delay, lag)
  Symmetric,  ///< v = s u, u uniform in [-1, 1] whatever the distribution (initial error)
  Fixed,      ///< v = s (a noise's sigma)
};
enum class GroupScope { Once, PerLink };

template <class Spread, class Trial>
struct PerturbationGroup {
  const char* name;
  double Spread::*spread;
  GroupDraw draw;
  GroupScope scope;
  double max_spread;  ///< the largest spread at level 100 % (relative groups: the level rule of read_spreads bounds them)
  bool digital;       ///< needs a digital controller (noise, delay, lag)
  /// Applies v to link (joint) i (0 for a group drawn once) and records it in the trial's `sampled`.
  void (*apply)(Trial& t, int i, double v);
};

/// Draws every group of `table` that the cell perturbs (`parameter`: "all" or one group's
/// name) at `level` / 100 of its spread and applies it to `trial_draw`; `links` is the
/// number of links (joints) of a per-link group.
template <class Spread, class Trial>
void draw_groups(const std::vector<PerturbationGroup<Spread, Trial>>& table, const Spread& spread, double level,
                 const std::string& parameter, Distribution dist, const CounterRng& rng, int trial, int links,
                 Trial& trial_draw) {
  const double p = level / 100.0;
  for (size_t g = 0; g < table.size(); ++g) {
    const PerturbationGroup<Spread, Trial>& row = table[g];
    const double s = spread.*row.spread * p;
    if (s == 0 || (parameter != "all" && parameter != row.name)) continue;
    const int n = row.scope == GroupScope::PerLink ? links : 1;
    for (int i = 0; i < n; ++i) {
      const std::uint64_t stream = 16 * g + static_cast<std::uint64_t>(i);
      double v = s;
      switch (row.draw) {
        case GroupDraw::Relative:
          v = 1.0 + s * (dist == Distribution::Uniform ? rng.symmetric(trial, stream) : rng.normal_within(trial, stream, kNormalLimit));
          break;
        case GroupDraw::Uniform: v = s * rng.uniform(trial, stream); break;
        case GroupDraw::Symmetric: v = s * rng.symmetric(trial, stream); break;
        case GroupDraw::Fixed: break;
      }
      row.apply(trial_draw, i, v);
    }
  }
}

/// Reads [perturbations]: each group's spread within [0, max_spread]; a relative group
/// must not be able to zero or negate its parameter at the highest level (spread x level /
/// 100 < 1 uniform, < 1/4 normal). Unknown keys are refused (ConfigError naming them).
template <class Spread, class Trial>
void read_spreads(TableReader t, const std::vector<PerturbationGroup<Spread, Trial>>& table, double max_level,
                  Distribution dist, Spread& out) {
  for (const auto& row : table)
    out.*row.spread = t.number_or(row.name, 0.0, Range::closed(0.0, row.draw == GroupDraw::Relative ? 1e300 : row.max_spread));
  t.finish();
  const double worst = max_level / 100.0 * (dist == Distribution::Uniform ? 1.0 : kNormalLimit);
  for (const auto& row : table)
    if (row.draw == GroupDraw::Relative && out.*row.spread * worst >= 1.0)
      t.fail(row.name, "= " + std::to_string(out.*row.spread) + " can make the parameter <= 0 at level " + std::to_string(max_level) +
                           " %; allowed: spread x level / 100 < 1 (uniform), < 1/4 (normal)");
}

/// The names of the groups with a non-zero spread (a one-at-a-time sweep's cells), or {"all"}.
template <class Spread, class Trial>
std::vector<std::string> perturbed_groups(const std::vector<PerturbationGroup<Spread, Trial>>& table, const Spread& s,
                                          bool one_at_a_time) {
  std::vector<std::string> out;
  if (one_at_a_time)
    for (const auto& row : table)
      if (s.*row.spread > 0) out.push_back(row.name);
  if (out.empty()) out.push_back("all");
  return out;
}

/// {group name: spread}, as the manifest records it.
template <class Spread, class Trial>
nlohmann::json spreads_json(const std::vector<PerturbationGroup<Spread, Trial>>& table, const Spread& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& row : table) j[row.name] = s.*row.spread;
  return j;
}

/// Whether any group that needs a digital controller is perturbed.
template <class Spread, class Trial>
bool needs_digital(const std::vector<PerturbationGroup<Spread, Trial>>& table, const Spread& s) {
  for (const auto& row : table)
    if (row.digital && s.*row.spread > 0) return true;
  return false;
}

}  // namespace swingup::mc
