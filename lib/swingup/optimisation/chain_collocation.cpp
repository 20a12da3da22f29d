#include "swingup/optimisation/chain_collocation.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "swingup/invalid_option.hpp"
#include "swingup/optimisation/multiple_shooting.hpp"
#include "swingup/optimisation/shooting_grid.hpp"

namespace swingup {

void ChainCollocationOptions::validate() const {
  auto bad = [](const char* f, double v, const std::string& range) { throw InvalidOption("ChainCollocationOptions", f, v, range); };
  if (!(rate_hz >= 10 && rate_hz <= 10000)) bad("rate_hz", rate_hz, "[10, 10000] Hz");
  if (!(steps >= 1 && steps <= 64)) bad("steps", steps, "[1, 64]");
  if (!(free_steps >= 1 && free_steps <= 64)) bad("free_steps", free_steps, "[1, 64]");
  if (!(coarse >= 1 && coarse <= 16)) bad("coarse", coarse, "[1, 16]");
  if (!(segment >= 1 && segment <= 1000)) bad("segment", segment, "[1, 1000]");
  if (!(torque_limit < 0 || (torque_limit >= 0 && torque_limit < 1e6))) bad("torque_limit", torque_limit, "[0, 1e6) N m, or < 0 for the case's");
  if (!(guess_noise >= 0 && guess_noise < 1e6)) bad("guess_noise", guess_noise, "[0, 1e6) N m");
  if (!(max_defect > 0 && max_defect < 1)) bad("max_defect", max_defect, "(0, 1)");
  if (!(attempts >= 1 && attempts <= 100)) bad("attempts", attempts, "[1, 100]");
  if (!(restart_noise >= 0 && restart_noise < 1e6)) bad("restart_noise", restart_noise, "[0, 1e6) N m");
  if (!(solver.max_iterations >= 1 && solver.max_iterations <= 100000)) bad("solver.max_iterations", solver.max_iterations, "[1, 100000]");
  if (!(solver.max_seconds > 0 && solver.max_seconds <= 86400)) bad("solver.max_seconds", solver.max_seconds, "(0, 86400] s");
}

namespace {

struct HeldChainRhs {
  const void* model;
  int (*fn)(const void* model, double u, const double* y, double* dy);
  double u;
  static int rhs(double, const double* y, double* dy, void* user) {
    const auto* self = static_cast<const HeldChainRhs*>(user);
    return self->fn(self->model, self->u, y, dy);
  }
};

template <class Plant, int N = Plant::kDof>
int chain_rhs(const void* model, double u, const double* y, double* dy) {
  const auto* m = static_cast<const PlantInputModel<Plant>*>(model);
  const Eigen::Map<const Eigen::Matrix<double, 2 * N, 1>> x(y);
  Eigen::Map<Eigen::Matrix<double, 2 * N, 1>> d(dy);
  d = m->derivative(x, u);
  return d.allFinite() ? 0 : 1;
}

// The states on a straight line from start to target (the velocities the line's), no
// torque, plus the seeded smooth torque: the shooting's defects pull it onto the dynamics.
template <int N>
Samples<2 * N> straight_guess(const Eigen::Matrix<double, 2 * N, 1>& x0, const Eigen::Matrix<double, 2 * N, 1>& xf,
                              double T, int n, const ChainCollocationOptions& o) {
  Samples<2 * N> s;
  s.T = T;
  for (int k = 0; k <= n; ++k) {
    Eigen::Matrix<double, 2 * N, 1> x = x0 + (xf - x0) * (static_cast<double>(k) / n);
    x.template tail<N>() = (xf - x0).template head<N>() / T;
    s.x.push_back(x);
  }
  s.x.front() = x0, s.x.back() = xf;
  s.u.assign(n, 0.0);
  if (o.guess_noise > 0) collocation::perturb_inputs<2 * N>(s, o.seed, o.guess_noise);
  return s;
}

// The case's window must hold whole samples, and the coarse grid two shooting segments.
void check_grids(const ChainCase& cs, const ChainCollocationOptions& o, double T0) {
  const int n_lo = collocation::snapped_samples(cs.T_min, o.rate_hz, cs.T_min, cs.T_max);
  if (n_lo < 1 || n_lo / o.rate_hz > cs.T_max + 1e-12)
    throw std::invalid_argument("case.swing_up_window = [" + std::to_string(cs.T_min) + ", " + std::to_string(cs.T_max) +
                                "] s holds no whole number of samples of 1 / rate_hz = " + std::to_string(1 / o.rate_hz) + " s");
  if (o.coarse > 1 && collocation::snapped_samples(T0, o.rate_hz / o.coarse, cs.T_min, cs.T_max) < 2 * o.segment)
    throw InvalidOption("ChainCollocationOptions", "coarse", o.coarse,
                        "at most rate_hz x T / (2 segment): the coarse grid needs two shooting segments");
}

}  // namespace

template <class Plant>
void check_chain_samples(const Plant& c, int joint, const IntegratorOptions& verify, ChainCollocationResult<Plant::kDof>& r) {
  constexpr int N = Plant::kDof;
  const PlantInputModel<Plant> model{&c, joint};
  HeldChainRhs rhs{&model, &chain_rhs<Plant>, 0.0};
  ErkSolver solver(2 * N, verify, &HeldChainRhs::rhs, &rhs);
  const int n = r.samples.samples();
  const double h = r.samples.T / n;
  r.max_defect = 0, r.worst_sample = -1, r.peak_torque = 0;
  for (int i = 0; i < n; ++i) {
    rhs.u = r.samples.u[i];
    r.peak_torque = std::max(r.peak_torque, std::abs(rhs.u));
    Eigen::Matrix<double, 2 * N, 1> x = r.samples.x[i];
    solver.reset(i * h, x.data());
    const bool ok = solver.advance((i + 1) * h, x.data()) == 0;
    const double d = ok ? (x - r.samples.x[i + 1]).cwiseAbs().maxCoeff() : INFINITY;
    if (!(d <= r.max_defect)) r.max_defect = d, r.worst_sample = i;
  }
}

template <class Plant>
ChainCollocationResult<Plant::kDof> collocate_chain(const Plant& c, const ChainCase& cs, const ChainCollocationOptions& o) {
  constexpr int N = Plant::kDof;
  o.validate();
  if (!(cs.T_max * o.rate_hz <= collocation::kMaxSamples))
    throw std::invalid_argument("ChainCollocationOptions.rate_hz = " + std::to_string(o.rate_hz) + ": at most " +
                                std::to_string(static_cast<long>(collocation::kMaxSamples)) +
                                " samples over the case's swing_up_window, i.e. rate_hz <= " +
                                std::to_string(collocation::kMaxSamples / cs.T_max) + " Hz");
  const auto start = std::chrono::steady_clock::now();
  const int joint = single_actuated_joint(c);
  Eigen::Matrix<double, 2 * N, 1> x0, xf;
  for (int i = 0; i < 2 * N; ++i) x0(i) = cs.start[i], xf(i) = cs.target[i];
  const double limit = o.torque_limit >= 0 ? o.torque_limit : cs.torque_limit;
  collocation::ShootingSetup setup;
  setup.bounds = {limit, cs.T_min, cs.T_max};
  setup.objective = o.objective;
  setup.steps = o.free_steps * o.coarse;  // the fine grid's RK4 step length on the coarse grid
  setup.segment = o.segment;
  setup.input_scale = limit > 0 ? limit : 1.0;
  const PlantInputModel<Plant> model{&c, joint};
  const double T0 = 0.5 * (cs.T_min + cs.T_max), free_rate = o.rate_hz / o.coarse;
  check_grids(cs, o, T0);
  const collocation::SolveOptions solver = collocation::with_objective_scaling(o.solver, o.objective.kind);
  ChainCollocationResult<N> r;
  int iterations = 0;
  double seconds = 0;
  for (r.attempts = 1; r.attempts <= o.attempts; ++r.attempts) {
    ChainCollocationOptions attempt = o;
    if (r.attempts > 1) attempt.seed = o.seed + r.attempts - 1, attempt.guess_noise = std::max(o.guess_noise, o.restart_noise);
    const Samples<2 * N> guess =
        straight_guess<N>(x0, xf, T0, collocation::snapped_samples(T0, free_rate, cs.T_min, cs.T_max), attempt);
    r.solve = collocation::solve_shooting<2 * N>(model, x0, xf, setup, guess, solver, r.samples);
    iterations += r.solve.iterations, seconds += r.solve.seconds;
    if (r.solve.success) break;
  }
  r.attempts = std::min(r.attempts, o.attempts);
  r.solve.iterations = iterations, r.solve.seconds = seconds;
  r.T_free = r.samples.T;
  if (r.solve.success) {  // the snap: T to whole control samples, then T fixed, warm-started
    const int n = collocation::snapped_samples(r.samples.T, o.rate_hz, cs.T_min, cs.T_max);
    setup.bounds.T_min = setup.bounds.T_max = n / o.rate_hz;
    setup.hessian = collocation::Hessian::Exact;
    setup.steps = o.steps;
    const Samples<2 * N> first = collocation::regrid<2 * N>(model, r.samples, n, n / o.rate_hz, o.steps);
    const collocation::SolveReport free = r.solve;
    collocation::SolveOptions snapped = solver;
    // The free solve's multipliers are of its own grid: a coarse one starts the snap cold.
    snapped.warm_start = o.coarse == 1;
    r.solve = collocation::solve_shooting<2 * N>(model, x0, xf, setup, first, snapped, r.samples,
                                                 o.coarse == 1 ? free.warm : collocation::WarmStart{});
    r.solve.iterations += free.iterations;
    r.solve.seconds += free.seconds;
  }
  if (!r.samples.x.empty()) check_chain_samples(c, joint, o.verify, r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

#define SWINGUP_CHAIN_COLLOCATION(P)                                                                        \
  template ChainCollocationResult<P::kDof> collocate_chain<P>(const P&, const ChainCase&, const ChainCollocationOptions&); \
  template void check_chain_samples<P>(const P&, int, const IntegratorOptions&, ChainCollocationResult<P::kDof>&);
SWINGUP_FOR_EACH_PLANT(SWINGUP_CHAIN_COLLOCATION)
#undef SWINGUP_CHAIN_COLLOCATION

}  // namespace swingup
