#include "swingup/trajectory/nominal.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <stdexcept>

#include <boost/numeric/odeint/algebra/vector_space_algebra.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include "swingup/trajectory/passive_prediction.hpp"

namespace swingup {

void locate_on_grid(double t, double dt, size_t n, size_t& i, double& u) {
  const double s = std::clamp(t / dt, 0.0, static_cast<double>(n - 1));
  i = std::min(static_cast<size_t>(s), n - 2);
  u = s - static_cast<double>(i);
}

namespace {
// The derivative at the end of interval i.
const Vec6& end_rate(const NominalTrajectory& n, size_t i) { return n.dx_end.empty() ? n.dx[i + 1] : n.dx_end[i]; }
}  // namespace

Vec6 NominalTrajectory::state(double t) const {
  size_t i;
  double u;
  locate_on_grid(t, dt, x.size(), i, u);
  // Cubic Hermite with the exact derivatives at both ends of the interval.
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u), h01 = u * u * (3 - 2 * u),
               h11 = u * u * (u - 1);
  return h00 * x[i] + h10 * dt * dx[i] + h01 * x[i + 1] + h11 * dt * end_rate(*this, i);
}

Vec6 NominalTrajectory::rate(double t) const {
  size_t i;
  double u;
  locate_on_grid(t, dt, x.size(), i, u);
  const double d00 = 6 * u * (u - 1), d10 = (1 - u) * (1 - 3 * u), d01 = -d00, d11 = u * (3 * u - 2);
  return (d00 * x[i] + d01 * x[i + 1]) / dt + d10 * dx[i] + d11 * end_rate(*this, i);
}

double NominalTrajectory::torque(double t) const {
  if (held) {
    const double s = std::clamp(t / dt, 0.0, static_cast<double>(tau.size()) - 1.0);
    return tau[std::min(static_cast<size_t>(s), tau.size() - 1)];
  }
  size_t i;
  double u;
  locate_on_grid(t, dt, tau.size(), i, u);
  return (1 - u) * tau[i] + u * tau[i + 1];
}

double NominalTrajectory::mean_torque(double t0, double t1) const {
  if (!(t1 > t0)) return torque(t0);
  // The integral of torque() up to t; constant extension outside the grid.
  auto integral = [this](double t) {
    const double end = dt * static_cast<double>(tau_integral.size() - 1);
    if (t <= 0) return t * tau.front();
    if (t >= end) return tau_integral.back() + (t - end) * tau.back();
    size_t i;
    double u;
    locate_on_grid(t, dt, tau_integral.size(), i, u);
    if (held) return tau_integral[i] + dt * u * tau[i];
    return tau_integral[i] + dt * (u * tau[i] + 0.5 * u * u * (tau[i + 1] - tau[i]));
  };
  return (integral(t1) - integral(t0)) / (t1 - t0);
}

NominalTrajectory make_nominal(const PlantCoefficients& c, const SwingUpProblem& problem, const TrajectoryParams& traj,
                               const IntegratorOptions& integ, double dt) {
  NominalTrajectory n;
  n.ts = traj.ts;
  const size_t steps = static_cast<size_t>(std::ceil(traj.ts / dt - 1e-9));
  n.dt = traj.ts / steps;  // the grid ends exactly at t_s
  PassivePredictor pred(problem, integ);
  const ActiveTrajectory ref{traj, problem.x0(0), problem.q_target(0)};
  double y[4] = {problem.x0(1), problem.x0(2), problem.x0(4), problem.x0(5)}, y1[4];
  for (size_t k = 0; k <= steps; ++k) {
    const double t = k * n.dt;
    if (k > 0) {
      if (pred.segment(traj, (k - 1) * n.dt, y, t, y1) != 0) throw std::runtime_error("nominal: eq. (10) failed");
      std::copy(y1, y1 + 4, y);
    }
    const ReferenceSample r = ref(t);
    Vec6 x;
    x << r.q, y[0], y[1], r.dq, y[2], y[3];
    const Eigen::Vector2d pa = passive_accelerations(c, x.head<3>(), x.tail<3>(), r.ddq);
    const Vec3 ddq(r.ddq, pa(0), pa(1));
    n.x.push_back(x);
    n.dx.push_back((Vec6() << x.tail<3>(), ddq).finished());
    n.tau.push_back(mass_matrix(c, x.head<3>()).row(0).dot(ddq) + bias(c, x.head<3>(), x.tail<3>())(0));
  }
  n.tau_integral.assign(n.tau.size(), 0.0);
  for (size_t k = 1; k < n.tau.size(); ++k) n.tau_integral[k] = n.tau_integral[k - 1] + 0.5 * n.dt * (n.tau[k - 1] + n.tau[k]);
  return n;
}

NominalTrajectory nominal_from_samples(const PlantCoefficients& c, const Samples<6>& s) {
  NominalTrajectory n;
  const size_t N = s.u.size();
  n.ts = s.T;
  n.dt = s.T / static_cast<double>(N);
  n.held = true;
  n.x = s.x;
  n.tau = s.u;
  for (size_t k = 0; k <= N; ++k) n.dx.push_back(state_derivative(c, s.x[k], s.u[std::min(k, N - 1)]));
  for (size_t k = 0; k < N; ++k) n.dx_end.push_back(state_derivative(c, s.x[k + 1], s.u[k]));
  n.tau_integral.assign(N + 1, 0.0);
  for (size_t k = 0; k < N; ++k) n.tau_integral[k + 1] = n.tau_integral[k] + n.dt * s.u[k];
  n.feedback = s.feedback;
  return n;
}

namespace {
// One sample under its held torque, for ARKODE.
struct HeldRhs {
  const PlantCoefficients* c;
  double u;
  static int rhs(double, const double* y, double* dy, void* self) {
    const auto* r = static_cast<const HeldRhs*>(self);
    Eigen::Map<Vec6> d(dy);
    d = state_derivative(*r->c, Eigen::Map<const Vec6>(y), r->u);
    return d.allFinite() ? 0 : -1;
  }
};
}  // namespace

NominalCheck check_nominal(const PlantCoefficients& c, const Samples<6>& s, const Vec6& target,
                           const IntegratorOptions& verify) {
  NominalCheck r;
  const int N = s.samples();
  const double h = s.T / N;
  HeldRhs rhs{&c, 0};
  ErkSolver solver(6, verify, &HeldRhs::rhs, &rhs);
  r.max_defect = 0;
  r.max_torque = 0;
  for (int i = 0; i < N; ++i) {
    rhs.u = s.u[i];
    r.max_torque = std::max(r.max_torque, std::abs(rhs.u));
    Vec6 x = s.x[i];
    solver.reset(i * h, x.data());
    const bool ok = solver.advance((i + 1) * h, x.data()) == 0;
    const double d = ok ? (x - s.x[i + 1]).cwiseAbs().maxCoeff() : INFINITY;
    if (d > r.max_defect) r.max_defect = d, r.worst_sample = i;
  }
  std::vector<Vec6> open;  // the open-loop run, never reset to a sample's state
  r.terminal_error_l1 = fly_open_loop(c, s.u, h, s.x.front(), verify, open) ? (open.back() - target).cwiseAbs().sum() : NAN;
  return r;
}

bool fly_open_loop(const PlantCoefficients& c, const std::vector<double>& u, double h, const Vec6& x0,
                   const IntegratorOptions& integ, std::vector<Vec6>& x) {
  HeldRhs rhs{&c, 0};
  ErkSolver solver(6, integ, &HeldRhs::rhs, &rhs);
  x.assign(u.size() + 1, x0);
  for (size_t i = 0; i < u.size(); ++i) {
    rhs.u = u[i];
    Vec6 y = x[i];
    solver.reset(static_cast<double>(i) * h, y.data());
    if (solver.advance(static_cast<double>(i + 1) * h, y.data()) != 0 || !y.allFinite()) return false;
    x[i + 1] = y;
  }
  return true;
}

namespace {
// The fixed-step flight in the scalar S: the state is carried in S from sample to sample
// (rounded to double only for the output), so an extended flight never re-enters double.
template <class S>
bool fly_fixed(const PlantCoefficients& c, const std::vector<double>& u, double h, const Vec6& x0, int steps,
               std::vector<Vec6>& x) {
  using State = Eigen::Matrix<S, 6, 1>;
  boost::numeric::odeint::runge_kutta_fehlberg78<State, S, State, S, boost::numeric::odeint::vector_space_algebra>
      stepper;
  x.assign(u.size() + 1, x0);
  const S dt = static_cast<S>(h) / steps;
  State y = x0.cast<S>();
  for (size_t i = 0; i < u.size(); ++i) {
    const S tau = u[i];
    auto f = [&c, tau](const State& z, State& dz, S) {
      if constexpr (std::is_same_v<S, double>) dz = state_derivative(c, z, tau);
      else dz = state_derivative_extended(c, z, tau);
    };
    for (int k = 0; k < steps; ++k) stepper.do_step(f, y, static_cast<S>(i) * h + k * dt, dt);
    if (!y.allFinite()) return false;
    x[i + 1] = y.template cast<double>();
  }
  return true;
}
}  // namespace

bool fly_open_loop_fixed(const PlantCoefficients& c, const std::vector<double>& u, double h, const Vec6& x0, int steps,
                         std::vector<Vec6>& x, Precision precision) {
  return precision == Precision::Extended ? fly_fixed<long double>(c, u, h, x0, steps, x)
                                          : fly_fixed<double>(c, u, h, x0, steps, x);
}

TerminalErrorSpread terminal_error_spread(const PlantCoefficients& c, const Samples<6>& s, const Vec6& target) {
  TerminalErrorSpread r;
  const double h = s.T / s.samples();
  std::vector<Vec6> x;
  auto error = [&](bool flown) { return flown ? (x.back() - target).cwiseAbs().sum() : INFINITY; };
  for (double tol : {1e-12, 1e-13, 1e-14}) {
    const IntegratorOptions arkode{tol, tol, ErkMethod::Fehlberg78, 100000000};
    r.in_double.add(error(fly_open_loop(c, s.u, h, s.x.front(), arkode, x)));
  }
  for (int steps : {8, 16, 32, 64}) r.in_double.add(error(fly_open_loop_fixed(c, s.u, h, s.x.front(), steps, x)));
  // Truncation falls 256-fold per doubling: 16 and 32 steps agree to rounding.
  for (int steps : {8, 16, 32})
    r.extended.add(error(fly_open_loop_fixed(c, s.u, h, s.x.front(), steps, x, Precision::Extended)));
  return r;
}

SwingUpReference reference_tabulated(SwingUpReference r, double rate_hz) {
  if (!(rate_hz > 0)) return r;
  auto grid = std::make_shared<ReferenceGrid>();
  grid->period = 1.0 / rate_hz;  // the closed loop's sample spacing, the same expression
  const long n = static_cast<long>(std::ceil(r.ts() * rate_hz)) + 1;
  grid->at_sample.reserve(static_cast<size_t>(n));
  for (long k = 0; k < n; ++k) grid->at_sample.push_back(r.evaluate(static_cast<double>(k) * grid->period));
  r.grid = std::move(grid);
  return r;
}

}  // namespace swingup
