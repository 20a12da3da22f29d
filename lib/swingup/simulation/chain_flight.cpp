#include "swingup/simulation/chain_flight.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swingup/numerics/counter_rng.hpp"
#include "swingup/optimisation/switching_cost.hpp"
#include "swingup/numerics/parallel.hpp"
#include "swingup/numerics/rk4.hpp"

namespace swingup {

void ChainFlightOptions::validate() const {
  auto bad = [](const char* f, double v, const char* range) {
    throw std::invalid_argument(std::string("ChainFlightOptions.") + f + " = " + std::to_string(v) + ": allowed " + range);
  };
  if (!(spread >= 0 && spread <= 0.5)) bad("spread", spread, "[0, 0.5] (relative)");
  if (!(balance >= 0 && balance <= 600)) bad("balance", balance, "[0, 600] s");
  if (!(steps >= 1 && steps <= 64)) bad("steps", steps, "[1, 64]");
  if (!(angle_tolerance > 0 && angle_tolerance <= M_PI)) bad("angle_tolerance", angle_tolerance, "(0, pi] rad");
  if (!(velocity_tolerance > 0 && velocity_tolerance < 1e6)) bad("velocity_tolerance", velocity_tolerance, "(0, 1e6) rad/s");
}

template <int N>
ChainParams<N> perturbed_chain(const ChainParams<N>& p, const ChainFlightOptions& o, std::uint64_t trial) {
  const CounterRng rng{o.seed, 0x666c6967ULL};  // "flig"
  ChainParams<N> q = p;
  for (int i = 0; i < N; ++i) {  // streams 3 i + {0, 1, 2}: mass, length, inertia of link i
    const double fm = 1 + o.spread * rng.symmetric(trial, 3 * i), fl = 1 + o.spread * rng.symmetric(trial, 3 * i + 1);
    const double fi = 1 + o.spread * rng.symmetric(trial, 3 * i + 2);
    q.m(i) *= fm, q.L(i) *= fl, q.r(i) *= fl;
    if (q.inertia_about == InertiaAbout::Pivot)  // the link's own inertia moves by fi; its m r^2 with m and r
      q.I(i) = fi * (p.I(i) - p.m(i) * p.r(i) * p.r(i)) + q.m(i) * q.r(i) * q.r(i);
    else
      q.I(i) *= fi;
  }
  validate(q);
  return q;
}


template <int N>
ChainFlightResult fly_chain_nominal(const ChainModel<N>& plant, int joint, const ChainCase& cs, const Samples<2 * N>& nominal,
                                    const ChainTvlqr<N>& tvlqr, const ChainFlightOptions& o) {
  o.validate();
  using VecX = Eigen::Matrix<double, 2 * N, 1>;
  const ChainInputModel<N> m{&plant, joint};
  const int n = nominal.samples();
  const double h = nominal.T / n, lim = cs.torque_limit > 0 ? cs.torque_limit : INFINITY;
  const long balance = std::lround(o.balance / h);
  VecX goal, x = nominal.x.front();
  for (int i = 0; i < 2 * N; ++i) goal(i) = cs.target[i];
  ChainFlightResult r;
  for (long k = 0; k < n + balance && x.allFinite(); ++k) {
    double u;
    if (k < n) {
      u = nominal.u[k] - tvlqr.K[k].dot(x - nominal.x[k]);
    } else {
      VecX e = x - goal;
      for (int i = 0; i < N; ++i) e(i) = wrap_to_upright(e(i));
      u = -tvlqr.K_goal.dot(e);
    }
    u = std::clamp(u, -lim, lim);
    r.max_torque = std::max(r.max_torque, std::abs(u));
    rk4::integrate<2 * N>(m, x, u, h / o.steps, o.steps);
  }
  for (int i = 0; i < N; ++i) {
    r.final_angle_error = std::max(r.final_angle_error, std::abs(wrap_to_upright(x(i) - goal(i))));
    r.final_velocity = std::max(r.final_velocity, std::abs(x(N + i)));
  }
  if (!x.allFinite()) r.final_angle_error = r.final_velocity = INFINITY;
  r.success = r.final_angle_error < o.angle_tolerance && r.final_velocity < o.velocity_tolerance;
  return r;
}

template <int N>
std::vector<ChainFlightResult> fly_chain_trials(const ChainParams<N>& p, int joint, const ChainCase& cs,
                                                const Samples<2 * N>& nominal, const ChainTvlqr<N>& tvlqr,
                                                const ChainFlightOptions& o, long n, int threads) {
  o.validate();
  std::vector<ChainFlightResult> out(n);
  parallel_for(n, threads, [&](long i) {
    const ChainModel<N> plant = make_chain_model(perturbed_chain<N>(p, o, static_cast<std::uint64_t>(i)));
    out[i] = fly_chain_nominal<N>(plant, joint, cs, nominal, tvlqr, o);
  });
  return out;
}

#define SWINGUP_CHAIN_FLIGHT(N)                                                                                  \
  template ChainParams<N> perturbed_chain<N>(const ChainParams<N>&, const ChainFlightOptions&, std::uint64_t);  \
  template ChainFlightResult fly_chain_nominal<N>(const ChainModel<N>&, int, const ChainCase&, const Samples<2 * N>&, \
                                                  const ChainTvlqr<N>&, const ChainFlightOptions&); \
  template std::vector<ChainFlightResult> fly_chain_trials<N>(const ChainParams<N>&, int, const ChainCase&,              \
                                                              const Samples<2 * N>&, const ChainTvlqr<N>&,               \
                                                              const ChainFlightOptions&, long, int);
SWINGUP_CHAIN_FLIGHT(2)
SWINGUP_CHAIN_FLIGHT(3)
SWINGUP_CHAIN_FLIGHT(4)
#undef SWINGUP_CHAIN_FLIGHT

}  // namespace swingup
