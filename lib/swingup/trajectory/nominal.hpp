#pragma once
// The nominal trajectory a swing-up follows, as the full state and the torque on a
// uniform grid: either eq. (6) on the active link with the passive links' eq. (10)
// prediction and the inverse-dynamics torque (make_nominal), or a nominal file's
// samples, the torque held over each sample (nominal_from_samples, docs/collocation.md).
// The TVLQR and the feedforward follow the full state; NFTSMC and SMC follow its q1
// through SwingUpReference.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "swingup/model/model.hpp"
#include "swingup/model/problem.hpp"
#include "swingup/numerics/integrator.hpp"
#include "swingup/trajectory/samples.hpp"
#include "swingup/trajectory/trajectory.hpp"

namespace swingup {

/// The nominal state and torque on a uniform grid, the state by cubic Hermite
/// interpolation through the grid states and their derivatives.
struct NominalTrajectory {
  double dt = 1e-3, ts = 0;
  std::vector<Vec6> x, dx;   ///< at the grid points; dx from the right where the torque jumps
  std::vector<Vec6> dx_end;  ///< derivative at the end of each interval (from the left); empty: dx
  std::vector<double> tau;
  bool held = false;  ///< false: torque linear between grid points; true: tau[i] held on [t_i, t_i+1)
  std::vector<double> tau_integral;  ///< integral of torque() from 0 to each grid point
  /// A robust nominal's own feedback gain per grid interval (empty: none; docs/collocation.md)
  std::vector<Eigen::Matrix<double, 1, 6>> feedback;
  Vec6 state(double t) const;
  Vec6 rate(double t) const;  ///< d state / dt of the interpolant
  double torque(double t) const;
  /// Mean of torque() over [t0, t1]: what a zero-order hold over that sample must apply
  /// for the plant to receive the nominal's impulse (torque(t0) if t1 <= t0).
  double mean_torque(double t0, double t1) const;
};

/// Index i <= n - 2 and fraction u of t on a uniform grid of n points from 0 (clamped).
void locate_on_grid(double t, double dt, size_t n, size_t& i, double& u);

/// Eq. (6) with the eq. (10) prediction on `nominal`, sampled every ~dt (the grid ends
/// exactly at t_s). Throws std::runtime_error if the prediction of eq. (10) fails.
NominalTrajectory make_nominal(const PlantCoefficients& nominal, const SwingUpProblem& problem,
                               const TrajectoryParams& traj, const IntegratorOptions& integ, double dt);

/// A nominal file's samples on the plant `nominal`: the grid is the samples', the torque
/// held, and the derivatives at both ends of each sample from its own torque.
NominalTrajectory nominal_from_samples(const PlantCoefficients& nominal, const Samples<6>& s);

/// Independent check of a nominal's samples (ARKODE at `verify`).
struct NominalCheck {
  double max_defect = NAN;         ///< max over samples of |x(t_k+1) - x_k+1|_inf, each from its own state
  int worst_sample = -1;
  double terminal_error_l1 = NAN;  ///< |x(t_s) - x*|_1 of the open-loop run from x0 through all samples
  double max_torque = NAN;         ///< max |tau1|
};

/// Re-integrates every sample of `s` on the plant `c` under its held torque, each from
/// its own state and, separately, all in one open-loop run from the first state.
NominalCheck check_nominal(const PlantCoefficients& c, const Samples<6>& s, const Vec6& target,
                           const IntegratorOptions& verify);

/// The open-loop flight of the held torques u (sample length h) from x0 by ARKODE at
/// `integ`, restarted at each sample: x gets the u.size() + 1 sample states. False if
/// the integrator fails.
bool fly_open_loop(const PlantCoefficients& c, const std::vector<double>& u, double h, const Vec6& x0,
                   const IntegratorOptions& integ, std::vector<Vec6>& x);

/// The arithmetic of a fixed-step flight: double, or long double carried through the
/// whole flight (state_derivative_extended), whose rounding error, amplified by an unstable
/// swing-up to t_s, is about 2000 times smaller.
enum class Precision { Double, Extended };

/// The same by `steps` fixed
/// steps of Fehlberg's 8th-order method per sample (Boost.Odeint): x gets the u.size() + 1
/// sample states (rounded to double). Unlike an adaptive integrator's, the flight is a
/// smooth function of the torques (open_loop_refinement.hpp drives it by Newton). False on
/// a non-finite state.
bool fly_open_loop_fixed(const PlantCoefficients& c, const std::vector<double>& u, double h, const Vec6& x0, int steps,
                         std::vector<Vec6>& x, Precision precision = Precision::Double);

/// The open-loop terminal error |x(t_s) - x*|_1 of `s` by seven integrations in double that
/// are each accurate far below 1e-10 per sample: ARKODE's Fehlberg 7(8) at rtol = atol
/// 1e-12, 1e-13 and 1e-14, and fixed Fehlberg 7(8) steps (8, 16, 32, 64 per sample); and by
/// fixed steps in extended precision (8, 16, 32 per sample). On an unstable swing-up the double ones
/// disagree by the rounding error amplified to t_s ([min, max]: what double precision can
/// say about the true terminal error); the extended ones agree to their truncation error,
/// and their range is the terminal error (docs/collocation.md).
struct ErrorRange {
  double min = NAN, max = NAN;
  void add(double e) {
    min = std::isnan(min) ? e : std::min(min, e);
    max = std::isnan(max) ? e : std::max(max, e);
  }
};
struct TerminalErrorSpread {
  ErrorRange in_double, extended;
};
TerminalErrorSpread terminal_error_spread(const PlantCoefficients& c, const Samples<6>& s, const Vec6& target);

/// The reference at the control samples t_k = k (1 / rate_hz), k = 0 .. ceil(t_s rate_hz):
/// every trial of a design reads the same values there, so they are computed once per
/// design (reference_tabulated) and a sweep's trials share them.
struct ReferenceGrid {
  double period = 0;  ///< 1 / rate_hz
  std::vector<ReferenceSample> at_sample;
};

/// What the swing-up stage follows on the active link: eq. (6) (with its terminal
/// correction), or the q1 of a nominal file's trajectory when `sampled` is set.
struct SwingUpReference {
  ActiveTrajectory eq6;
  std::shared_ptr<const NominalTrajectory> sampled;
  std::shared_ptr<const ReferenceGrid> grid;  ///< optional: the same values, precomputed at the samples

  double ts() const { return sampled ? sampled->ts : eq6.p.ts; }
  ReferenceSample operator()(double t) const {
    if (grid) {  // exactly a sample time, as the closed loop computes it (k * period): the stored value
      const long k = std::lround(t / grid->period);
      if (k >= 0 && k < static_cast<long>(grid->at_sample.size()) && static_cast<double>(k) * grid->period == t)
        return grid->at_sample[static_cast<size_t>(k)];
    }
    return evaluate(t);
  }
  ReferenceSample evaluate(double t) const {
    if (!sampled) return eq6(t);
    const Vec6 x = sampled->state(t), dx = sampled->rate(t);
    return {x(0), x(3), dx(3)};
  }
};

/// `r` with its values at the samples of a rate_hz controller precomputed (unchanged for
/// rate_hz <= 0, a continuous controller). Bit-identical to evaluating them.
SwingUpReference reference_tabulated(SwingUpReference r, double rate_hz);

}  // namespace swingup
