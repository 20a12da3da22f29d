#include "swingup/io/closed_loop_io.hpp"

#include <cmath>
#include <sstream>

namespace swingup {

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json json_array(const double* v, int n) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < n; ++i) a.push_back(json_number(v[i]));
  return a;
}

nlohmann::json metrics_to_json(const ClosedLoopMetrics& m) {
  nlohmann::json j;
  j["success"] = m.success;
  j["failure"] = m.failure;
  j["switch_time"] = m.switch_time >= 0 ? nlohmann::json(m.switch_time) : nlohmann::json(nullptr);
  j["max_torque"] = json_number(m.max_torque);
  j["max_torque_tracking"] = json_number(m.max_torque_tracking);
  j["max_applied_torque"] = json_number(m.max_applied_torque);
  j["saturated_fraction"] = json_number(m.saturated_fraction);
  j["state_error_at_switch"] = json_array(m.state_error_at_switch.data(), 6);
  j["state_error_at_switch_l1"] = json_number(m.state_error_at_switch_l1);
  j["deviation_from_prediction_l1"] = json_number(m.deviation_from_prediction_l1);
  j["final_error_l1"] = json_number(m.final_error_l1);
  j["settle_time"] = json_number(m.settle_time);
  nlohmann::json fl = nlohmann::json::array();
  for (const JointFluctuation& f : m.fluctuation)
    fl.push_back({{"max_peak", json_number(f.max_peak)}, {"min_trough", json_number(f.min_trough)}, {"delta", json_number(f.delta)}});
  j["fluctuation"] = fl;
  j["peak_tracking_error"] = json_number(m.peak_tracking_error);
  j["peak_tracking_error_undisturbed"] = json_number(m.peak_tracking_error_undisturbed);
  j["peak_disturbed_error"] = json_number(m.peak_disturbed_error);
  j["recovery_time"] = json_number(m.recovery_time);
  j["peak_sliding_disturbed"] = json_number(m.peak_sliding_disturbed);
  j["samples"] = m.samples;
  if (std::isfinite(m.residual_q)) {
    j["residual_q"] = json_number(m.residual_q);
    j["residual_dq"] = json_number(m.residual_dq);
  }
  if (m.estimation_error_max.allFinite()) {  // [sensing] on
    j["estimation_error_max"] = json_array(m.estimation_error_max.data(), 6);
    j["estimation_error_rms"] = json_array(m.estimation_error_rms.data(), 6);
  }
  return j;
}

std::string trace_csv(const std::vector<TraceRow>& tr) {
  std::ostringstream os;
  os.precision(10);
  // *_seen: what the controller acted on (the estimate, with [sensing] on).
  os << "t,q1,q2,q3,dq1,dq2,dq3,tau,applied,q1_ref,dq1_ref,phase,s,q1_seen,q2_seen,q3_seen,dq1_seen,dq2_seen,dq3_seen\n";
  for (const TraceRow& r : tr) {
    os << r.t;
    for (int i = 0; i < 6; ++i) os << ',' << r.x(i);
    os << ',' << r.tau << ',' << r.applied << ',' << r.q_ref << ',' << r.dq_ref << ',' << (r.phase ? "balance" : "track") << ',' << r.s;
    for (int i = 0; i < 6; ++i) os << ',' << r.x_seen(i);
    os << '\n';
  }
  return os.str();
}

nlohmann::json plant_integrator_json(const ClosedLoopOptions& o) {
  if (o.rate_hz > 0 && o.plant_integrator == PlantIntegrator::Fixed)
    return {{"kind", "fixed"}, {"method", "rk4"}, {"steps_per_sample", o.steps_per_sample},
            {"balance_steps_per_sample", o.balance_steps_per_sample}};
  return {{"kind", "reference"}, {"method", to_string(o.integrator.method)}, {"rtol", o.integrator.rtol},
          {"atol", o.integrator.atol}};
}

}  // namespace swingup
