#include "swingup/simulation/log_replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swingup {

namespace {
// One RK4 step of the plant under torques on both joints (external: the selection of
// actuated joints does not apply to a measured torque).
Eigen::Vector4d step(const ChainModel<2>& c, const Eigen::Vector4d& x, const Eigen::Vector2d& tau, double h) {
  const auto f = [&](const Eigen::Vector4d& y) {
    Eigen::Vector4d d;
    d << y.tail<2>(), forward_dynamics(c, y.head<2>(), y.tail<2>(), Eigen::Vector2d::Zero(), tau);
    return d;
  };
  const Eigen::Vector4d k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
  return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}
}  // namespace

std::vector<ReplayHorizon> replay_log(const ChainModel<2>& plant, const HardwareLog& log, const ReplayOptions& o) {
  if (o.horizons.empty() || !(o.start_every > 0) || !(o.max_step > 0) ||
      std::any_of(o.horizons.begin(), o.horizons.end(), [](double h) { return !(h > 0); }))
    throw std::invalid_argument("ReplayOptions: horizons, start_every and max_step must be positive, at least one horizon");
  std::vector<ReplayHorizon> out;
  for (double h : o.horizons) out.push_back({h, {}, {}});
  const double longest = *std::max_element(o.horizons.begin(), o.horizons.end());
  size_t i = 0, previous = log.t.size();
  for (double start = log.t.front(); start + longest <= log.t.back(); start += o.start_every) {
    while (log.t[i] < start) ++i;
    if (i == previous) continue;  // two start points on one time stamp: once
    previous = i;
    Eigen::Vector4d x = log.x[i];
    size_t done = 0;
    for (size_t j = i; j + 1 < log.t.size() && done < out.size() && x.allFinite(); ++j) {
      const double dt = log.t[j + 1] - log.t[j];
      const int n = std::max(1, static_cast<int>(std::ceil(dt / o.max_step)));
      for (int k = 0; k < n; ++k) x = step(plant, x, log.tau[j], dt / n);
      const double elapsed = log.t[j + 1] - log.t[i];
      for (ReplayHorizon& r : out) {
        if (!r.t_start.empty() && r.t_start.back() == log.t[i]) continue;  // recorded for this start
        if (elapsed < r.horizon) continue;
        const Eigen::Vector2d e = (x.head<2>() - log.x[j + 1].head<2>()).cwiseAbs();
        r.t_start.push_back(log.t[i]);
        r.angle_error.push_back(x.allFinite() ? e.maxCoeff() : INFINITY);
        ++done;
      }
    }
    for (ReplayHorizon& r : out)  // diverged before a horizon: that start's error there is infinite
      if (r.t_start.empty() || r.t_start.back() != log.t[i]) r.t_start.push_back(log.t[i]), r.angle_error.push_back(INFINITY);
  }
  return out;
}

}  // namespace swingup
