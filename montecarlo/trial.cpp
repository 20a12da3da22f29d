#include "trial.hpp"

#include <cmath>
#include <functional>

#include "swingup/io/closed_loop_io.hpp"

namespace swingup::mc {

std::uint64_t cell_key(const std::string& id) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : id) h = (h ^ c) * 1099511628211ULL;
  return h;
}

namespace {
// One trial's draws: stream (trial, 16 g + i) is group g's i-th draw, so the order of
// the groups never changes with the grid; steps use streams from 1000.
struct Drawer {
  const SweepConfig& s;
  const CounterRng rng;
  const int trial;
  TrialDraw& d;

  std::uint64_t stream(size_t g, int i) const { return static_cast<std::uint64_t>(16 * g + i); }
  double rel(size_t g, int i) const {
    return s.distribution == Distribution::Uniform ? rng.symmetric(trial, stream(g, i)) : rng.normal_within(trial, stream(g, i), kNormalLimit);
  }
  void per_joint(const std::string& n, Vec3& v, const std::function<double(int)>& value) {
    for (int i = 0; i < 3; ++i) {
      v(i) = value(i);
      d.sampled[n + std::to_string(i + 1)] = v(i);
    }
  }
  // Group g (parameter_names()[g]) at its spread for this cell's level.
  void group(size_t g, const std::string& n, double spread, double rate_hz) {
    if (n == "mass" || n == "inertia" || n == "com" || n == "length") {  // relative, per link
      Vec3& v = n == "mass" ? d.plant.m : n == "inertia" ? d.plant.J : n == "com" ? d.plant.l : d.plant.L;
      const Vec3 nominal = v;
      per_joint(n, v, [&](int i) { return nominal(i) * (1.0 + spread * rel(g, i)); });
    } else if (n == "gravity") {
      d.plant.g *= 1.0 + spread * rel(g, 0);
      d.sampled["g"] = d.plant.g;
    } else if (n == "viscous" || n == "coulomb") {  // absolute, in [0, spread]
      per_joint(n, n == "viscous" ? d.imperfections.viscous : d.imperfections.coulomb,
                [&](int i) { return spread * rng.uniform(trial, stream(g, i)); });
    } else if (n == "q_noise" || n == "dq_noise" || n == "torque_noise") {  // a sigma
      double& sigma = n == "q_noise" ? d.imperfections.q_noise
                      : n == "dq_noise" ? d.imperfections.dq_noise : d.imperfections.torque_noise;
      d.sampled[n] = sigma = spread;
    } else if (n == "delay") {  // whole control periods
      d.imperfections.delay_samples = static_cast<int>(std::lround(spread * rng.uniform(trial, stream(g, 0)) * rate_hz));
      d.sampled["delay"] = d.imperfections.delay_samples / rate_hz;
    } else if (n == "lag") {
      d.sampled[n] = d.imperfections.lag = spread * rng.uniform(trial, stream(g, 0));
    } else if (n == "torque_limit") {  // relative, like a mass; 0 (none) stays none
      d.sampled[n] = d.torque_limit *= 1.0 + spread * rel(g, 0);
    } else if (n == "initial_error") {
      for (int i = 0; i < 3; ++i) {
        d.x0(i) += spread * rng.symmetric(trial, stream(g, i));
        d.sampled["q0_" + std::to_string(i + 1)] = d.x0(i);
      }
    }
  }
  void steps(const Scenario& sc) {
    for (size_t k = 0; k < sc.steps.size(); ++k) {
      const DisturbanceDraw& dd = sc.steps[k];
      auto u = [&](int i) { return rng.uniform(trial, 1000 + 8 * k + i); };
      StepDisturbance st;
      st.joint = dd.joint;
      st.amplitude = dd.amplitude_lo + u(0) * (dd.amplitude_hi - dd.amplitude_lo);
      st.t_on = dd.onset_lo + u(1) * (dd.onset_hi - dd.onset_lo);
      st.t_off = st.t_on + dd.duration_lo + u(2) * (dd.duration_hi - dd.duration_lo);
      d.disturbances.push_back(st);
      const std::string key = "step" + std::to_string(k + 1) + "_";
      d.sampled[key + "joint"] = st.joint + 1;
      d.sampled[key + "amplitude"] = st.amplitude;
      d.sampled[key + "onset"] = st.t_on;
      d.sampled[key + "duration"] = st.t_off - st.t_on;
    }
  }
};
}  // namespace

TrialDraw draw_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed) {
  const Config& cfg = s.cases[cell.case_index];
  const double p = s.levels[cell.level_index] / 100.0;
  TrialDraw d;
  d.plant = cfg.problem.plant;
  d.x0 = cfg.problem.x0;
  d.torque_limit = torque_limit_of(s, cfg);
  Drawer draw{s, CounterRng{seed, cell_key(cell.id)}, trial, d};
  const double rate = cfg.closed_loop.rate_hz;  // with the sweep's override applied
  const auto& names = parameter_names();
  for (size_t g = 0; g < names.size(); ++g) {
    const double spread = spread_of(s.spread, names[g]) * p;
    if ((cell.parameter == "all" || cell.parameter == names[g]) && spread != 0) draw.group(g, names[g], spread, rate);
  }
  // Measurement and torque noise: a key per trial, counters = sample index.
  d.imperfections.noise = CounterRng{seed ^ 0xA5A5A5A5A5A5A5A5ULL, cell_key(cell.id) + 0x9E3779B97F4A7C15ULL * (trial + 1)};
  draw.steps(s.scenarios[cell.scenario_index]);
  if (d.sampled.is_null()) d.sampled = nlohmann::json::object();
  return d;
}

nlohmann::json run_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed) {
  const Config& cfg = s.cases[cell.case_index];
  const TrialDraw d = draw_trial(s, cell, trial, seed);
  ClosedLoopOptions o = cfg.closed_loop;
  o.imperfections = d.imperfections;
  o.actuator.torque_limit = d.torque_limit;
  o.disturbances = d.disturbances;
  nlohmann::json row;
  row["cell"] = cell.id;
  row["trial"] = trial;
  row["sampled"] = d.sampled;
  try {
    const ClosedLoopResult r = simulate_closed_loop(d.plant, s.pipeline(cell.pipeline, cell.case_index), d.x0, o);
    row["success"] = r.metrics.success;
    row["failure"] = r.metrics.failure;
    row["metrics"] = metrics_to_json(r.metrics);
  } catch (const std::exception& e) {
    row["success"] = false;
    row["failure"] = std::string("error: ") + e.what();
    row["metrics"] = nullptr;
  }
  return row;
}

}  // namespace swingup::mc
