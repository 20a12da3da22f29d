#include "swingup/optimisation/collocation.hpp"

#include <chrono>

#include "swingup/control/tvlqr.hpp"
#include "swingup/optimisation/hermite_simpson.hpp"

namespace swingup {

namespace {
struct PlantDynamics {
  const PlantCoefficients* c;
  Vec6 operator()(const Vec6& x, double u) const { return state_derivative(*c, x, u); }
};

// One interval under the transcription's quadratic torque, for ARKODE.
struct IntervalRhs {
  const PlantCoefficients* c;
  double t0, h, ua, uc, ub;
  static int rhs(double t, const double* y, double* dy, void* self) {
    const auto* r = static_cast<const IntervalRhs*>(self);
    const double u = collocation::quadratic_input(r->ua, r->uc, r->ub, (t - r->t0) / r->h);
    Eigen::Map<Vec6> d(dy);
    d = state_derivative(*r->c, Eigen::Map<const Vec6>(y), u);
    return d.allFinite() ? 0 : -1;
  }
};

Vec6 target_state(const SwingUpProblem& p) { return (Vec6() << p.q_target, Vec3::Zero()).finished(); }
}  // namespace

collocation::Knots<6> guess_from_trajectory(const SwingUpProblem& p, const TrajectoryParams& traj, int intervals) {
  TrajectoryParams t = traj;
  t.ts = std::clamp(t.ts, p.ts_min, p.ts_max);
  const PlantCoefficients c = coefficients(p.plant);
  const IntegratorOptions integ{1e-10, 1e-10, ErkMethod::DormandPrince45, 2000000};
  const NominalTrajectory n = make_nominal(c, p, t, integ, t.ts / (4 * intervals));
  collocation::Knots<6> k;
  k.T = t.ts;
  const double h = t.ts / intervals;
  for (int i = 0; i <= intervals; ++i) {
    k.x.push_back(n.state(i * h));
    k.u.push_back(n.torque(i * h));
  }
  for (int i = 0; i < intervals; ++i) k.u_mid.push_back(n.torque((i + 0.5) * h));
  k.x.front() = p.x0;
  k.x.back() = target_state(p);  // the boundary conditions, whatever the guess reached
  return k;
}

CollocationCheck check_knots(const PlantCoefficients& c, const collocation::Knots<6>& k, const Vec6& target,
                             const IntegratorOptions& verify) {
  CollocationCheck r;
  const int N = k.intervals();
  const double h = k.T / N;
  IntervalRhs rhs{&c, 0, h, 0, 0, 0};
  ErkSolver solver(6, verify, &IntervalRhs::rhs, &rhs);
  r.max_defect = 0;
  r.max_torque = 0;
  Vec6 open = k.x.front();  // the open-loop run, never reset to a knot
  for (int i = 0; i < N; ++i) {
    rhs.t0 = i * h;
    rhs.ua = k.u[i], rhs.uc = k.u_mid[i], rhs.ub = k.u[i + 1];
    r.max_torque = std::max({r.max_torque, std::abs(rhs.ua), std::abs(rhs.uc), std::abs(rhs.ub)});
    Vec6 x = k.x[i];
    solver.reset(rhs.t0, x.data());
    const bool ok = solver.advance(rhs.t0 + h, x.data()) == 0;
    const double d = ok ? (x - k.x[i + 1]).cwiseAbs().maxCoeff() : INFINITY;
    if (d > r.max_defect) r.max_defect = d, r.worst_interval = i;
    solver.reset(rhs.t0, open.data());
    if (solver.advance(rhs.t0 + h, open.data()) != 0) open.setConstant(NAN);
  }
  r.terminal_error_l1 = (open - target).cwiseAbs().sum();
  return r;
}

CollocationResult collocate_swing_up(const SwingUpProblem& p, const collocation::Knots<6>& guess,
                                     const CollocationOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const PlantCoefficients c = coefficients(p.plant);
  const collocation::Bounds b{o.torque_limit, p.ts_min, p.ts_max};
  const double input_scale = o.torque_limit > 0 ? o.torque_limit : 100.0;
  CollocationResult r;
  r.solve = collocation::solve<6>(PlantDynamics{&c}, p.x0, target_state(p), b, guess, input_scale, o.solver, r.knots);
  if (!r.knots.x.empty()) r.check = check_knots(c, r.knots, target_state(p), o.verify);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace swingup
