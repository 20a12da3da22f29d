#pragma once
// Open-loop feedforward (beyond the paper): the inverse-dynamics torque that makes the
// nominal model follow the nominal trajectory (eq. 6 on q1, eq. 10 on the passive
// links), with no feedback at all. The baseline that shows what each feedback law adds:
// on the nominal plant it arrives as the prediction does, and every model error or
// disturbance goes uncorrected.
#include "swingup/control/controller.hpp"
#include "swingup/control/tvlqr.hpp"
#include "swingup/files/config_reader.hpp"
#include "swingup/invalid_option.hpp"

namespace swingup {

struct FeedforwardParams {
  double grid_step = 1e-3;  ///< [s] nominal samples (cubic Hermite states, linear torque)
  IntegratorOptions integrator{1e-8, 1e-8, ErkMethod::DormandPrince45, 2000000};
  /// Throws InvalidOption naming the field, its value and range (the table's keys).
  void validate() const {
    require_option(grid_step >= 1e-5 && grid_step <= 0.1, "FeedforwardParams", "grid_step", grid_step, "[1e-5, 0.1] s");
    integrator.validate();
  }
};

struct Feedforward {
  using Data = NoData;
  using Params = FeedforwardParams;
  static constexpr const char* name = "feedforward";
  static constexpr const char* summary = "open-loop nominal torque, no feedback (beyond the paper: the baseline)";
  static constexpr unsigned stages = kSwingUp;

  NominalTrajectory nominal;

  static Params read(TableReader& t) {
    Params p;
    p.grid_step = t.number_or("grid_step", p.grid_step, Range{1e-5, 0.1});
    return p;
  }
  static Feedforward design(const DesignContext& c, const Params& p) {
    return {nominal_of(c, p.integrator, p.grid_step)};
  }
  /// The nominal torque's mean over the held sample (see Tvlqr::command).
  Command command(double t, const Vec6&, double hold) const { return {nominal.mean_torque(t, t + hold), 0.0}; }
};

}  // namespace swingup
