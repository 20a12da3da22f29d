#include "swingup/numerics/integrator.hpp"

#include "swingup/invalid_option.hpp"

#include <cstdio>  // arkode_butcher.h uses FILE without including it

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cstdlib>
#include <stdexcept>

#include "swingup/numerics/fixed_erk.hpp"

namespace swingup {

void IntegratorOptions::validate() const {
  const char* S = "IntegratorOptions";
  require_option(rtol >= 1e-14 && rtol <= 1e-2, S, "rtol", rtol, "[1e-14, 1e-2]");
  require_option(atol >= 1e-16 && atol <= 1e-2, S, "atol", atol, "[1e-16, 1e-2]");
  require_option(max_steps >= 100 && max_steps <= 100000000, S, "max_steps", static_cast<double>(max_steps), "[100, 1e8]");
}

namespace {
ARKODE_ERKTableID table_of(ErkMethod m) {
  switch (m) {
    case ErkMethod::DormandPrince45: return ARKODE_DORMAND_PRINCE_7_4_5;
    case ErkMethod::Verner65: return ARKODE_VERNER_8_5_6;
    case ErkMethod::Fehlberg78: return ARKODE_FEHLBERG_13_7_8;
  }
  return ARKODE_DORMAND_PRINCE_7_4_5;
}
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("ARKODE: ") + what + " failed: " + integrator_error(flag));
}

// ARKODE convention: 0 success, > 0 recoverable, < 0 unrecoverable. The callbacks
// return non-zero only for non-finite values, where a smaller step would not help.
int arkode_rhs(realtype t, N_Vector y, N_Vector dy, void* binding) {
  const auto* b = static_cast<const RhsBinding*>(binding);
  return b->fn(t, N_VGetArrayPointer(y), N_VGetArrayPointer(dy), b->user) == 0 ? 0 : -1;
}
// Failures are returned as flags and reported by the caller, who knows the context
// (an optimiser probing a wild vector should not flood the terminal).
void silent_error_handler(int, const char*, const char*, char*, void*) {}
}  // namespace

ErkSolver::ErkSolver(int n, const IntegratorOptions& opt, RhsCallback rhs, void* user)
    : n_(n), opt_(opt), binding_{rhs, user} {
  opt.validate();
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  ctx_ = ctx;
  N_Vector y = N_VNew_Serial(n, ctx);
  if (!y) throw std::runtime_error("ARKODE: N_VNew_Serial failed");
  y_ = y;
  N_VConst(0.0, y);
  N_VEnableFusedOps_Serial(y, SUNTRUE);  // one pass per stage combination, not one per term
  mem_ = ERKStepCreate(arkode_rhs, 0.0, y, ctx);
  if (!mem_) throw std::runtime_error("ARKODE: ERKStepCreate failed");
  check(ERKStepSetUserData(mem_, &binding_), "ERKStepSetUserData");
  check(ERKStepSStolerances(mem_, opt.rtol, opt.atol), "ERKStepSStolerances");
  check(ERKStepSetTableNum(mem_, table_of(opt.method)), "ERKStepSetTableNum");
  check(ERKStepSetMaxNumSteps(mem_, opt.max_steps), "ERKStepSetMaxNumSteps");
  check(ERKStepSetErrHandlerFn(mem_, silent_error_handler, nullptr), "ERKStepSetErrHandlerFn");
}

ErkSolver::ErkSolver(ErkSolver&& o) noexcept
    : n_(o.n_), opt_(o.opt_), binding_(o.binding_), ctx_(o.ctx_), y_(o.y_), mem_(o.mem_) {
  o.ctx_ = o.y_ = o.mem_ = nullptr;
  if (mem_) ERKStepSetUserData(mem_, &binding_);
}

ErkSolver::~ErkSolver() {
  if (mem_) ERKStepFree(&mem_);
  if (y_) N_VDestroy(static_cast<N_Vector>(y_));
  if (ctx_) {
    SUNContext ctx = static_cast<SUNContext>(ctx_);
    SUNContext_Free(&ctx);
  }
}

void ErkSolver::reset(double t0, const double* y0, double h0) {
  N_Vector y = static_cast<N_Vector>(y_);
  double* d = N_VGetArrayPointer(y);
  for (int i = 0; i < n_; ++i) d[i] = y0[i];
  // ReInit, not Reset: Reset keeps the step-size controller's history, so a result
  // would depend on what the workspace integrated before (and thus on thread
  // scheduling). ReInit reuses the allocated memory.
  check(ERKStepReInit(mem_, arkode_rhs, t0, y), "ERKStepReInit");
  check(ERKStepSetInitStep(mem_, h0 > 0 ? h0 : 0.0), "ERKStepSetInitStep");  // 0: estimate
}

int ErkSolver::advance(double t_end, double* yout) {
  N_Vector y = static_cast<N_Vector>(y_);
  int flag = ERKStepSetStopTime(mem_, t_end);
  if (flag < 0) return flag;
  double t = 0.0;
  flag = ERKStepEvolve(mem_, t_end, y, &t, ARK_NORMAL);
  const double* d = N_VGetArrayPointer(y);
  for (int i = 0; i < n_; ++i) yout[i] = d[i];
  return flag < 0 ? flag : 0;
}

long ErkSolver::rhs_evaluations() const {
  long n = 0;
  ERKStepGetNumRhsEvals(mem_, &n);
  return n;
}

// FixedErk reports its failures with ARKODE's flags.
static_assert(erk_flag::kTooMuchWork == ARK_TOO_MUCH_WORK && erk_flag::kErrFailure == ARK_ERR_FAILURE &&
              erk_flag::kRhsFail == ARK_RHSFUNC_FAIL);

ButcherTable arkode_table(ErkMethod m) {
  ARKodeButcherTable B = ARKodeButcherTable_LoadERK(table_of(m));
  if (!B) throw std::runtime_error("ARKODE: ARKodeButcherTable_LoadERK failed");
  ButcherTable t;
  t.q = B->q, t.p = B->p, t.stages = B->stages;
  for (int i = 0; i < t.stages; ++i) {
    for (int j = 0; j < t.stages; ++j) t.A[i][j] = B->A[i][j];
    t.b[i] = B->b[i], t.d[i] = B->d[i], t.c[i] = B->c[i];
  }
  ARKodeButcherTable_Free(B);
  return t;
}

std::string integrator_error(int flag) {
  char* name = ERKStepGetReturnFlagName(flag);  // malloc'd by SUNDIALS
  std::string s = name ? name : "unknown";
  std::free(name);
  return s;
}

}  // namespace swingup
