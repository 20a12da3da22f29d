#pragma once
// A torque-limited swing-up of a chain (docs/plants.md, 'Swing-up'): direct multiple
// shooting on the control grid (multiple_shooting.hpp) over the chain's dynamics with
// the one actuated joint's torque as the input, t_s free in a window and then snapped to
// whole samples, every sample re-integrated by ARKODE (Fehlberg 7(8)) as the check.
#include "swingup/model/chain_config.hpp"
#include "swingup/numerics/integrator.hpp"
#include "swingup/optimisation/collocation_types.hpp"
#include "swingup/trajectory/samples.hpp"

namespace swingup {

/// One set of defaults; validate() names the field, its value and the range.
struct ChainCollocationOptions {
  double rate_hz = 500.0;    ///< the control grid (2 ms, DFKI's); the nominal holds each torque one sample
  int steps = 4;             ///< RK4 steps per sample (the snapped re-solve's: the nominal's)
  int free_steps = 1;        ///< the free-time solve's, per fine sample (docs/collocation.md, 'Solve time')
  /// The free-time solve's grid is this many times coarser (its samples hold the torque
  /// coarse x 1 / rate_hz, its RK4 steps stay free_steps per fine sample); the snapped
  /// solve at rate_hz starts from it regridded (docs/plants.md, 'Swing-up'). 1: one grid.
  int coarse = 4;
  int segment = 10;          ///< samples per shooting segment and torque knot interval
  double torque_limit = -1;  ///< [N m] on the actuated joint; < 0: the case's
  unsigned long long seed = 0;
  /// [N m]: amplitude of the seeded smooth torque added to the guess. Not 0: from the
  /// straight-line guess alone the acrobot's solve failed on every try (docs/plants.md).
  double guess_noise = 0.5;
  double max_defect = 1e-6;  ///< the re-integration check's bound
  /// Restarts: a free solve that fails is tried again from the guess of seed + a with at
  /// least restart_noise of seeded torque (a = 1 .. attempts - 1), each capped at
  /// solver.max_iterations (docs/plants.md, 'Swing-up').
  int attempts = 4;
  double restart_noise = 0.5;  ///< [N m]
  collocation::ObjectiveOptions objective;
  collocation::SolveOptions solver;  ///< max_seconds, tolerances, progress
  IntegratorOptions verify{1e-12, 1e-12, ErkMethod::Fehlberg78, 10000000};
  void validate() const;
};

template <int N>
struct ChainCollocationResult {
  collocation::SolveReport solve;  ///< the snapped re-solve's (iterations, seconds: both solves')
  double T_free = 0;               ///< the free-time solve's swing-up time, before the snap
  int attempts = 0;                ///< free solves tried (1: the first converged)
  Samples<2 * N> samples;
  double max_defect = 0;           ///< largest |ARKODE(x_k, u_k, h) - x_k+1|, any component
  int worst_sample = -1;
  double peak_torque = 0;
  double seconds = 0;
};

/// Throws std::invalid_argument if the plant does not have exactly one actuated joint
/// (the transcription's input is a scalar).
template <class Plant>
ChainCollocationResult<Plant::kDof> collocate_chain(const Plant& c, const ChainCase& cs, const ChainCollocationOptions& o);

/// The re-integration check alone.
template <class Plant>
void check_chain_samples(const Plant& c, int joint, const IntegratorOptions& verify, ChainCollocationResult<Plant::kDof>& r);

}  // namespace swingup
