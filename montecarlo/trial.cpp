#include "trial.hpp"

#include <cmath>

#include "swingup/io/closed_loop_io.hpp"

namespace swingup::mc {

std::uint64_t cell_key(const std::string& id) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : id) h = (h ^ c) * 1099511628211ULL;
  return h;
}

TrialDraw draw_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed) {
  const Config& cfg = s.cases[cell.case_index];
  const double p = s.levels[cell.level_index] / 100.0;
  const CounterRng rng{seed, cell_key(cell.id)};
  TrialDraw d;
  d.plant = cfg.problem.plant;
  d.x0 = cfg.problem.x0;
  const auto& names = parameter_names();
  auto active = [&](const std::string& n) { return cell.parameter == "all" || cell.parameter == n; };
  // Stream (trial, 16 g + i): group g's i-th draw. The order never changes with the grid.
  auto stream = [&](size_t g, int i) { return static_cast<std::uint64_t>(16 * g + i); };
  auto rel = [&](size_t g, int i) {
    return s.distribution == Distribution::Uniform ? rng.symmetric(trial, stream(g, i)) : rng.normal(trial, stream(g, i));
  };
  for (size_t g = 0; g < names.size(); ++g) {
    const std::string& n = names[g];
    const double spread = spread_of(s.spread, n) * p;
    if (!active(n) || spread == 0) continue;
    if (n == "mass" || n == "inertia" || n == "com" || n == "length") {
      Vec3& v = n == "mass" ? d.plant.m : n == "inertia" ? d.plant.J : n == "com" ? d.plant.l : d.plant.L;
      for (int i = 0; i < 3; ++i) {
        v(i) *= 1.0 + spread * rel(g, i);
        d.sampled[n + std::to_string(i + 1)] = v(i);
      }
    } else if (n == "gravity") {
      d.plant.g *= 1.0 + spread * rel(g, 0);
      d.sampled["g"] = d.plant.g;
    } else if (n == "viscous" || n == "coulomb") {
      Vec3& v = n == "viscous" ? d.imperfections.viscous : d.imperfections.coulomb;
      for (int i = 0; i < 3; ++i) {
        v(i) = spread * rng.uniform(trial, stream(g, i));
        d.sampled[n + std::to_string(i + 1)] = v(i);
      }
    } else if (n == "q_noise") {
      d.sampled[n] = d.imperfections.q_noise = spread;
    } else if (n == "dq_noise") {
      d.sampled[n] = d.imperfections.dq_noise = spread;
    } else if (n == "torque_noise") {
      d.sampled[n] = d.imperfections.torque_noise = spread;
    } else if (n == "delay") {
      const double rate = s.rate_hz >= 0 ? s.rate_hz : cfg.closed_loop.rate_hz;
      d.imperfections.delay_samples = static_cast<int>(std::lround(spread * rng.uniform(trial, stream(g, 0)) * rate));
      d.sampled["delay"] = d.imperfections.delay_samples / rate;
    } else if (n == "lag") {
      d.sampled[n] = d.imperfections.lag = spread * rng.uniform(trial, stream(g, 0));
    } else if (n == "initial_error") {
      for (int i = 0; i < 3; ++i) {
        d.x0(i) += spread * rng.symmetric(trial, stream(g, i));
        d.sampled["q0_" + std::to_string(i + 1)] = d.x0(i);
      }
    }
  }
  // Measurement and torque noise: a key per trial, counters = sample index.
  d.imperfections.noise = CounterRng{seed ^ 0xA5A5A5A5A5A5A5A5ULL, cell_key(cell.id) + 0x9E3779B97F4A7C15ULL * (trial + 1)};
  const Scenario& sc = s.scenarios[cell.scenario_index];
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
  if (d.sampled.is_null()) d.sampled = nlohmann::json::object();
  return d;
}

nlohmann::json run_trial(const SweepConfig& s, const Cell& cell, int trial, std::uint64_t seed) {
  const Config& cfg = s.cases[cell.case_index];
  const TrialDraw d = draw_trial(s, cell, trial, seed);
  ClosedLoopOptions o = cfg.closed_loop;
  if (s.rate_hz >= 0) o.rate_hz = s.rate_hz;
  o.imperfections = d.imperfections;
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
