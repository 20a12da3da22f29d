#include "swingup/control/tvlqr.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "swingup/control/balance_lqr.hpp"
#include "swingup/control/lqr.hpp"
#include "swingup/trajectory/passive_prediction.hpp"

namespace swingup {

TvlqrParams Tvlqr::read(TableReader& t) {  // beyond the paper: docs/config-reference.md, '[tvlqr]'
  TvlqrParams p;
  p.Q_diag = read_q_diag(t, p.Q_diag);
  p.R = t.number_or("R", p.R, Range::positive());
  p.grid_step = t.number_or("grid_step", p.grid_step, Range{1e-5, 0.1});
  return p;
}

namespace {
// Index and fraction of t on a uniform grid of n points from 0.
inline void locate(double t, double dt, size_t n, size_t& i, double& u) {
  const double s = std::clamp(t / dt, 0.0, static_cast<double>(n - 1));
  i = std::min(static_cast<size_t>(s), n - 2);
  u = s - static_cast<double>(i);
}
}  // namespace

Vec6 NominalTrajectory::state(double t) const {
  size_t i;
  double u;
  locate(t, dt, x.size(), i, u);
  // Cubic Hermite with the exact derivatives at the grid points.
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u), h01 = u * u * (3 - 2 * u),
               h11 = u * u * (u - 1);
  return h00 * x[i] + h10 * dt * dx[i] + h01 * x[i + 1] + h11 * dt * dx[i + 1];
}

double NominalTrajectory::torque(double t) const {
  size_t i;
  double u;
  locate(t, dt, tau.size(), i, u);
  return (1 - u) * tau[i] + u * tau[i + 1];
}

double NominalTrajectory::mean_torque(double t0, double t1) const {
  if (!(t1 > t0)) return torque(t0);
  // The integral of the linear interpolant up to t; constant extension outside the grid.
  auto integral = [this](double t) {
    const double end = dt * static_cast<double>(tau.size() - 1);
    if (t <= 0) return t * tau.front();
    if (t >= end) return tau_integral.back() + (t - end) * tau.back();
    size_t i;
    double u;
    locate(t, dt, tau.size(), i, u);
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
      if (pred.segment(traj, (k - 1) * n.dt, y, t, y1) != 0) throw std::runtime_error("TVLQR nominal: eq. (10) failed");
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

void linearise(const PlantCoefficients& c, const Vec6& x, double tau, Mat6& A, Vec6& B) {
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Vec6 a = x, b = x;
    a(j) += h;
    b(j) -= h;
    A.col(j) = (state_derivative(c, a, tau) - state_derivative(c, b, tau)) / (2 * h);
  }
  const double h = 1e-6 * std::max(1.0, std::abs(tau));
  B = (state_derivative(c, x, tau + h) - state_derivative(c, x, tau - h)) / (2 * h);
}

Row6 GainSchedule::gain(double t) const {
  size_t i;
  double u;
  locate(t - t0, dt, K.size(), i, u);
  return (1 - u) * K[i] + u * K[i + 1];
}

namespace {
struct RiccatiRhs {
  const std::function<void(double, Mat6&, Vec6&)>* ab;
  Mat6 Q;
  double R, tf;
};
// In reversed time s = tf - t: dP/ds = A^T P + P A - P B R^-1 B^T P + Q.
int riccati_rhs(double s, const double* y, double* dy, void* user) {
  const auto* r = static_cast<const RiccatiRhs*>(user);
  Mat6 A;
  Vec6 B;
  (*r->ab)(r->tf - s, A, B);
  // Use the symmetric part: an antisymmetric rounding error would otherwise grow under
  // A itself (rates up to 2 x 18.7 1/s here), not under the stable A - B K.
  const Eigen::Map<const Mat6> Pm(y);
  const Mat6 P = 0.5 * (Pm + Pm.transpose());
  const Vec6 PB = P * B;
  const Mat6 AtP = A.transpose() * P;
  Eigen::Map<Mat6> dP(dy);
  dP = AtP + AtP.transpose() - PB * PB.transpose() / r->R + r->Q;
  return dP.allFinite() ? 0 : -1;
}
}  // namespace

GainSchedule solve_riccati_backward(const std::function<void(double, Mat6&, Vec6&)>& ab, const Mat6& Q, double R,
                                    const Mat6& Pf, double tf, double dt, const IntegratorOptions& integ) {
  const size_t steps = std::max<size_t>(1, static_cast<size_t>(std::ceil(tf / dt - 1e-9)));
  GainSchedule g;
  g.t0 = 0;
  g.dt = tf / steps;
  g.K.resize(steps + 1);
  g.P.resize(steps + 1);
  RiccatiRhs rhs{&ab, Q, R, tf};
  ErkSolver solver(36, integ, riccati_rhs, &rhs);
  Mat6 P = Pf;
  solver.reset(0.0, P.data());
  for (size_t k = steps + 1; k-- > 0;) {  // grid point k is at t = k dt, i.e. s = tf - k dt
    const double s = tf - k * g.dt;
    if (k < steps) {
      const int flag = solver.advance(s, P.data());
      if (flag != 0) throw std::runtime_error("TVLQR: the Riccati equation's integration failed: " + integrator_error(flag));
      P = 0.5 * (P + P.transpose()).eval();
    }
    Mat6 A;
    Vec6 B;
    ab(k * g.dt, A, B);
    g.P[k] = P;
    g.K[k] = (B.transpose() * P) / R;
  }
  return g;
}

Tvlqr design_tvlqr(const PlantParams& nominal, const SwingUpProblem& problem, const TrajectoryParams& traj,
                   const TvlqrParams& p) {
  const PlantCoefficients c = coefficients(nominal);
  Tvlqr t;
  t.nominal = make_nominal(c, problem, traj, p.integrator, p.grid_step);
  const Linearisation lin = linearise_at_equilibrium(c, problem.q_target);
  const Mat6 Q = p.Q_diag.asDiagonal();
  const CareSolution terminal = solve_care(lin.A, lin.B, Q, Eigen::MatrixXd::Constant(1, 1, p.R));
  const NominalTrajectory& n = t.nominal;
  const auto ab = [&c, &n](double time, Mat6& A, Vec6& B) { linearise(c, n.state(time), n.torque(time), A, B); };
  t.schedule = solve_riccati_backward(ab, Q, p.R, terminal.P, traj.ts, n.dt, p.integrator);
  return t;
}

}  // namespace swingup
