// Candidate fixed-step integrators for the closed loop's fast path, against the
// arithmetic limit (docs/performance.md, 'The fast closed-loop path'): one control
// sample (1 ms, constant torque) of the full plant, n steps of the classical
// 4th-order Runge-Kutta method, so every candidate does the same 4 n right-hand sides.
//   BM_Stepper_RhsOnly      the 4 n right-hand sides alone: the limit
//   BM_Stepper_Rk4          numerics/rk4.hpp (fixed-size Eigen, the project's own)
//   BM_Stepper_Odeint       Boost.Odeint runge_kutta4 on a fixed-size Eigen state
//   BM_Stepper_ArkodeFixed  SUNDIALS ARKODE ERKStep in fixed-step mode, the RK4 table
#include <arkode/arkode_erkstep.h>
#include <benchmark/benchmark.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <boost/numeric/odeint/algebra/vector_space_algebra.hpp>
#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "bench_common.hpp"
#include "swingup/io/config.hpp"
#include "swingup/model/model.hpp"
#include "swingup/numerics/rk4.hpp"

using namespace swingup;

namespace {
constexpr double kSample = 1e-3;  // one control period at 1 kHz
constexpr double kTau = 3.0;      // a torque held over the sample

struct Plant {
  PlantCoefficients c;
  Vec6 derivative(const Vec6& x, double u) const { return state_derivative(c, x, u, Vec3::Zero()); }
};
const Plant& plant() {
  static const Plant p{coefficients(bench::case2().problem.plant)};
  return p;
}
// A swing-up-like state: links moving fast, away from any equilibrium.
Vec6 start_state() { return (Vec6() << 0.3, 1.2, -0.8, 4.0, -12.0, 20.0).finished(); }
}  // namespace

static void BM_Stepper_RhsOnly(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Plant& f = plant();
  Vec6 x = start_state();
  for (auto _ : st) {
    Vec6 acc = Vec6::Zero();
    for (int i = 0; i < 4 * n; ++i) {
      acc += f.derivative(x, kTau);
      x(5) += 1e-12;  // keep the calls from being hoisted
    }
    benchmark::DoNotOptimize(acc);
  }
  st.counters["rhs"] = 4.0 * n;
}
BENCHMARK(BM_Stepper_RhsOnly)->Arg(1)->Arg(2)->Arg(4);

static void BM_Stepper_Rk4(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const Plant& f = plant();
  for (auto _ : st) {
    Vec6 x = start_state();
    rk4::integrate<6>(f, x, kTau, kSample / n, n);
    benchmark::DoNotOptimize(x);
  }
  st.counters["rhs"] = 4.0 * n;
}
BENCHMARK(BM_Stepper_Rk4)->Arg(1)->Arg(2)->Arg(4);

static void BM_Stepper_Odeint(benchmark::State& st) {
  namespace odeint = boost::numeric::odeint;
  const int n = static_cast<int>(st.range(0));
  const Plant& f = plant();
  odeint::runge_kutta4<Vec6, double, Vec6, double, odeint::vector_space_algebra> stepper;
  const auto rhs = [&](const Vec6& x, Vec6& dx, double) { dx = f.derivative(x, kTau); };
  for (auto _ : st) {
    Vec6 x = start_state();
    for (int i = 0; i < n; ++i) stepper.do_step(rhs, x, i * kSample / n, kSample / n);
    benchmark::DoNotOptimize(x);
  }
  st.counters["rhs"] = 4.0 * n;
}
BENCHMARK(BM_Stepper_Odeint)->Arg(1)->Arg(2)->Arg(4);

namespace {
int arkode_rhs(realtype, N_Vector y, N_Vector dy, void*) {
  const Eigen::Map<const Vec6> x(N_VGetArrayPointer(y));
  Eigen::Map<Vec6>(N_VGetArrayPointer(dy)) = plant().derivative(x, kTau);
  return 0;
}
}  // namespace

// ARKODE has no classical RK4 table of its own: it is given as a custom Butcher table,
// and each sample is a Reset (no step history to discard at a fixed step) and n single
// steps (ARK_ONE_STEP: a stop time makes ARKODE shorten the last fixed step and add one).
static void BM_Stepper_ArkodeFixed(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(6, ctx);
  N_VEnableFusedOps_Serial(y, SUNTRUE);
  Eigen::Map<Vec6>(N_VGetArrayPointer(y)) = start_state();
  void* mem = ERKStepCreate(arkode_rhs, 0.0, y, ctx);
  const double c[4] = {0, 0.5, 0.5, 1}, b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
  const double A[16] = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1, 0};
  ARKodeButcherTable table = ARKodeButcherTable_Create(4, 4, 0, const_cast<double*>(c), const_cast<double*>(A),
                                                       const_cast<double*>(b), nullptr);
  ERKStepSetTable(mem, table);
  ERKStepSetFixedStep(mem, kSample / n);
  ERKStepSetMaxNumSteps(mem, 100);
  for (auto _ : st) {
    Eigen::Map<Vec6>(N_VGetArrayPointer(y)) = start_state();
    ERKStepReset(mem, 0.0, y);
    double t = 0;
    for (int i = 0; i < n; ++i) ERKStepEvolve(mem, kSample, y, &t, ARK_ONE_STEP);  // exactly the n fixed steps
    benchmark::DoNotOptimize(N_VGetArrayPointer(y)[0]);
  }
  long evals = 0;
  ERKStepGetNumRhsEvals(mem, &evals);
  // The same tableau should give the same numbers up to rounding; recorded, since with
  // n > 1 ARKODE reuses a stage across steps (4 n - (n - 1) right-hand sides) and differs.
  Vec6 x = start_state();
  rk4::integrate<6>(plant(), x, kTau, kSample / n, n);
  st.counters["max_diff_vs_rk4"] = (Eigen::Map<const Vec6>(N_VGetArrayPointer(y)) - x).cwiseAbs().maxCoeff();
  st.counters["rhs"] = static_cast<double>(evals) / static_cast<double>(st.iterations() + 1);
  ARKodeButcherTable_Free(table);
  ERKStepFree(&mem);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}
BENCHMARK(BM_Stepper_ArkodeFixed)->Arg(1)->Arg(2)->Arg(4);
