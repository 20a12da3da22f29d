#pragma once
// The sampled trajectory a swing-up follows: states at the sample boundaries and the
// input held over each sample. Written by the shooting transcription
// (optimisation/multiple_shooting.hpp), read by the nominal (trajectory/nominal.hpp)
// and the nominal file (io/nominal_file.hpp).
#include <Eigen/Core>
#include <vector>

namespace swingup {

/// A trajectory under a zero-order-hold input: N samples of h = T / N, the state at
/// the N + 1 sample boundaries and the input held over each sample.
template <int NX>
struct Samples {
  using Vec = Eigen::Matrix<double, NX, 1>;
  double T = 0;
  std::vector<Vec> x;    ///< N + 1 states
  std::vector<double> u; ///< N inputs, u[k] on [k h, (k + 1) h)
  /// Optional: the feedback gain K_k of each sample that a robust nominal was solved
  /// with (u = u_k - K_k (x - x_k)); empty for a plain nominal.
  std::vector<Eigen::Matrix<double, 1, NX>> feedback;
  int samples() const { return static_cast<int>(u.size()); }
};

}  // namespace swingup
