#pragma once
// JSON and CSV forms of closed-loop results (simulate, sweep rows).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swingup/io/sensing_config.hpp"  // sensing_json, for the manifest and simulate's output
#include "swingup/simulation/closed_loop.hpp"

namespace swingup {

/// A number, or null when not finite (JSON has no NaN).
nlohmann::json json_number(double v);
nlohmann::json json_array(const double* v, int n);
nlohmann::json metrics_to_json(const ClosedLoopMetrics& m);
std::string trace_csv(const std::vector<TraceRow>& trace);

/// How the trial's plant is integrated, as it ran: {"kind": "fixed", "steps_per_sample",
/// "balance_steps_per_sample"} or {"kind": "reference", "method", "rtol", "atol"} (a
/// continuous controller always runs on the reference).
nlohmann::json plant_integrator_json(const ClosedLoopOptions& o);

}  // namespace swingup
