#pragma once
// A control pipeline: a swing-up stage that follows the nominal trajectory, a switch
// rule, and a balance stage at the target (paper section 5: NFTSMC, then the LQR at
// t_s). Designed once per case on the nominal model; trials share it read-only.
#include <string>

#include "swingup/control/registry.hpp"
#include "swingup/sensing/estimator.hpp"
#include "swingup/numerics/integrator.hpp"

namespace swingup {

/// When the balance stage takes over: at t_s (the paper), or on entering Remark 1's
/// region |q_i - q_i*| < region_q, |dq_i| < region_dq.
enum class SwitchRule { Time, State };
inline constexpr Named<SwitchRule> kSwitchRuleNames[] = {{SwitchRule::Time, "time"}, {SwitchRule::State, "state"}};
inline const char* to_string(SwitchRule r) { return name_of(kSwitchRuleNames, r); }

/// Which registered controllers fill the stages (config: [simulation] controller,
/// balance, switch).
struct PipelineSpec {
  std::string swing_up = NftsmcController::name;
  std::string balance = BalanceLqr::name;
  SwitchRule rule = SwitchRule::Time;
};

struct Pipeline {
  PipelineSpec spec;
  AnyController swing_up, balance;
  SwingUpReference reference;  ///< eq. (6) or the nominal file: the q1 that traces and tracking metrics compare with
  Vec6 x_star;                 ///< the balance target (q_target, 0)
  /// eq. (10) on the nominal model at t_s, for the deviation metric (time switch only);
  /// a nominal file's own end state.
  bool has_prediction = false;
  Vec6 predicted_at_switch = Vec6::Constant(NAN);

  /// The sensors and the estimator the stages read ([sensing]; inactive by default:
  /// the true state plus any drawn noise).
  EstimatorDesign estimator{};

  double ts() const { return reference.ts(); }
};

/// Designs both stages on `c.nominal`; `prediction` integrates eq. (10) for the
/// deviation metric. Throws RiccatiError, std::invalid_argument (unknown controller)
/// or std::runtime_error (a TVLQR whose nominal cannot be predicted).
Pipeline design_pipeline(const PipelineSpec& spec, const DesignContext& c, const ControllerSettings& s,
                         const IntegratorOptions& prediction);

}  // namespace swingup
