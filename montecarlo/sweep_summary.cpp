#include "sweep_summary.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include "statistics.hpp"
#include "sweep_files.hpp"


namespace swingup::mc {

namespace {
// metric name -> how to read it from a row's metrics object (null where it is absent:
// rows read back from files are checked for their keys, not for every metric).
using Metrics = std::vector<std::pair<std::string, std::function<nlohmann::json(const nlohmann::json&)>>>;

nlohmann::json field(const nlohmann::json& m, const char* key) {
  return m.is_object() && m.contains(key) ? m.at(key) : nlohmann::json();
}
nlohmann::json delta(const nlohmann::json& m, size_t joint) {
  const nlohmann::json f = field(m, "fluctuation");
  return f.is_array() && f.size() > joint ? field(f.at(joint), "delta") : nlohmann::json();
}

// The largest of the velocities' entries of a per-state array [q, dq] (any plant's).
nlohmann::json worst_velocity(const nlohmann::json& a) {
  if (!a.is_array() || a.empty() || a.size() % 2 != 0) return nlohmann::json();
  double w = -1;
  for (size_t j = a.size() / 2; j < a.size(); ++j)
    if (a.at(j).is_number()) w = std::max(w, a.at(j).get<double>());
  return w >= 0 ? nlohmann::json(w) : nlohmann::json();
}

Metrics summarised_metrics() {
  Metrics out;
  for (const char* k : {"max_torque", "max_torque_tracking", "max_applied_torque", "saturated_fraction",
                        "state_error_at_switch_l1", "final_error_l1", "deviation_from_prediction_l1", "settle_time"})
    out.emplace_back(k, [k](const nlohmann::json& m) { return field(m, k); });
  for (size_t j = 0; j < 3; ++j)
    out.emplace_back("delta_q" + std::to_string(j + 1), [j](const nlohmann::json& m) { return delta(m, j); });
  for (const char* k : {"peak_tracking_error", "peak_disturbed_error", "recovery_time", "residual_q", "residual_dq"})
    out.emplace_back(k, [k](const nlohmann::json& m) { return field(m, k); });
  // [sensing] on: the worst joint's velocity estimation error, RMS and peak over the run.
  for (const char* k : {"estimation_error_rms", "estimation_error_max"})
    out.emplace_back(std::string(k) + "_dq", [k](const nlohmann::json& m) { return worst_velocity(field(m, k)); });
  return out;
}

// A failure message without its time ("... at t = 1.2 s"), so that failures group by kind.
std::string failure_class(const std::string& f) {
  const size_t at = f.find(" at t =");
  return at == std::string::npos ? f : f.substr(0, at);
}

const Metrics& metrics() {
  static const Metrics m = summarised_metrics();
  return m;
}
}  // namespace

CellSummary::CellSummary() : values_(metrics().size()) {}

void CellSummary::add(const nlohmann::json& r) {
  ++n_;
  if (r.at("success").get<bool>()) ++ok_;
  else failures_[failure_class(r.at("failure").get<std::string>())]++;
  const nlohmann::json& m = r.at("metrics");
  if (m.is_null()) return;
  for (size_t k = 0; k < metrics().size(); ++k) {
    const nlohmann::json v = metrics()[k].second(m);
    if (v.is_number()) values_[k].push_back(v.get<double>());
  }
}

nlohmann::json CellSummary::result(const nlohmann::json& c) const {
  const auto ci = wilson95(ok_, n_);
  nlohmann::json cell;
  for (const char* k : {"id", "pipeline", "case", "parameter", "level", "scenario"}) cell[k] = c.at(k);
  cell["trials"] = n_;
  cell["successes"] = ok_;
  cell["success_rate"] = n_ ? static_cast<double>(ok_) / n_ : 0.0;
  cell["ci95"] = {ci.first, ci.second};
  nlohmann::json jm;
  for (size_t k = 0; k < metrics().size(); ++k) {
    auto pc = [&](double q) {
      const double v = percentile(values_[k], q);
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    jm[metrics()[k].first] = {{"p5", pc(5)}, {"p50", pc(50)}, {"p95", pc(95)}, {"n", values_[k].size()}};
  }
  cell["metrics"] = jm;
  cell["failures"] = failures_;
  return cell;
}

nlohmann::json summary_head(const nlohmann::json& manifest) {
  nlohmann::json out;
  out["seed"] = manifest.at("seed");
  out["config"] = manifest.at("config");
  if (manifest.contains("run_id")) out["run_id"] = manifest.at("run_id");
  out["git_revision"] = code_revision();
  out["interval"] = "Wilson score, 95 %";
  return out;
}

nlohmann::json summarise(const nlohmann::json& manifest, const std::vector<nlohmann::json>& rows) {
  std::map<std::string, CellSummary> by_cell;
  for (const auto& r : rows) by_cell[r.at("cell").get<std::string>()].add(r);
  nlohmann::json out = summary_head(manifest);
  nlohmann::json jc = nlohmann::json::array();
  for (const nlohmann::json& c : manifest.at("cells")) jc.push_back(by_cell[c.at("id").get<std::string>()].result(c));
  out["cells"] = jc;
  return out;
}

}  // namespace swingup::mc
