#pragma once
// Thin RAII wrapper around SUNDIALS ARKODE's explicit Runge-Kutta stepper (ERKStep).
//
// Why ARKODE/ERKStep and not CVODE: every ODE in swingup (the passive prediction of
// eq. 10, the closed loop) is non-stiff, smooth between known events, and short. An
// embedded explicit RK pair needs no Jacobian or linear solver, costs the fewest
// right-hand sides per digit at these tolerances, and restarts at full order after
// every controller sample or discontinuity, where CVODE's multistep methods would
// restart at order 1. One instance is one workspace: create it once per thread and
// reuse it (reset() does not allocate).
#include <string>

#include "swingup/enum_names.hpp"

namespace swingup {

enum class ErkMethod {
  DormandPrince45,  ///< ARKODE_DORMAND_PRINCE_7_4_5, order 5(4), FSAL
  Verner65,         ///< ARKODE_VERNER_8_5_6, order 6(5)
  Fehlberg78,       ///< ARKODE_FEHLBERG_13_7_8, order 8(7)
};
/// Names used in configs.
inline constexpr Named<ErkMethod> kErkMethodNames[] = {
    {ErkMethod::DormandPrince45, "dopri5"}, {ErkMethod::Verner65, "verner6"}, {ErkMethod::Fehlberg78, "fehlberg8"}};
inline const char* to_string(ErkMethod m) { return name_of(kErkMethodNames, m); }

/// Small value-type options (Drake's IntegratorBase habits).
struct IntegratorOptions {
  double rtol = 1e-8;
  double atol = 1e-8;
  ErkMethod method = ErkMethod::DormandPrince45;
  long max_steps = 500000;  ///< per advance() call
  /// For the eq. (10) prediction: integrate with ARKODE (ErkSolver) instead of FixedErk.
  /// The verify path sets it (config.cpp): its f is the converged value every printed
  /// and verified f is, and FixedErk's Fehlberg 7(8) at 1e-12 is not converged there
  /// (docs/performance.md, 'The objective'). Integrators other than the prediction's
  /// are ARKODE's anyway.
  bool reference = false;
  /// Throws InvalidOption naming the field, its value and range; ErkSolver calls it.
  void validate() const;
};

/// Right-hand side dy = f(t, y). Return 0 on success, non-zero to abort the step
/// (for instance on a non-finite value).
using RhsCallback = int (*)(double t, const double* y, double* dy, void* user);

struct RhsBinding {
  RhsCallback fn;
  void* user;
};

class ErkSolver {
 public:
  ErkSolver(int n, const IntegratorOptions& opt, RhsCallback rhs, void* user);
  ~ErkSolver();
  ErkSolver(const ErkSolver&) = delete;
  ErkSolver& operator=(const ErkSolver&) = delete;
  ErkSolver(ErkSolver&& other) noexcept;
  ErkSolver& operator=(ErkSolver&&) = delete;

  /// Restart from (t0, y0): discards step history, as at a discontinuity. A positive
  /// h0 is the first step to try (skipping ARKODE's estimate, which costs right-hand
  /// sides); the error test still accepts or shrinks it.
  void reset(double t0, const double* y0, double h0 = 0.0);
  /// Integrate to exactly t_end (a stop time, no interpolation). Writes y(t_end).
  /// Returns 0 on success, otherwise the ARKODE error flag (negative).
  int advance(double t_end, double* y);
  /// Changes the user pointer handed to the right-hand side.
  void set_user(void* user) { binding_.user = user; }

  long rhs_evaluations() const;
  int size() const { return n_; }
  const IntegratorOptions& options() const { return opt_; }

 private:
  int n_;
  IntegratorOptions opt_;
  RhsBinding binding_;  // ARKODE's user data points here
  void* ctx_ = nullptr;   // SUNContext
  void* y_ = nullptr;     // N_Vector
  void* mem_ = nullptr;   // ERKStep memory
};

/// Human-readable text for an ARKODE return flag.
std::string integrator_error(int flag);

}  // namespace swingup
