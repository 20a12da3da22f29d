#pragma once
// Active-link reference trajectory of eq. (6), with its exact first and second
// time derivatives. (The printed eq. 7-8 are not the derivatives of eq. 6; see the
// docs/paper-deviations.md, 'Derivatives of eq. (6) (eq. 7-8)'.)
//
//   q1(t) = q1s + sum_i A_i t^2 exp(-(t - t_i)^2 / (2 s_i^2))
//               + [exp(-k t)(k t + 1) - 1] (q1s - q1f) / (exp(-k t) + 1)
//
// The paper uses two Gaussian terms. More terms (up to kMaxGaussians) are an option
// that departs from the paper; it is off unless a config asks for it.
//
// Terminal correction (beyond the paper, also opt-in): a free-form term added to q1,
//
//   q1(t) += (t / ts)^m sum_{j < n} c_j T_j(2 t / ts - 1)      (T_j: Chebyshev polynomials)
//
// Why: once eq. (6) has brought link 1 to rest, the passive links are an autonomous
// double pendulum and cannot arrive at the upright in finite time, so f < 0.001 needs
// link 1 to keep steering until t_s. The envelope (t/ts)^m (m >= 2 keeps q1(0) = q1s,
// dq1(0) = 0) puts that steering near t_s, where its effect on the end state is
// nearly linear; an early correction is amplified by the unstable passive motion and
// makes the end-state residuals strongly nonlinear. Chebyshev polynomials keep the
// basis well conditioned. The correction is zero (n = 0) unless a config or the
// optimiser's terminal-correction stage sets it.
#include <array>
#include <string>

namespace swingup {

constexpr int kMaxGaussians = 6;
constexpr int kPaperGaussians = 2;
constexpr int kMaxCorrectionTerms = 32;

/// Terminal correction of q1 (beyond the paper): see the header comment.
struct TerminalCorrection {
  int terms = 0;   ///< n; 0 = eq. (6) as printed
  int power = 4;   ///< envelope exponent m >= 2
  std::array<double, kMaxCorrectionTerms> c{};  ///< Chebyshev coefficients [rad]
};

/// Decision vector of the optimiser: t_s plus eq. (6)'s shape parameters.
struct TrajectoryParams {
  double ts = 0.0;                       ///< switching time t_s [s]
  int n_gauss = kPaperGaussians;         ///< number of Gaussian terms (paper: 2)
  std::array<double, kMaxGaussians> A{}; ///< amplitudes A_i [rad/s^2]
  std::array<double, kMaxGaussians> t{}; ///< centres t_i [s]
  std::array<double, kMaxGaussians> s{}; ///< widths s_i [s], > 0
  double k = 1.0;                        ///< rate of the smooth step [1/s], > 0
  TerminalCorrection correction;         ///< not part of the packed vector

  /// Packed as [ts, A_1..A_n, t_1..t_n, s_1..s_n, k]; size 3 n + 2. The terminal
  /// correction is not packed: the IDE searches eq. (6) only.
  int size() const { return 3 * n_gauss + 2; }
};

/// Packing to and from the optimiser's flat vector (size() entries).
void pack(const TrajectoryParams& p, double* out);
TrajectoryParams unpack(const double* v, int n_gauss);
/// Name of entry i of the packed vector ("ts", "A1", ..., "k").
std::string param_name(int i, int n_gauss);

/// Position, velocity and acceleration of the reference at one time.
struct ReferenceSample {
  double q, dq, ddq;
};

/// Adds the terminal correction's value and time derivatives at t to r.
void add_terminal_correction(const TerminalCorrection& c, double ts, double t, ReferenceSample& r);

/// Eq. (6) between the active link's start q1s and its final value q1f.
struct ActiveTrajectory {
  TrajectoryParams p;
  double q1s = 0.0;
  double q1f = 0.0;

  ReferenceSample operator()(double t) const;
};

}  // namespace swingup
