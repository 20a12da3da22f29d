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

void SolveOptions::validate() const {
  const char* S = "SolveOptions";
  require_option(max_iterations >= 0 && max_iterations <= 1000000, S, "max_iterations", max_iterations, "[0, 1e6]");
  require_option(tolerance > 0 && tolerance < 1, S, "tolerance", tolerance, "(0, 1)");
  require_option(constraint_tolerance > 0 && constraint_tolerance < 1, S, "constraint_tolerance", constraint_tolerance, "(0, 1)");
  require_option(max_seconds > 0 && max_seconds <= 1e6, S, "max_seconds", max_seconds, "(0, 1e6] s");
  require_option(print_level >= 0 && print_level <= 12, S, "print_level", print_level, "[0, 12]");
  require_option(warm_mu > 0 && warm_mu < 1, S, "warm_mu", warm_mu, "(0, 1)");
  require_option(objective_scaling >= 0 && objective_scaling <= 1e6, S, "objective_scaling", objective_scaling,
                 "[0, 1e6] (0: the solve's default)");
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
  app->Options()->SetNumericValue("obj_scaling_factor", o.objective_scaling > 0 ? o.objective_scaling : 1.0);
  // MUMPS's workspace: Ipopt asks for 1000 % more than MUMPS's estimate, which each
  // factorisation then allocates and clears; 100 % leaves the pivots and the iterates as
  // they were and takes 28 % off the ensemble's linear algebra (docs/collocation.md).
  app->Options()->SetIntegerValue("mumps_mem_percent", 100);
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

void CollocationOptions::validate() const {
  const char* S = "CollocationOptions";
  require_option(rate_hz == 0 || (rate_hz >= 10 && rate_hz <= 1e5), S, "rate_hz", rate_hz, "0 (no snap) or [10, 1e5] Hz");
  require_option(steps >= 1 && steps <= 64, S, "steps", steps, "[1, 64]");
  require_option(free_steps >= 0 && free_steps <= 64, S, "free_steps", free_steps, "[0, 64] (0: steps)");
  require_option(segment >= 1 && segment <= 1000, S, "segment", segment, "[1, 1000]");
  require_option(torque_limit >= 0 && torque_limit <= 1e5, S, "torque_limit", torque_limit, "[0, 1e5] N m (0: none)");
  require_option(objective.smoothness >= 0 && objective.smoothness <= 1e3, S, "objective.smoothness", objective.smoothness, "[0, 1e3] s^2");
  require_option(objective.peak_effort_weight >= 0 && objective.peak_effort_weight < 1e6, S, "objective.peak_effort_weight",
                 objective.peak_effort_weight, "[0, 1e6)");
  require_option(refine.max_iterations >= 0 && refine.max_iterations <= 100, S, "refine.max_iterations", refine.max_iterations, "[0, 100]");
  try {
    solver.validate();
  } catch (const InvalidOption& e) {
    throw InvalidOption(S, "solver." + e.field, e.value, e.range);
  }
}

CollocationResult collocate_swing_up(const SwingUpProblem& p, const Samples6& guess, const CollocationOptions& o) {
  o.validate();
  require_option(o.rate_hz * p.ts_max <= collocation::kMaxSamples, "CollocationOptions", "rate_hz", o.rate_hz,
                 "at most " + std::to_string(static_cast<long>(collocation::kMaxSamples / p.ts_max)) + " Hz: " +
                     std::to_string(static_cast<long>(collocation::kMaxSamples)) + " samples over t_s <= " + std::to_string(p.ts_max) + " s");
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
    collocation::SolveOptions snapped = collocation::with_objective_scaling(o.solver, o.objective.kind);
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
