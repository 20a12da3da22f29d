#pragma once
// The controller interface (docs/controllers.md shows how to add one).
//
// A controller is a value type C with
//   using Params = ...;                      plain struct, read from the config table [C::name]
//   static constexpr const char* name;       config, command-line, sweep and report name
//   static constexpr const char* summary;    one line for --help and the report's legends
//   static constexpr unsigned stages;        which pipeline stages it may fill (Stage bits)
//   static Params read(TableReader& t);      reads and validates its table (ConfigError)
//   static C design(const DesignContext& c, const Params& p);   once, on the nominal model
//   Command command(double t, const Vec6& x, double hold) const;   once per control sample,
//                                            held for `hold` seconds (0: continuous time)
// and one entry in control/registry.hpp. Designs happen once per case (a sweep shares
// them by const reference between threads), never per trial; command() is called once
// per sample and its torque held over the sample (zero-order hold), so no dispatch
// reaches the integrator's right-hand side.
#include "swingup/files/config_reader.hpp"
#include "swingup/model/model.hpp"
#include "swingup/model/problem.hpp"
#include "swingup/trajectory/nominal.hpp"

namespace swingup {

/// Pipeline stages a controller can fill: it swings the arm up along the nominal
/// trajectory until the switch, or balances it at the target after it.
enum Stage : unsigned { kSwingUp = 1u, kBalance = 2u };

/// What a design may use: the model the controllers assume (never the simulated,
/// perturbed plant), the case, and the nominal trajectory it is to follow.
struct DesignContext {
  const PlantParams& nominal;
  const SwingUpProblem& problem;
  const SwingUpReference& reference;  ///< eq. (6) with its correction, or a nominal file
};

/// The full-state nominal a design follows: the nominal file's, or eq. (6) with its
/// eq. (10) prediction on the nominal model, sampled every ~dt.
inline NominalTrajectory nominal_of(const DesignContext& c, const IntegratorOptions& integ, double dt) {
  if (c.reference.sampled) return *c.reference.sampled;
  return make_nominal(coefficients(c.nominal), c.problem, c.reference.eq6.p, integ, dt);
}

/// One sample's output.
struct Command {
  double tau = 0.0;  ///< torque on joint 1 [N m], before saturation
  double s = 0.0;    ///< sliding variable (sliding-mode laws), 0 for the others
};

}  // namespace swingup
