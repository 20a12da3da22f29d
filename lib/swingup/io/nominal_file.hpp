#pragma once
// The nominal file: a swing-up trajectory as data (docs/collocation.md, 'The nominal
// file'). Written by `swingup collocate`; read by every subcommand through a case
// config's `[trajectory] nominal`. JSON:
//   kind "swingup nominal", version 1, case, scheme, interpolation, torque_limit,
//   objective, solver {...}, check {...}, ts, samples, sample_period,
//   x: samples + 1 states [q1, q2, q3, dq1, dq2, dq3], tau: samples torques,
//   tau[k] held on [k h, (k + 1) h).
#include <string>

#include <nlohmann/json.hpp>

#include "swingup/model/model.hpp"
#include "swingup/optimisation/collocation_types.hpp"

namespace swingup {

struct NominalFile {
  std::string path;
  collocation::Samples<6> samples;
  nlohmann::json meta;  ///< every field but x and tau, as written
};

/// Reads and validates a nominal file; throws ConfigError naming the file and the
/// field (a missing file, a JSON syntax error, a missing or non-finite value, sizes
/// that disagree, a sample period that does not divide t_s).
NominalFile read_nominal_file(const std::string& path);

/// What a nominal must be to fly a case, checked wherever one is read or written (a case
/// config's [trajectory] nominal, `collocate --from`, and before `collocate` writes one):
/// it starts at the case's initial state, ends at its target at rest, its t_s lies in the
/// case's window, and every torque is within the nominal's own recorded torque_limit and
/// the case's `limit` (0: none), to 1e-9. ConfigError naming `file` and the field.
struct NominalCase {
  Vec6 x0, target;
  double ts_min = 0, ts_max = 0, limit = 0;
};
void check_nominal_fits(const collocation::Samples<6>& s, const nlohmann::json& meta, const NominalCase& c, const std::string& file);

/// `meta` plus the samples as the format above.
nlohmann::json nominal_json(const nlohmann::json& meta, const collocation::Samples<6>& s);

}  // namespace swingup
