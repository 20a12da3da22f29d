#include "swingup/optimisation/collocation.hpp"

#include <chrono>

#include "swingup/optimisation/multiple_shooting.hpp"
#include "swingup/optimisation/shooting_grid.hpp"
#include "swingup/numerics/rk4.hpp"
#include "swingup/numerics/counter_rng.hpp"
#include "swingup/trajectory/nominal.hpp"

namespace swingup {

namespace collocation {
std::string solver_return_name(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return "solved";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "solved to acceptable level";
    case Ipopt::MAXITER_EXCEEDED: return "maximum iterations exceeded";
    case Ipopt::CPUTIME_EXCEEDED: return "maximum time exceeded";
    case Ipopt::LOCAL_INFEASIBILITY: return "converged to a point of local infeasibility";
    case Ipopt::RESTORATION_FAILURE: return "restoration phase failed";
    case Ipopt::STOP_AT_TINY_STEP: return "search direction becomes too small";
    case Ipopt::DIVERGING_ITERATES: return "iterates diverging";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED: return "invalid number in NLP function or derivative";
    default: return "Ipopt error " + std::to_string(static_cast<int>(s));
  }
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> shooting_application(const SolveOptions& o) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetIntegerValue("max_iter", o.max_iterations);
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", o.constraint_tolerance);
  app->Options()->SetNumericValue("max_cpu_time", o.max_seconds);
  app->Options()->SetNumericValue("obj_scaling_factor", o.objective_scaling);
  if (o.fast_step_computation) app->Options()->SetStringValue("fast_step_computation", "yes");
  if (o.warm_start) {
    // Begin near the neighbour's solution and its central path, not pushed back into
    // the interior (Ipopt's warm-start options).
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("mu_init", o.warm_mu);
    for (const char* key : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
                            "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      app->Options()->SetNumericValue(key, 1e-9);
  }
  return app;
}
}  // namespace collocation

Samples6 guess_from_trajectory(const SwingUpProblem& p, const TrajectoryParams& traj, int samples) {
  TrajectoryParams t = traj;
  t.ts = std::clamp(t.ts, p.ts_min, p.ts_max);
  const PlantCoefficients c = coefficients(p.plant);
  const IntegratorOptions integ{1e-10, 1e-10, ErkMethod::DormandPrince45, 2000000};
  const NominalTrajectory n = make_nominal(c, p, t, integ, t.ts / (4 * samples));
  Samples6 s;
  s.T = t.ts;
  const double h = t.ts / samples;
  for (int i = 0; i <= samples; ++i) s.x.push_back(n.state(i * h));
  for (int i = 0; i < samples; ++i) s.u.push_back(n.mean_torque(i * h, (i + 1) * h));
  s.x.front() = p.x0;
  s.x.back() = p.target();  // the boundary conditions, whatever the guess reached
  return s;
}

void perturb_guess(Samples6& guess, unsigned long long seed, double amplitude) {
  collocation::perturb_inputs<6>(guess, seed, amplitude);
}

collocation::ShootingSetup shooting_setup(const CollocationOptions& o, double T_min, double T_max) {
  collocation::ShootingSetup setup;
  setup.bounds = {o.torque_limit, T_min, T_max};
  setup.objective = o.objective;
  setup.steps = o.steps;
  setup.segment = o.segment;
  setup.hessian = o.hessian;
  setup.input_scale = o.torque_limit > 0 ? o.torque_limit : 100.0;
  return setup;
}

void refine_and_check(const SwingUpProblem& p, const CollocationOptions& o, CollocationResult& r) {
  if (r.samples.x.empty()) return;
  const PlantCoefficients c = coefficients(p.plant);
  if (r.solve.success && o.refine.max_iterations > 0)
    r.refinement = refine_open_loop(c, r.samples, p.target(), o.torque_limit, o.refine);
  r.check = check_nominal(c, r.samples, p.target(), o.verify);
}

CollocationResult collocate_swing_up(const SwingUpProblem& p, const Samples6& guess, const CollocationOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const PlantCoefficients c = coefficients(p.plant);
  collocation::ShootingSetup setup = shooting_setup(o, p.ts_min, p.ts_max);
  setup.steps = free_solve_steps(o);
  CollocationResult r;
  r.solve = collocation::solve_shooting<6>(PlantModel{&c}, p.x0, p.target(), setup, guess, free_solve_options(o),
                                           r.samples);
  r.ts_free = r.samples.T;
  r.free_iterations = r.solve.iterations, r.free_seconds = r.solve.seconds;
  if (r.solve.success && o.rate_hz > 0) {
    // The snap: t_s to whole control samples inside the window, then t_s fixed.
    const double dt = 1.0 / o.rate_hz;
    const int n = collocation::snapped_samples(r.samples.T, o.rate_hz, p.ts_min, p.ts_max);
    setup.bounds.T_min = setup.bounds.T_max = n * dt;
    setup.hessian = o.snap_hessian;
    setup.steps = o.steps;
    const Samples6 first = collocation::regrid<6>(PlantModel{&c}, r.samples, n, n * dt, o.steps);
    const collocation::SolveReport free = r.solve;
    collocation::SolveOptions snapped = o.solver;
    snapped.warm_start = true;  // the free solve's neighbour: begin at its multipliers
    r.solve = collocation::solve_shooting<6>(PlantModel{&c}, p.x0, p.target(), setup, first, snapped, r.samples,
                                             free.warm);
    r.solve.iterations += free.iterations;
    r.solve.seconds += free.seconds;
  }
  refine_and_check(p, o, r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace swingup
