#include "roa.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "statistics.hpp"
#include "swingup/invalid_option.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "swingup/numerics/parallel.hpp"

namespace swingup::mc {

namespace {
// The balance stage alone: it acts from the first sample.
Pipeline balance_only(const Config& cfg) {
  TrajectoryParams tiny = cfg.trajectory;
  tiny.ts = 1e-6;
  PipelineSpec spec = cfg.pipeline;
  spec.swing_up = NftsmcController::name;  // acts for the first microsecond only
  spec.rule = SwitchRule::Time;
  return design_pipeline(cfg, spec, tiny);
}

bool recovers(const Config& cfg, const Pipeline& p, const Vec6& offset) {
  ClosedLoopOptions o = cfg.closed_loop;
  o.disturbances.clear();
  return simulate_closed_loop(cfg.problem.plant, p, p.x_star + offset, o).metrics.success;
}
}  // namespace

void RoaOptions::validate() const {
  const char* S = "RoaOptions";
  require_option(!radii.empty() && radii.size() <= 1000, S, "radii", static_cast<double>(radii.size()), "1 to 1000 radii");
  for (double r : radii) require_option(r > 0 && r < 1e6, S, "radii", r, "each in (0, 1e6)");
  require_option(samples >= 1 && samples <= 1000000, S, "samples", samples, "[1, 1e6]");
  require_option(max_offset > 0 && max_offset < 1e6, S, "max_offset", max_offset, "(0, 1e6)");
  require_option(bisections >= 0 && bisections <= 60, S, "bisections", bisections, "[0, 60]");
  require_option(threads >= 0 && threads <= 1024, S, "threads", threads, "[0, 1024]");
}

nlohmann::json region_of_attraction(const std::vector<std::string>& names,
                                    const std::function<bool(const std::vector<double>& offset)>& recovers,
                                    const RoaOptions& o) {
  o.validate();
  const int n = static_cast<int>(names.size());
  nlohmann::json out;
  std::vector<double> pos(n), neg(n);
  parallel_for(2 * n, o.threads, [&](long k) {
    const int i = static_cast<int>(k / 2);
    const double sign = k % 2 ? -1.0 : 1.0;
    double lo = 0.0, hi = o.max_offset;
    auto along = [&](double a) {
      std::vector<double> e(n, 0.0);
      e[i] = sign * a;
      return recovers(e);
    };
    if (along(hi)) lo = hi;  // recovered at the bracket's end
    else
      for (int b = 0; b < o.bisections; ++b) {
        const double mid = 0.5 * (lo + hi);
        (along(mid) ? lo : hi) = mid;
      }
    (k % 2 ? neg : pos)[i] = lo;
  });
  for (int i = 0; i < n; ++i) out["per_direction"].push_back({{"state", names[i]}, {"positive", pos[i]}, {"negative", neg[i]}});
  const CounterRng rng{o.seed, 0x524F41ULL};  // "ROA"
  out["radii"] = nlohmann::json::array();
  nlohmann::json r95 = nullptr;
  for (size_t ri = 0; ri < o.radii.size(); ++ri) {
    const double r = o.radii[ri];
    std::vector<char> back(static_cast<size_t>(o.samples), 0);
    parallel_for(o.samples, o.threads, [&](long s) {
      // Uniform on the L1 sphere: exponential magnitudes, normalised, random signs.
      std::vector<double> d(n);
      double l1 = 0;
      for (int j = 0; j < n; ++j) {
        const auto w = rng.words(ri * 1000003ULL + s, j);
        d[j] = -std::log(CounterRng::to_unit(w[0])) * (w[1] & 1 ? 1.0 : -1.0);
        l1 += std::abs(d[j]);
      }
      for (double& v : d) v = r * v / l1;
      back[s] = recovers(d);
    });
    const long ok = std::count(back.begin(), back.end(), 1);
    const auto ci = wilson95(ok, o.samples);
    out["radii"].push_back({{"radius", r}, {"samples", o.samples}, {"recovered", ok}, {"ci95", {ci.first, ci.second}}});
    if (ci.first >= 0.95) r95 = r;
  }
  out["radius_95"] = r95;
  return out;
}

nlohmann::json region_of_attraction(const Config& cfg, const RoaOptions& o) {
  const Pipeline p = balance_only(cfg);
  nlohmann::json out = region_of_attraction({"q1", "q2", "q3", "dq1", "dq2", "dq3"}, [&](const std::vector<double>& e) {
    return recovers(cfg, p, Eigen::Map<const Vec6>(e.data()));
  }, o);
  out["norm"] = "L1 of [q - q*, dq]";
  const LqrParams& lqr = cfg.controllers.of<BalanceLqr>();
  out["controller"] = {{"Q", std::vector<double>(lqr.Q_diag.data(), lqr.Q_diag.data() + 6)},
                       {"R", lqr.R},
                       {"rate_hz", cfg.closed_loop.rate_hz}};
  return out;
}

nlohmann::json region_of_attraction(const ChainPlantConfig& plant, const ChainLqrWeights& w, const ChainBalanceOptions& b,
                                    const RoaOptions& o) {
  const AnyPlantModel model = make_any_plant_model(plant.params);
  const int n = dof_of(plant.params);
  ChainLqr lqr;
  std::visit(
      [&](const auto& c) {
        constexpr int N = std::decay_t<decltype(c)>::kDof;
        Eigen::Matrix<double, 2 * N, 1> goal;
        for (int i = 0; i < 2 * N; ++i) goal(i) = plant.chain_case.target[i];
        lqr = design_chain_lqr(c, goal, w);
      },
      model);
  std::vector<std::string> names;
  for (const char* kind : {"q", "dq"})
    for (int i = 0; i < n; ++i) names.push_back(kind + std::to_string(i + 1));
  nlohmann::json out = region_of_attraction(names, [&](const std::vector<double>& e) {
    std::vector<double> start(plant.chain_case.target);
    for (size_t i = 0; i < start.size(); ++i) start[i] += e[i];
    return fly_chain_balance_from(model, plant.chain_case, lqr, b, start).success;
  }, o);
  out["norm"] = "L1 of [q - q*, dq]";
  out["plant"] = plant.name;
  out["controller"] = {{"q_angle", w.angle}, {"q_velocity", w.velocity}, {"r", w.input}, {"step", b.step},
                       {"duration", b.duration}, {"torque_limit", plant.chain_case.torque_limit}};
  return out;
}
}  // namespace swingup::mc
