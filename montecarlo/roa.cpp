#include "roa.hpp"

#include <algorithm>
#include <cmath>

#include "statistics.hpp"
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

nlohmann::json region_of_attraction(const Config& cfg, const RoaOptions& o) {
  static const char* names[] = {"q1", "q2", "q3", "dq1", "dq2", "dq3"};
  nlohmann::json out;
  std::vector<double> pos(6), neg(6);
  const Pipeline p = balance_only(cfg);
  parallel_for(12, o.threads, [&](long k) {
    const int i = k / 2;
    const double sign = k % 2 ? -1.0 : 1.0;
    double lo = 0.0, hi = o.max_offset;
    Vec6 e = Vec6::Zero();
    e(i) = sign;
    if (recovers(cfg, p, hi * e)) lo = hi;  // recovered at the bracket's end
    else
      for (int b = 0; b < o.bisections; ++b) {
        const double mid = 0.5 * (lo + hi);
        (recovers(cfg, p, mid * e) ? lo : hi) = mid;
      }
    (k % 2 ? neg : pos)[i] = lo;
  });
  for (int i = 0; i < 6; ++i) out["per_direction"].push_back({{"state", names[i]}, {"positive", pos[i]}, {"negative", neg[i]}});
  const CounterRng rng{o.seed, 0x524F41ULL};  // "ROA"
  out["radii"] = nlohmann::json::array();
  nlohmann::json r95 = nullptr;
  for (size_t ri = 0; ri < o.radii.size(); ++ri) {
    const double r = o.radii[ri];
    std::vector<char> back(static_cast<size_t>(o.samples), 0);
    parallel_for(o.samples, o.threads, [&](long s) {
      // Uniform on the L1 sphere: exponential magnitudes, normalised, random signs.
      Vec6 d;
      for (int j = 0; j < 6; ++j) {
        const auto w = rng.words(ri * 1000003ULL + s, j);
        d(j) = -std::log(CounterRng::to_unit(w[0])) * (w[1] & 1 ? 1.0 : -1.0);
      }
      back[s] = recovers(cfg, p, r * d / d.cwiseAbs().sum());
    });
    const long ok = std::count(back.begin(), back.end(), 1);
    const auto ci = wilson95(ok, o.samples);
    out["radii"].push_back({{"radius", r}, {"samples", o.samples}, {"recovered", ok}, {"ci95", {ci.first, ci.second}}});
    if (ci.first >= 0.95) r95 = r;
  }
  out["radius_95"] = r95;
  out["norm"] = "L1 of [q - q*, dq]";
  const LqrParams& lqr = cfg.controllers.of<BalanceLqr>();
  out["controller"] = {{"Q", std::vector<double>(lqr.Q_diag.data(), lqr.Q_diag.data() + 6)},
                       {"R", lqr.R},
                       {"rate_hz", cfg.closed_loop.rate_hz}};
  return out;
}

}  // namespace swingup::mc
