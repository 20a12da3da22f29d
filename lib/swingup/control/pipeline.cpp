#include "swingup/control/pipeline.hpp"

#include "swingup/trajectory/passive_prediction.hpp"

namespace swingup {

Pipeline design_pipeline(const PipelineSpec& spec, const DesignContext& c, const ControllerSettings& s,
                         const IntegratorOptions& prediction) {
  Pipeline p{spec,
             design_controller(spec.swing_up, kSwingUp, c, s),
             design_controller(spec.balance, kBalance, c, s),
             c.reference,
             c.problem.target()};
  if (spec.rule == SwitchRule::Time && c.reference.sampled) {
    p.has_prediction = true;
    p.predicted_at_switch = c.reference.sampled->x.back();
  } else if (spec.rule == SwitchRule::Time) {
    // How far a trial ends at t_s from what eq. (10) predicts for the nominal model:
    // the open-loop amplification that the paper's pipeline leaves to the passive links.
    SwingUpProblem nominal_problem = c.problem;
    nominal_problem.plant = c.nominal;
    PassivePredictor pred(nominal_problem, prediction);
    const Prediction x = pred.predict(c.reference.eq6.p);
    p.has_prediction = x.ok();
    if (x.ok()) p.predicted_at_switch = x.x;
  }
  return p;
}

}  // namespace swingup
