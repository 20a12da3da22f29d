#include "swingup/numerics/riccati.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <complex>
#include <vector>

extern "C" void dgees_(const char* jobvs, const char* sort, int (*select)(const double*, const double*),
                       const int* n, double* a, const int* lda, int* sdim, double* wr, double* wi, double* vs,
                       const int* ldvs, double* work, const int* lwork, int* bwork, int* info);

namespace swingup {

namespace {
int stable(const double* re, const double*) { return *re < 0.0; }

// PBH: rank [A - lambda I, B] = n for every eigenvalue with Re(lambda) >= 0.
bool pbh_full_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol, std::string& which) {
  const int n = static_cast<int>(A.rows());
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  for (int i = 0; i < n; ++i) {
    const std::complex<double> lam = es.eigenvalues()(i);
    if (lam.real() < -tol) continue;
    Eigen::MatrixXcd M(n, n + B.cols());
    M.leftCols(n) = A.cast<std::complex<double>>() - lam * Eigen::MatrixXcd::Identity(n, n);
    M.rightCols(B.cols()) = B.cast<std::complex<double>>();
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXcd> cod(M);
    cod.setThreshold(tol);
    if (cod.rank() < n) {
      which = "eigenvalue " + std::to_string(lam.real()) + (lam.imag() != 0 ? "+" + std::to_string(lam.imag()) + "i" : "");
      return false;
    }
  }
  return true;
}
}  // namespace

double care_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& R, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd G = B * R.ldlt().solve(B.transpose());
  const Eigen::MatrixXd AtP = A.transpose() * P, PA = P * A, PGP = P * G * P;
  const double scale = AtP.norm() + PA.norm() + PGP.norm() + Q.norm();
  return (AtP + PA - PGP + Q).norm() / (scale > 0 ? scale : 1.0);
}

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != B.cols() || R.cols() != B.cols())
    throw RiccatiError("CARE: inconsistent dimensions");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> rq(R);
  if (rq.eigenvalues().minCoeff() <= 0) throw RiccatiError("CARE: R must be symmetric positive definite");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> qe(Q);
  if (qe.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, Q.norm()))
    throw RiccatiError("CARE: Q must be symmetric positive semidefinite");
  const double tol = 1e-9 * std::max(1.0, A.norm());
  std::string which;
  if (!pbh_full_rank(A, B, tol * std::max(1.0, B.norm()), which))
    throw RiccatiError("CARE: (A, B) is not stabilisable: the uncontrollable " + which + " is not in the open left half-plane");
  // Detectability of (A, C) with C^T C = Q, i.e. stabilisability of (A^T, C^T).
  const Eigen::MatrixXd C = (qe.eigenvectors() * qe.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal()).transpose();
  if (!pbh_full_rank(A.transpose(), C.transpose(), tol * std::max(1.0, C.norm()), which))
    throw RiccatiError("CARE: (A, Q) is not detectable: the unobservable " + which + " is not in the open left half-plane");

  const Eigen::MatrixXd G = B * R.ldlt().solve(B.transpose());
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  const int N = 2 * n, lwork = 8 * N;
  int sdim = 0, info = 0;
  std::vector<double> wr(N), wi(N), work(lwork);
  std::vector<int> bwork(N);
  Eigen::MatrixXd U(N, N);
  dgees_("V", "S", stable, &N, H.data(), &N, &sdim, wr.data(), wi.data(), U.data(), &N, work.data(), &lwork,
         bwork.data(), &info);
  if (info != 0 || sdim != n)
    throw RiccatiError("CARE: ordered Schur form failed (info " + std::to_string(info) + ", " + std::to_string(sdim) +
                       " stable eigenvalues of the Hamiltonian, expected " + std::to_string(n) + ")");
  const Eigen::MatrixXd U11 = U.topLeftCorner(n, n), U21 = U.bottomLeftCorner(n, n);
  Eigen::MatrixXd P = U11.transpose().fullPivLu().solve(U21.transpose()).transpose();  // U21 U11^-1
  P = 0.5 * (P + P.transpose());
  CareSolution s;
  s.P = P;
  s.K = R.ldlt().solve(B.transpose() * P);
  s.relative_residual = care_relative_residual(A, B, Q, R, P);
  s.closed_loop_eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(A - B * s.K).eigenvalues();
  return s;
}

}  // namespace swingup
