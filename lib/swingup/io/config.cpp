#include "swingup/io/config.hpp"

#include <unistd.h>

#include "swingup/model/chain_config.hpp"

#include "swingup/io/params_json.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <fstream>

#include "swingup/io/nominal_file.hpp"
#include "swingup/io/sensing_config.hpp"

namespace swingup {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
// Integer keys whose ranges an options struct's validate() gives are read within an int's.
constexpr long kIntMin = -2147483647L, kIntMax = 2147483647L;

// An options struct's validate(), its InvalidOption as the ConfigError of the key that set
// the field: `key` maps a field to its key under `table`.
template <class Check, class Key>
void checked(const std::string& file, const std::string& table, const Check& check, const Key& key) {
  try {
    check();
  } catch (const InvalidOption& e) {
    throw ConfigError(file, table + "." + key(e.field), e.problem());
  }
}


PlantParams parse_plant(TableReader t) {
  PlantParams p;
  p.m = t.vec3("m", Range::positive());
  p.L = t.vec3("L", Range::positive());
  p.l = t.vec3("l", Range::positive());
  p.J = t.vec3("J", Range::non_negative());
  p.g = t.number_or("g", 9.8, Range::non_negative());
  for (int i = 0; i < 3; ++i)
    if (p.l(i) > p.L(i))
      t.fail("l[" + std::to_string(i) + "]", "= " + std::to_string(p.l(i)) +
                                               " exceeds the link length L[" + std::to_string(i) +
                                               "]; allowed: (0, L[i]]");
  t.finish();
  return p;
}

IntegratorOptions parse_integrator(TableReader& t) {
  IntegratorOptions o;
  o.method = t.enum_or("method", o.method, kErkMethodNames);  // ranges: IntegratorOptions::validate (parse_integrators)
  o.rtol = t.number_or("rtol", o.rtol, Range::any());
  o.atol = t.number_or("atol", o.atol, Range::any());
  o.max_steps = t.integer_or("max_steps", o.max_steps, 0, 1L << 40);
  return o;
}
}  // namespace

TrajectoryParams parse_trajectory(TableReader& t) {
  TrajectoryParams p;
  p.n_gauss = static_cast<int>(t.integer_or("gaussians", kPaperGaussians, 1, kMaxGaussians));
  double v[3 * kMaxGaussians + 2];
  for (int i = 0; i < p.size(); ++i) v[i] = t.number(param_name(i, p.n_gauss), trajectory_param_range(i, p.n_gauss));
  p = unpack(v, p.n_gauss);
  // Terminal correction (beyond the paper): written by `optimize` when its
  // terminal-correction stage ran; absent for eq. (6) as printed.
  if (t.has("correction")) {
    // An empty list says "none": a config that includes a corrected case can drop it.
    const std::vector<double> c = t.number_list("correction", correction_range());
    if (c.size() > static_cast<size_t>(kMaxCorrectionTerms))
      t.fail("correction", "has " + std::to_string(c.size()) + " entries; allowed: 0 to " +
                               std::to_string(kMaxCorrectionTerms) + " numbers");
    p.correction.terms = static_cast<int>(c.size());
    for (size_t j = 0; j < c.size(); ++j) p.correction.c[j] = c[j];
  }
  p.correction.power = static_cast<int>(t.integer_or("correction_power", 4, 2, 16));
  return p;
}

namespace {
void parse_case(TableReader t, Config& c) {
  c.name = t.name_or("name", "");
  const Eigen::Vector3d q0 = t.angles3("initial_q");
  const Eigen::Vector3d dq0 = t.vec3("initial_dq", Range::closed(0.0, 0.0));  // eq. (6) starts at rest
  c.problem.x0 << q0, dq0;
  c.problem.q_target = t.angles3("target_q");
  for (int i = 0; i < 3; ++i) {
    const double n = c.problem.q_target(i) / kTwoPi;
    if (std::abs(n - std::nearbyint(n)) > 1e-9)
      t.fail("target_q[" + std::to_string(i) + "]",
             "is not an upright equilibrium; allowed: multiples of 2 pi (e.g. \"-2pi\", 0, \"6pi\")");
  }
  const auto iv = t.numbers("ts_interval", 2, Range::open_closed(0.0, 100.0));
  if (!(iv[0] < iv[1]))
    t.fail("ts_interval", "= [" + std::to_string(iv[0]) + ", " + std::to_string(iv[1]) +
                              "] is reversed or empty; allowed: [lo, hi] with 0 < lo < hi <= 100");
  c.problem.ts_min = iv[0];
  c.problem.ts_max = iv[1];
  t.finish();
}

void parse_integrators(TableReader t, Config& c) {
  c.integrator = parse_integrator(t);
  c.verify_integrator = c.integrator;
  c.verify_integrator.rtol = t.number_or("verify_rtol", 1e-12, Range::any());
  c.verify_integrator.atol = t.number_or("verify_atol", 1e-12, Range::any());
  c.verify_integrator.method = ErkMethod::Fehlberg78;  // an independent, higher-order check
  c.verify_integrator.reference = true;                // with ARKODE (integrator.hpp says why)
  checked(t.file(), "integrator", [&] { c.integrator.validate(); }, [](const std::string& f) { return f; });
  checked(t.file(), "integrator", [&] { c.verify_integrator.validate(); }, [](const std::string& f) { return "verify_" + f; });
  t.finish();
}

void parse_ide(TableReader& t, IdeOptions& o) {  // Algorithm 1
  // The defaults are IdeOptions', the ranges its validate() (check_optimizer).
  o.np = static_cast<int>(t.integer_or("np", o.np, kIntMin, kIntMax));
  o.gmax = static_cast<int>(t.integer_or("gmax", o.gmax, kIntMin, kIntMax));
  o.F0 = t.number_or("F0", o.F0, Range::any());
  o.cr0 = t.number_or("cr0", o.cr0, Range::any());
  o.elite_fraction = t.number_or("elite_fraction", o.elite_fraction, Range::any());
  o.reset_period = static_cast<int>(t.integer_or("reset_period", o.reset_period, kIntMin, kIntMax));
  o.reset_fraction = t.number_or("reset_fraction", o.reset_fraction, Range::any());
  o.target = t.number_or("target", o.target, Range::any());
  o.mutation = t.enum_or("mutation", o.mutation, kMutationNames);
}

void parse_search_space(TableReader& t, OptimizerOptions& o) {
  o.n_gauss = static_cast<int>(t.integer_or("gaussians", o.n_gauss, kIntMin, kIntMax));
  for (auto [key, field] : {std::pair<const char*, double*>{"A_max", &o.bounds.A_max}, {"s_min", &o.bounds.s_min},
                            {"s_max", &o.bounds.s_max}, {"k_min", &o.bounds.k_min}, {"k_max", &o.bounds.k_max}})
    *field = t.number_or(key, *field, Range::any());
}

void parse_hybrid(TableReader& t, OptimizerOptions& o) {
  for (auto [key, field] : {std::pair<const char*, int*>{"hybrid_generations", &o.hybrid_generations},
                            {"polish_candidates", &o.polish_candidates}, {"restarts", &o.restarts},
                            {"shooting_segments", &o.shooting_segments}, {"robust_plants", &o.robust_plants},
                            {"lm_iterations", &o.lm.max_iterations}})
    *field = static_cast<int>(t.integer_or(key, *field, kIntMin, kIntMax));
  o.robust_mass = t.number_or("robust_mass", o.robust_mass, Range::any());
  o.robust_inertia = t.number_or("robust_inertia", o.robust_inertia, Range::any());
  o.robust_seed = static_cast<std::uint64_t>(t.integer_or("robust_seed", static_cast<long>(o.robust_seed), 0, 1L << 62));
  o.max_seconds = t.number_or("max_seconds", o.max_seconds, Range::any());
}

void parse_correction_stage(TableReader& t, OptimizerOptions& o) {
  o.correction_terms = static_cast<int>(t.integer_or("correction_terms", o.correction_terms, kIntMin, kIntMax));
  if (t.has("correction_powers")) {
    o.correction_powers.clear();
    for (double m : t.number_list("correction_powers", Range::closed(2, 16))) {
      if (m != std::floor(m)) t.fail("correction_powers", "has a non-integer entry; allowed: integers 2 to 16");
      o.correction_powers.push_back(static_cast<int>(m));
    }
  }
  o.correction_candidates = static_cast<int>(t.integer_or("correction_candidates", o.correction_candidates, kIntMin, kIntMax));
  o.correction_iterations = static_cast<int>(t.integer_or("correction_iterations", o.correction_iterations, kIntMin, kIntMax));
  o.correction_rtol = t.number_or("correction_rtol", o.correction_rtol, Range::any());
}

void parse_optimizer(TableReader t, OptimizerOptions& o) {
  o.mode = t.enum_or("mode", o.mode, kOptimizerModeNames);
  parse_ide(t, o.ide);
  parse_search_space(t, o);
  parse_hybrid(t, o);
  parse_correction_stage(t, o);
  checked(t.file(), "optimizer", [&] { o.validate(); }, [](const std::string& f) {
    if (f.rfind("ide.", 0) == 0) return f.substr(4);
    if (f.rfind("bounds.", 0) == 0) return f.substr(7);
    return f == "lm.max_iterations" ? std::string("lm_iterations") : f == "n_gauss" ? std::string("gaussians") : f;
  });
  t.finish();
}

// [simulation] integrator, steps_per_sample, rtol, atol: the fast path by default
// (docs/performance.md, 'The fast closed-loop path'); a continuous controller has no
// samples to step between, so it runs on the reference integrator only.
void parse_plant_integrator(TableReader& t, ClosedLoopOptions& cl) {
  const PlantIntegrator def = cl.rate_hz > 0 ? PlantIntegrator::Fixed : PlantIntegrator::Reference;
  cl.plant_integrator = t.enum_or("integrator", def, kPlantIntegratorNames);
  if (cl.plant_integrator == PlantIntegrator::Fixed && cl.rate_hz <= 0)
    t.fail("integrator", "= \"fixed\" steps between control samples, but rate_hz = 0 (continuous); allowed: \"reference\"");
  // Ranges: ClosedLoopOptions::validate (check_closed_loop below); the defaults are the struct's.
  cl.steps_per_sample = static_cast<int>(t.integer_or("steps_per_sample", cl.steps_per_sample, -1000000, 1000000));
  cl.balance_steps_per_sample = static_cast<int>(t.integer_or("balance_steps_per_sample", cl.balance_steps_per_sample, -1000000, 1000000));
  cl.integrator.rtol = t.number_or("rtol", cl.integrator.rtol, Range::any());
  cl.integrator.atol = t.number_or("atol", cl.integrator.atol, Range::any());
}

// [simulation]: which registered controllers fill the pipeline, and how a trial runs.
void parse_simulation(TableReader t, PipelineSpec& p, ClosedLoopOptions& cl) {
  p.swing_up = t.choice_or("controller", p.swing_up, controller_names(kSwingUp));
  p.balance = t.choice_or("balance", p.balance, controller_names(kBalance));
  p.rule = t.enum_or("switch", p.rule, kSwitchRuleNames);
  // Ranges: ClosedLoopOptions::validate (check_closed_loop below); the defaults are the struct's.
  cl.rate_hz = t.number_or("rate_hz", cl.rate_hz, Range::any());
  cl.t_after = t.number_or("t_after", cl.t_after, Range::any());
  if (t.has("torque_limit"))  // saturation is the actuator's physics (docs/controllers.md, 'The actuator')
    t.fail("torque_limit", "has moved to [actuator] torque_limit; remove it from [simulation]");
  for (auto [key, field] : {std::pair<const char*, double*>{"region_q", &cl.region_q}, {"region_dq", &cl.region_dq},
                            {"success_tolerance", &cl.success_tolerance}, {"success_window", &cl.success_window},
                            {"success_tolerance_dq", &cl.success_tolerance_dq}, {"fluctuation_window", &cl.fluctuation_window},
                            {"recovery_threshold", &cl.recovery_threshold}, {"divergence_limit", &cl.divergence_limit}})
    *field = t.number_or(key, *field, Range::any());
  if (!(cl.rate_hz >= 0)) t.fail("rate_hz", "= " + std::to_string(cl.rate_hz) + "; allowed: [0, 1e7] Hz (0: continuous)");
  if (cl.rate_hz == 0)
    for (auto [key, name] : {std::pair<const char*, const std::string&>{"controller", p.swing_up}, {"balance", p.balance}})
      if (controller_keeps_state(name))
        t.fail(key, "= \"" + name + "\" keeps a per-run state, updated once per control sample; allowed with rate_hz = 0 "
                    "(continuous): a controller without one (" + join_names(stateless_controllers(key == std::string("controller") ? kSwingUp : kBalance), ", ") + ")");
  parse_plant_integrator(t, cl);
  t.finish();
}

// ClosedLoopOptions::validate, its InvalidOption as the ConfigError of the key that set
// the field: [simulation] and [actuator] name theirs as the struct does.
void check_closed_loop(const std::string& file, const ClosedLoopOptions& cl) {
  try {
    cl.validate();
  } catch (const InvalidOption& e) {
    const std::string& f = e.field;
    const std::string key = f.rfind("actuator.", 0) == 0 ? f
                            : f.rfind("integrator.", 0) == 0 ? "simulation." + f.substr(11)
                                                             : "simulation." + f;
    throw ConfigError(file, key, e.problem());
  }
}

// [actuator]: required, so that every case says what its drive can deliver.
ActuatorParams parse_actuator(TableReader t) {
  ActuatorParams a;
  a.torque_limit = t.number("torque_limit", Range::any());  // ranges: ClosedLoopOptions::validate
  a.rate_limit = t.number_or("rate_limit", a.rate_limit, Range::any());
  t.finish();
  return a;
}

std::vector<StepDisturbance> parse_disturbances(TableReader& root) {
  std::vector<StepDisturbance> out;
  for (TableReader& t : root.array_of_tables("disturbance")) {
    StepDisturbance d;
    d.joint = static_cast<int>(t.integer("joint", 1, 3)) - 1;
    d.amplitude = t.number("amplitude", Range::any());
    d.t_on = t.number("t_on", Range::non_negative());
    d.t_off = t.number("t_off", Range{d.t_on, 1e300, true, false});
    out.push_back(d);
    t.finish();
  }
  return out;
}
}  // namespace

namespace {
// [trajectory] nominal, relative to the config file that writes it; the file must be this
// case's (checked by check_nominal_fits once [actuator] is read).
NominalFile parse_nominal(TableReader& t, Config& c) {
  c.nominal_path = t.path_or("nominal", "");
  if (c.nominal_path.empty()) t.fail("nominal", "is empty; expected a nominal file's name");
  if (::access(c.nominal_path.c_str(), R_OK) != 0) t.fail("nominal", "names '" + c.nominal_path + "', which cannot be opened");
  return read_nominal_file(c.nominal_path);
}
}  // namespace
void check_trial_length(const std::string& file, const std::string& key, double rate_hz, double ts, double t_after) {
  const double samples = rate_hz * (ts + t_after);
  if (samples > kMaxSamplesPerTrial)
    throw ConfigError(file, key, "= " + std::to_string(rate_hz) + " Hz over t_s + t_after = " + std::to_string(ts + t_after) +
                                     " s is " + std::to_string(samples) +
                                     " control samples per trial; allowed: rate_hz x (t_s + t_after) <= 1e6");
}

// [sensing] (docs/sensing.md): optional; absent, the controllers read the true state.
SensingParams parse_sensing(TableReader& t, const ClosedLoopOptions& cl) {
  return read_sensing<3>(t, cl.rate_hz, "[simulation] rate_hz");
}

Config load_config(const std::string& path) {
  refuse_plant_file(path, "a case config of the APP (the paper's stages fly the APP only)");
  TomlDocument doc(path);
  TableReader root = doc.root();
  Config c;
  NominalFile nominal;
  c.path = root.file();
  parse_case(root.table("case"), c);
  c.problem.plant = parse_plant(root.table("plant"));
  parse_integrators(root.table("integrator", true), c);
  {
    TableReader t = root.table("trajectory");
    c.trajectory = parse_trajectory(t);
    if (t.has("nominal")) nominal = parse_nominal(t, c);
    t.finish();
  }
  parse_optimizer(root.table("optimizer", true), c.optimizer);
  parse_simulation(root.table("simulation", true), c.pipeline, c.closed_loop);
  c.closed_loop.actuator = parse_actuator(root.table("actuator"));
  if (!c.nominal_path.empty()) {
    check_nominal_fits(nominal.samples, nominal.meta, nominal_case(c), c.nominal_path);
    c.nominal = std::make_shared<const NominalTrajectory>(nominal_from_samples(coefficients(c.problem.plant), nominal.samples));
  }
  check_closed_loop(c.path, c.closed_loop);
  c.controllers = read_controller_tables(root);
  c.closed_loop.disturbances = parse_disturbances(root);
  {
    TableReader t = root.table("sensing", true);
    c.sensing = parse_sensing(t, c.closed_loop);
  }
  root.finish();
  check_trial_length(c.path, "simulation.rate_hz", c.closed_loop.rate_hz, c.nominal ? c.nominal->ts : c.trajectory.ts,
                     c.closed_loop.t_after);
  return c;
}

NominalCase nominal_case(const Config& c) {
  return {c.problem.x0, c.problem.target(), c.problem.ts_min, c.problem.ts_max, c.closed_loop.actuator.torque_limit};
}

SwingUpReference reference_of(const Config& c, const TrajectoryParams& traj) {
  return {ActiveTrajectory{traj, c.problem.x0(0), c.problem.q_target(0)}, c.nominal, nullptr};
}

Pipeline design_pipeline(const Config& c, const PipelineSpec& spec, const TrajectoryParams& traj) {
  const SwingUpReference ref = reference_tabulated(reference_of(c, traj), c.closed_loop.rate_hz);
  Pipeline p = design_pipeline(spec, DesignContext{c.problem.plant, c.problem, ref}, c.controllers, c.closed_loop.integrator);
  p.estimator = design_estimator(c.sensing, coefficients(c.problem.plant), p.x_star, c.closed_loop.rate_hz,
                                 c.closed_loop.actuator.torque_limit);
  return p;
}

}  // namespace swingup
