#pragma once
// Active-link reference trajectory of eq. (6), with its exact first and second
// time derivatives. (The printed eq. 7-8 are not the derivatives of eq. 6; see the
// notes, item 1.)
//
//   q1(t) = q1s + sum_i A_i t^2 exp(-(t - t_i)^2 / (2 s_i^2))
//               + [exp(-k t)(k t + 1) - 1] (q1s - q1f) / (exp(-k t) + 1)
//
// The paper uses two Gaussian terms. More terms (up to kMaxGaussians) are an option
// that departs from the paper; it is off unless a config asks for it.
#include <array>
#include <string>

namespace swingup {

constexpr int kMaxGaussians = 6;
constexpr int kPaperGaussians = 2;

/// Decision vector of the optimiser: t_s plus eq. (6)'s shape parameters.
struct TrajectoryParams {
  double ts = 0.0;                       ///< switching time t_s [s]
  int n_gauss = kPaperGaussians;         ///< number of Gaussian terms (paper: 2)
  std::array<double, kMaxGaussians> A{}; ///< amplitudes A_i [rad/s^2]
  std::array<double, kMaxGaussians> t{}; ///< centres t_i [s]
  std::array<double, kMaxGaussians> s{}; ///< widths s_i [s], > 0
  double k = 1.0;                        ///< rate of the smooth step [1/s], > 0

  /// Packed as [ts, A_1..A_n, t_1..t_n, s_1..s_n, k]; size 3 n + 2.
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

/// Eq. (6) between the active link's start q1s and its final value q1f.
struct ActiveTrajectory {
  TrajectoryParams p;
  double q1s = 0.0;
  double q1f = 0.0;

  ReferenceSample operator()(double t) const;
};

}  // namespace swingup
