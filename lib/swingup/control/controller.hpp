#pragma once
// The controller interface (docs/controllers.md shows how to add one).
//
// A controller is a const design C (Pinocchio's model/data split: the design is shared,
// what a run changes lives in its Data) with
//   using Params = ...;                      plain struct, read from the config table [C::name]
//   using Data = ...;                        its per-run state; NoData for a law without any
//   static constexpr const char* name;       config, command-line, sweep and report name
//   static constexpr const char* summary;    one line for --help and the report's legends
//   static constexpr unsigned stages;        which pipeline stages it may fill (Stage bits)
//   static Params read(TableReader& t);      reads and validates its table (ConfigError)
//   static C design(const DesignContext& c, const Params& p);   once, on the nominal model
// and, once per control sample, its torque held for `hold` seconds (0: continuous time):
//   Command command(double t, const Vec6& x, double hold) const;            (Data = NoData)
//   Command command(Data& d, double t, const Vec6& x, double hold) const;   (with a Data;
//     plus `Data data() const`, a fresh one, which each run creates at its start)
// and one entry in control/registry.hpp. Designs happen once per case (a sweep shares
// them by const reference between threads), never per trial; a Data is one run's, never
// shared. command() is called once per sample and its torque held over the sample
// (zero-order hold), so no dispatch reaches the integrator's right-hand side; a law with
// a Data needs those samples (a digital controller, rate_hz > 0).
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

/// The per-run data of a controller that keeps none.
struct NoData {};

/// One sample's output.
struct Command {
  double tau = 0.0;  ///< torque on joint 1 [N m], before saturation
  double s = 0.0;    ///< sliding variable (sliding-mode laws), 0 for the others
};

}  // namespace swingup
