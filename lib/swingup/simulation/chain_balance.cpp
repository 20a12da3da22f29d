#include "swingup/simulation/chain_balance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swingup/invalid_option.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "swingup/optimisation/switching_cost.hpp"

namespace swingup {

void ChainBalanceOptions::validate() const {
  auto bad = [](const char* f, double v, const std::string& range) { throw InvalidOption("ChainBalanceOptions", f, v, range); };
  if (!(duration > 0 && duration <= 600)) bad("duration", duration, "(0, 600] s");
  if (!(step > 0 && step <= 0.1)) bad("step", step, "(0, 0.1] s");
  if (!(duration / step <= 1e7)) bad("step", step, "at least duration / 1e7 (at most 1e7 steps)");
  if (!(offset >= 0 && offset <= M_PI)) bad("offset", offset, "[0, pi] rad");
  if (!(angle_tolerance > 0 && angle_tolerance <= M_PI)) bad("angle_tolerance", angle_tolerance, "(0, pi] rad");
  if (!(velocity_tolerance > 0 && velocity_tolerance < 1e6)) bad("velocity_tolerance", velocity_tolerance, "(0, 1e6) rad/s");
}

namespace {


template <class Plant>
ChainBalanceResult fly(const Plant& c, const ChainCase& cs, const ChainLqr& lqr, const ChainBalanceOptions& o,
                       const std::vector<double>* start) {
  constexpr int N = Plant::kDof;
  using VecX = Eigen::Matrix<double, 2 * N, 1>;
  using VecN = Eigen::Matrix<double, N, 1>;
  VecX goal, x;
  const CounterRng rng{o.seed, 0x6368'6169'6eULL};  // "chain"
  for (int i = 0; i < 2 * N; ++i) goal(i) = cs.target[i];
  x = goal;
  if (start)
    for (int i = 0; i < 2 * N; ++i) x(i) = (*start)[i];
  else
    for (int i = 0; i < N; ++i) x(i) += o.offset * rng.symmetric(0, static_cast<std::uint64_t>(i));
  ChainBalanceResult r;
  r.start.assign(x.data(), x.data() + 2 * N);
  const long steps = std::lround(o.duration / o.step);
  const double h = o.step;
  for (long k = 0; k < steps; ++k) {
    VecX e = x - goal;
    for (int i = 0; i < N; ++i)
      if (Plant::is_angle(i)) e(i) = wrap_to_upright(e(i));
    VecN tau = VecN::Zero();
    for (int j = 0, a = 0; j < N; ++j) {  // u = -K e row by row: no allocation in the loop
      if (c.select(j) == 0) continue;
      double u = 0;
      for (int i = 0; i < 2 * N; ++i) u -= lqr.K(a, i) * e(i);
      ++a;
      const double lim = cs.torque_limit > 0 ? cs.torque_limit : INFINITY;
      tau(j) = std::clamp(u, -lim, lim);
      r.max_torque = std::max(r.max_torque, std::abs(tau(j)));
    }
    const auto f = [&](const VecX& y) {
      VecX d;
      d << y.template tail<N>(), forward_dynamics(c, y.template head<N>(), y.template tail<N>(), tau);
      return d;
    };
    const VecX k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (!x.allFinite()) break;
    r.steps = k + 1;
  }
  r.final_state.assign(x.data(), x.data() + 2 * N);
  for (int i = 0; i < N; ++i) {
    const double e = Plant::is_angle(i) ? wrap_to_upright(x(i) - goal(i)) : x(i) - goal(i);
    r.final_angle_error = std::max(r.final_angle_error, std::abs(e));
    r.final_velocity = std::max(r.final_velocity, std::abs(x(N + i)));
  }
  r.success = x.allFinite() && r.final_angle_error < o.angle_tolerance && r.final_velocity < o.velocity_tolerance;
  return r;
}

}  // namespace

ChainBalanceResult fly_chain_balance(const AnyPlantModel& model, const ChainCase& cs, const ChainLqr& lqr,
                                     const ChainBalanceOptions& o) {
  o.validate();
  return std::visit([&](const auto& c) { return fly(c, cs, lqr, o, nullptr); }, model);
}

ChainBalanceResult fly_chain_balance_from(const AnyPlantModel& model, const ChainCase& cs, const ChainLqr& lqr,
                                          const ChainBalanceOptions& o, const std::vector<double>& start) {
  o.validate();
  if (start.size() != cs.target.size())
    throw std::invalid_argument("fly_chain_balance_from: a start of " + std::to_string(start.size()) + " values for a state of " +
                                std::to_string(cs.target.size()));
  return std::visit([&](const auto& c) { return fly(c, cs, lqr, o, &start); }, model);
}

}  // namespace swingup
