#pragma once
// Infinite-horizon LQR: the continuous algebraic Riccati equation (paper eq. 27-29,
// with the usual names: Q weights the state, R the input; docs/paper-deviations.md, 'LQR weight names (eq. 27-29)')
//   A^T P + P A - P B R^-1 B^T P + Q = 0,   K = R^-1 B^T P,   u = -K x.
// Solved by the Hamiltonian's ordered real Schur form (LAPACK dgees, stable
// eigenvalues first), after checking stabilisability of (A, B) and detectability of
// (A, Q) with the PBH test. Dense and dynamic-size: it runs once per controller.
#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace swingup {

/// (A, B) not stabilisable, (A, Q) not detectable, or a numerical failure.
class RiccatiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CareSolution {
  Eigen::MatrixXd P;                     ///< stabilising solution, symmetric PSD
  Eigen::MatrixXd K;                     ///< R^-1 B^T P
  double relative_residual = 0.0;        ///< |CARE(P)| / (|A^T P| + |P A| + |P B R^-1 B^T P| + |Q|), Frobenius
  Eigen::VectorXcd closed_loop_eigenvalues;  ///< of A - B K
};

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R);

/// Relative residual of the CARE at P (used by the solver and by tests).
double care_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& R, const Eigen::MatrixXd& P);

}  // namespace swingup
