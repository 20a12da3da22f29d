// swingup collocate: a torque-limited swing-up by direct collocation (beyond the
// paper), verified by re-integration, written as a nominal file.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swingup/io/atomic_file.hpp"
#include "swingup/io/config.hpp"
#include "swingup/optimisation/collocation.hpp"

namespace swingup::cli {

namespace {
struct CollocateOptions {
  CommonOptions common;
  std::string out;
  double torque_limit = 186.0;
  int intervals = 200;
  double max_defect = 1e-6;
  double max_seconds = 600;
  bool keep_failed = false;
};

nlohmann::json nominal_json(const Config& cfg, const CollocateOptions& o, const CollocationResult& r) {
  const collocation::Knots<6>& k = r.knots;
  nlohmann::json j;
  j["kind"] = "swingup nominal";
  j["scheme"] = "hermite-simpson";
  j["interpolation"] = "torque: quadratic through knot, midpoint and knot of each interval; state: cubic Hermite "
                       "through the knot states and their derivatives";
  j["case"] = cfg.name;
  j["config"] = cfg.path;
  j["torque_limit"] = o.torque_limit;
  j["objective"] = "effort";
  j["effort"] = r.solve.objective;
  j["solver"] = {{"name", "ipopt"}, {"status", r.solve.status}, {"success", r.solve.success},
                 {"iterations", r.solve.iterations}, {"seconds", r.seconds},
                 {"max_transcription_defect", r.solve.max_defect}};
  j["check"] = {{"integrator", std::string(to_string(CollocationOptions{}.verify.method)) + " rtol 1e-12"},
                {"max_defect", r.check.max_defect}, {"worst_interval", r.check.worst_interval},
                {"terminal_error_l1", r.check.terminal_error_l1}, {"max_torque", r.check.max_torque}};
  j["ts"] = k.T;
  j["intervals"] = k.intervals();
  for (int i = 0; i <= k.intervals(); ++i) {
    j["t"].push_back(k.T * i / k.intervals());
    j["x"].push_back(std::vector<double>(k.x[i].data(), k.x[i].data() + 6));
  }
  j["tau"] = k.u;
  j["tau_mid"] = k.u_mid;
  return j;
}

int run_collocate(const CollocateOptions& o) {
  const Config cfg = load_config(o.common.config);
  CollocationOptions co;
  co.intervals = o.intervals;
  co.torque_limit = o.torque_limit;
  co.solver.max_seconds = o.max_seconds;
  const CollocationResult r =
      collocate_swing_up(cfg.problem, guess_from_trajectory(cfg.problem, cfg.trajectory, o.intervals), co);
  const bool verified = r.solve.success && r.check.max_defect <= o.max_defect;
  if (!o.common.quiet)
    std::printf("%s: Ipopt %s after %d iterations, %.1f s; t_s = %.4f s, effort %.6g N^2 m^2 s, max |tau1| %.4g N m\n"
                "  re-integrated: max interval defect %.3g (interval %d), open-loop terminal error %.3g (L1)\n",
                cfg.name.c_str(), r.solve.status.c_str(), r.solve.iterations, r.seconds, r.knots.T, r.solve.objective,
                r.check.max_torque, r.check.max_defect, r.check.worst_interval, r.check.terminal_error_l1);
  if (verified || o.keep_failed) write_file_atomically(o.out, nominal_json(cfg, o, r).dump(2) + "\n");
  if (!r.solve.success)
    throw std::runtime_error("collocation failed: Ipopt " + r.solve.status + ", smallest constraint violation " +
                             std::to_string(r.solve.max_defect) + (o.keep_failed ? "" : "; no nominal written"));
  if (!verified)
    throw std::runtime_error("the re-integrated defect " + std::to_string(r.check.max_defect) + " exceeds --max-defect " +
                             std::to_string(o.max_defect) + (o.keep_failed ? "" : "; no nominal written"));
  return 0;
}
}  // namespace

Runner register_collocate(CLI::App& app) {
  auto o = std::make_shared<CollocateOptions>();
  CLI::App* sub = app.add_subcommand(
      "collocate", "torque-limited swing-up by direct collocation (Hermite-Simpson, Ipopt), written as a nominal file");
  add_common_options(*sub, o->common);
  sub->add_option("--out", o->out, "nominal file (JSON) to write")->required();
  sub->add_option("--torque-limit", o->torque_limit, "|tau1| bound [N m] at every knot and midpoint; 0: none")
      ->check(CLI::Range(0.0, 1e5))->capture_default_str();
  sub->add_option("--intervals", o->intervals, "collocation intervals on [0, t_s]")
      ->check(CLI::Range(4, 100000))->capture_default_str();
  sub->add_option("--max-defect", o->max_defect, "refuse a nominal whose re-integrated interval defect exceeds this")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--max-seconds", o->max_seconds, "Ipopt's time limit [s]")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_flag("--keep-failed", o->keep_failed, "write the nominal even when the solve or the check fails");
  sub->footer("Starts from the config's [trajectory] (eq. 6 with its correction), t_s free in [case] ts_interval.\n"
              "Exit 1 with Ipopt's status when the problem is infeasible or the check fails; no file then.");
  return [o] { return run_collocate(*o); };
}

}  // namespace swingup::cli
