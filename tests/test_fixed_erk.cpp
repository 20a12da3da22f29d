// FixedErk (fixed_erk.hpp), the objective's integrator: against known solutions, its
// orders, and against ARKODE's ErkSolver on the eq. (10) prediction.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "swingup/io/config.hpp"
#include "swingup/optimisation/switching_cost.hpp"
#include "swingup/numerics/fixed_erk.hpp"
#include "test_util.hpp"

using namespace swingup;

namespace {
constexpr ErkMethod kMethods[] = {ErkMethod::DormandPrince45, ErkMethod::Verner65, ErkMethod::Fehlberg78};
using State2 = std::array<double, 2>;

// y'' = -y, y(0) = 1, y'(0) = 0: y(t) = cos t.
bool oscillator(double, const State2& y, State2& dy) {
  dy = {y[1], -y[0]};
  return true;
}
int oscillator_c(double t, const double* y, double* dy, void*) {
  State2 in{y[0], y[1]}, out;
  oscillator(t, in, out);
  dy[0] = out[0], dy[1] = out[1];
  return 0;
}
IntegratorOptions options(ErkMethod m, double tol) {
  IntegratorOptions o;
  o.method = m;
  o.rtol = o.atol = tol;
  return o;
}
// Global error at t = 10 of the oscillator at tolerance tol.
double oscillator_error(ErkMethod m, double tol) {
  FixedErk<2> s(options(m, tol));
  State2 y{1.0, 0.0};
  REQUIRE(s.integrate(oscillator, 0.0, y, 10.0) == 0);
  return std::hypot(y[0] - std::cos(10.0), y[1] + std::sin(10.0));
}
Config case_config(int n) { return load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case" + std::to_string(n) + ".toml"); }
using swingup::test::paper_vector_32;
// The eq. (10) end state with ARKODE's ErkSolver: the reference FixedErk replaced.
struct ArkodeEnd {
  Vec6 x;
  long rhs;
};
ArkodeEnd arkode_end(PassivePredictor& p, const TrajectoryParams& v, const IntegratorOptions& o) {
  p.predict(v, 0.0);  // sets the trajectory the right-hand side follows
  ErkSolver s(4, o, &PassivePredictor::rhs, &p);
  const Vec6& x0 = p.problem().x0;
  double y[4] = {x0(1), x0(2), x0(4), x0(5)};
  s.reset(0.0, y);
  REQUIRE(s.advance(v.ts, y) == 0);
  return {p.full_state(v.ts, y), s.rhs_evaluations()};
}
}  // namespace

TEST_CASE("FixedErk: the oscillator's known solution, and ARKODE's at the same tolerance", "[fixed_erk]") {
  for (ErkMethod m : kMethods) {
    INFO(to_string(m));
    CHECK(oscillator_error(m, 1e-12) < 1e-10);
    ErkSolver ark(2, options(m, 1e-12), oscillator_c, nullptr);
    double ya[2] = {1.0, 0.0};
    ark.reset(0.0, ya);
    REQUIRE(ark.advance(10.0, ya) == 0);
    FixedErk<2> s(options(m, 1e-12));
    State2 y{1.0, 0.0};
    REQUIRE(s.integrate(oscillator, 0.0, y, 10.0) == 0);
    // Up to ARKODE's own error (ARKODE's Verner 6(5) is 2e-9 off here: its error
    // estimate is optimistic, docs/paper-deviations.md, 'Integrator').
    const double ark_error = std::hypot(ya[0] - std::cos(10.0), ya[1] + std::sin(10.0));
    INFO("ARKODE's error " << ark_error);
    CHECK(ark_error < 1e-8);
    CHECK(std::hypot(y[0] - ya[0], y[1] - ya[1]) < ark_error + 1e-10);
  }
}

TEST_CASE("FixedErk: the error falls with the tolerance at each method's order", "[fixed_erk]") {
  // Tolerance proportionality: a local error per step of about tol gives a global
  // error that falls at least 10x per 100x in tol, and not below roundoff.
  for (ErkMethod m : kMethods) {
    INFO(to_string(m));
    const double e6 = oscillator_error(m, 1e-6), e8 = oscillator_error(m, 1e-8), e10 = oscillator_error(m, 1e-10);
    INFO("errors " << e6 << " " << e8 << " " << e10);
    CHECK(e6 < 1e-4);
    CHECK(e8 < e6 / 10);
    CHECK(e10 < e8 / 10);
  }
}

TEST_CASE("FixedErk: each tableau has its order (fixed steps, error ratio when halving h)", "[fixed_erk]") {
  // Steps of the method alone (no control): global error ~ h^q, so halving h divides it
  // by 2^q. Verner's table is built here from ARKODE's (fixed_erk.hpp), so this also
  // checks that construction.
  namespace ode = boost::numeric::odeint;
  auto global_error = [](auto stepper, int n) {
    State2 y{1.0, 0.0};
    const double h = 4.0 / n;
    for (int k = 0; k < n; ++k) stepper.do_step([](const State2& x, State2& dx, double t) { oscillator(t, x, dx); }, y, k * h, h);
    return std::hypot(y[0] - std::cos(4.0), y[1] + std::sin(4.0));
  };
  auto order = [&](auto stepper, int n) { return std::log2(global_error(stepper, n) / global_error(stepper, 2 * n)); };
  CHECK(order(detail::zeroed_stepper<ode::runge_kutta_dopri5<State2>>(), 40) == Approx(5.0).margin(0.3));
  CHECK(order(detail::make_verner65<2>(arkode_table(ErkMethod::Verner65), std::make_index_sequence<7>{}), 20) ==
        Approx(6.0).margin(0.3));
  CHECK(order(detail::zeroed_stepper<ode::runge_kutta_fehlberg78<State2>>(), 10) == Approx(8.0).margin(0.4));
}

TEST_CASE("FixedErk: failures come back as ARKODE's flags", "[fixed_erk]") {
  FixedErk<2> s(options(ErkMethod::DormandPrince45, 1e-8));
  State2 y{1.0, 0.0};
  CHECK(s.integrate(oscillator, 1.0, y, 1.0) == 0);  // an empty interval: nothing to do
  CHECK(s.rhs_evaluations() == 0);
  CHECK(y == State2{1.0, 0.0});
  auto blows_up = [](double t, const State2& x, State2& dx) {
    dx = {x[1], t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : -x[0]};
    return std::isfinite(dx[1]);
  };
  CHECK(s.integrate(blows_up, 0.0, y, 1.0) == erk_flag::kRhsFail);
  CHECK(integrator_error(erk_flag::kRhsFail) == "ARK_RHSFUNC_FAIL");
  IntegratorOptions few = options(ErkMethod::DormandPrince45, 1e-8);
  few.max_steps = 5;
  FixedErk<2> short_of_steps(few);
  y = {1.0, 0.0};
  CHECK(short_of_steps.integrate(oscillator, 0.0, y, 10.0) == erk_flag::kTooMuchWork);
}

TEST_CASE("The verify path is ARKODE's, and FixedErk converges to its f", "[fixed_erk][cost]") {
  // The verify path (the config's verify_integrator: Fehlberg 7(8) at 1e-12) runs on
  // ARKODE, so f_verified and evaluate's f are unchanged by FixedErk: bit-identical.
  // FixedErk's dopri5 at the same tolerance must converge to the same f: within 1e-6
  // relative on the paper's vector (32) (f = 110, the links tumbling) and on the smooth
  // vector; on the shipped vectors f is 4e-8 to 2e-5, a sum of end errors amplified up to
  // 1e4 by the unstable passive motion, and ARKODE's own f moves by up to 1e-8 between
  // 1e-12 and 1e-14 there (measured), so those are compared to 5e-8 absolute.
  for (int n : {1, 2, 3}) {
    const Config cfg = case_config(n);
    REQUIRE(cfg.verify_integrator.reference);
    PassivePredictor verify(cfg.problem, cfg.verify_integrator);
    IntegratorOptions tight = cfg.verify_integrator;
    tight.reference = false;
    tight.method = ErkMethod::DormandPrince45;
    PassivePredictor fixed(cfg.problem, tight);
    for (const TrajectoryParams& v : {cfg.trajectory, paper_vector_32(), swingup::test::smooth_vector()}) {
      const SwitchingCost cv = evaluate_switching_cost(verify, v), cf = evaluate_switching_cost(fixed, v);
      REQUIRE(cv.flag == 0);
      REQUIRE(cf.flag == 0);
      const Vec6 x_ark = arkode_end(verify, v, cfg.verify_integrator).x;
      CHECK(cv.x_ts == x_ark);
      const double f_ark = cost_to_target(x_ark, cfg.problem.q_target);
      INFO("case " << n << ": FixedErk's f " << cf.f << ", ARKODE's " << f_ark);
      CHECK(std::abs(cf.f - f_ark) <= std::max(1e-6 * f_ark, 5e-8));
    }
  }
}

TEST_CASE("The objective's right-hand sides at the working tolerance stay near ARKODE's", "[fixed_erk][cost]") {
  // Same method and rtol = atol = 1e-8; the max norm is at least as strict as ARKODE's
  // RMS norm, so a few more steps are expected (measured: 7,322 vs 7,060 on the paper's
  // vector with dopri5), but not many.
  const Config cfg = case_config(2);
  for (ErkMethod m : kMethods) {
    IntegratorOptions o = cfg.integrator;
    o.method = m;
    PassivePredictor p(cfg.problem, o);
    for (const TrajectoryParams& v : {cfg.trajectory, paper_vector_32()}) {
      const SwitchingCost c = evaluate_switching_cost(p, v);
      REQUIRE(c.flag == 0);
      const ArkodeEnd ark = arkode_end(p, v, o);
      INFO(to_string(m) << ": " << c.rhs_evals << " right-hand sides, ARKODE " << ark.rhs);
      CHECK(c.rhs_evals <= 1.25 * ark.rhs);
      CHECK(c.rhs_evals > 100);
    }
  }
}
