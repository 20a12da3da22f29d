#include "swingup/control/tvlqr.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swingup/control/balance_lqr.hpp"
#include "swingup/numerics/riccati.hpp"
#include "swingup/trajectory/passive_prediction.hpp"

namespace swingup {

TvlqrParams Tvlqr::read(TableReader& t) {  // beyond the paper: docs/config-reference.md, '[tvlqr]'
  TvlqrParams p;
  p.Q_diag = read_q_diag(t, p.Q_diag);
  p.R = t.number_or("R", p.R, Range::positive());
  p.grid_step = t.number_or("grid_step", p.grid_step, Range{1e-5, 0.1});
  p.nominal_feedback = t.boolean_or("nominal_feedback", p.nominal_feedback);
  return p;
}

Row6 GainSchedule::gain(double t) const {
  size_t i;
  double u;
  locate_on_grid(t - t0, dt, K.size(), i, u);
  return (1 - u) * K[i] + u * K[i + 1];
}

namespace {
struct RiccatiRhs {
  const IntervalLinearisation* ab;
  Mat6 Q;
  double R, tf;
  size_t interval;  ///< the grid interval being integrated: A and B are its own, one-sided at its ends
};
// In reversed time s = tf - t: dP/ds = A^T P + P A - P B R^-1 B^T P + Q.
int riccati_rhs(double s, const double* y, double* dy, void* user) {
  const auto* r = static_cast<const RiccatiRhs*>(user);
  Mat6 A;
  Vec6 B;
  (*r->ab)(r->tf - s, r->interval, A, B);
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

GainSchedule solve_riccati_backward(const IntervalLinearisation& ab, const Mat6& Q, double R, const Mat6& Pf, double tf,
                                    double dt, const IntegratorOptions& integ) {
  const size_t steps = std::max<size_t>(1, static_cast<size_t>(std::ceil(tf / dt - 1e-9)));
  GainSchedule g;
  g.t0 = 0;
  g.dt = tf / steps;
  g.K.resize(steps + 1);
  g.P.resize(steps + 1);
  RiccatiRhs rhs{&ab, Q, R, tf, steps - 1};
  ErkSolver solver(36, integ, riccati_rhs, &rhs);
  Mat6 P = Pf;
  for (size_t k = steps + 1; k-- > 0;) {  // grid point k is at t = k dt, i.e. s = tf - k dt
    if (k < steps) {
      // One interval [k dt, (k + 1) dt] at a time, restarted at each grid point: A(t) and
      // B(t) may jump there (a held torque), and a step across a jump, or one whose first
      // stage sees the neighbouring interval's A, errs far more than its error estimate says.
      rhs.interval = k;
      solver.reset(tf - (k + 1) * g.dt, P.data(), g.dt);
      const int flag = solver.advance(tf - k * g.dt, P.data());
      if (flag != 0) throw std::runtime_error("TVLQR: the Riccati equation's integration failed: " + integrator_error(flag));
      P = 0.5 * (P + P.transpose()).eval();
    }
    Mat6 A;
    Vec6 B;
    ab(k * g.dt, std::min(k, steps - 1), A, B);
    g.P[k] = P;
    g.K[k] = (B.transpose() * P) / R;
  }
  return g;
}

GainSchedule solve_riccati_backward(const std::function<void(double, Mat6&, Vec6&)>& ab, const Mat6& Q, double R,
                                    const Mat6& Pf, double tf, double dt, const IntegratorOptions& integ) {
  const IntervalLinearisation on_interval = [&ab](double t, size_t, Mat6& A, Vec6& B) { ab(t, A, B); };
  return solve_riccati_backward(on_interval, Q, R, Pf, tf, dt, integ);
}

Tvlqr design_tvlqr(const PlantParams& nominal, const SwingUpProblem& problem, const TrajectoryParams& traj,
                   const TvlqrParams& p) {
  p.validate();
  return design_tvlqr(nominal, problem, make_nominal(coefficients(nominal), problem, traj, p.integrator, p.grid_step), p);
}

Tvlqr design_tvlqr(const PlantParams& nominal, const SwingUpProblem& problem, NominalTrajectory n,
                   const TvlqrParams& p) {
  p.validate();
  const PlantCoefficients c = coefficients(nominal);
  Tvlqr t;
  t.nominal = std::move(n);
  const Linearisation lin = linearise_at_equilibrium(c, problem.q_target);
  const Mat6 Q = p.Q_diag.asDiagonal();
  const CareSolution terminal = solve_care(lin.A, lin.B, Q, Eigen::MatrixXd::Constant(1, 1, p.R));
  const NominalTrajectory& nt = t.nominal;
  // On grid interval i, a held torque is tau[i] up to both ends (torque() at a grid
  // point is the next interval's); the state's cubic is continuous there.
  const IntervalLinearisation ab = [&c, &nt](double time, size_t i, Mat6& A, Vec6& B) {
    const double tau = nt.held ? nt.tau[std::min(i, nt.tau.size() - 1)] : nt.torque(time);
    const Linearisation l = linearise(c, nt.state(time), tau);
    A = l.A, B = l.B;
  };
  if (!nt.feedback.empty() && p.nominal_feedback) {  // a robust nominal's own gains (docs/collocation.md)
    t.schedule.t0 = 0, t.schedule.dt = nt.dt;
    for (const Row6& K : nt.feedback) t.schedule.K.push_back(K);
    t.schedule.K.push_back((lin.B.transpose() * terminal.P) / p.R);  // at t_s: the stationary LQR's
    return t;
  }
  t.schedule = solve_riccati_backward(ab, Q, p.R, terminal.P, nt.ts, nt.dt, p.integrator);
  return t;
}

}  // namespace swingup
