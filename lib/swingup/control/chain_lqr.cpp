#include "swingup/control/chain_lqr.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

#include "swingup/invalid_option.hpp"
#include "swingup/numerics/riccati.hpp"

namespace swingup {

void ChainLqrWeights::validate() const {
  const struct {
    const char* name;
    double v;
  } f[] = {{"angle", angle}, {"velocity", velocity}, {"input", input}};
  for (const auto& x : f)
    if (!(x.v > 0 && x.v < 1e12))
      throw InvalidOption("ChainLqrWeights", x.name, x.v, "(0, 1e12)");
}

template <class Plant>
ChainLqr design_chain_lqr(const Plant& model, const Eigen::Matrix<double, 2 * Plant::kDof, 1>& goal, const ChainLqrWeights& w) {
  constexpr int N = Plant::kDof;
  w.validate();
  const Plant m = design_model(model);
  const PlantLinearisation<N> lin = linearise(m, goal, Eigen::Matrix<double, N, 1>::Zero());
  int inputs = 0;
  for (int j = 0; j < N; ++j) inputs += m.select(j) != 0;
  Eigen::MatrixXd B(2 * N, inputs);
  for (int j = 0, k = 0; j < N; ++j)
    if (m.select(j) != 0) B.col(k++) = lin.B.col(j);
  Eigen::VectorXd q(2 * N);
  q << Eigen::VectorXd::Constant(N, w.angle), Eigen::VectorXd::Constant(N, w.velocity);
  const CareSolution s = solve_care(lin.A, B, q.asDiagonal().toDenseMatrix(), Eigen::MatrixXd::Identity(inputs, inputs) * w.input);
  ChainLqr out;
  out.K = s.K;
  out.open_loop_eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(lin.A).eigenvalues();
  out.closed_loop_eigenvalues = s.closed_loop_eigenvalues;
  out.riccati_relative_residual = s.relative_residual;
  return out;
}

#define SWINGUP_CHAIN_LQR(P) template ChainLqr design_chain_lqr<P>(const P&, const Eigen::Matrix<double, 2 * P::kDof, 1>&, const ChainLqrWeights&);
SWINGUP_FOR_EACH_PLANT(SWINGUP_CHAIN_LQR)
#undef SWINGUP_CHAIN_LQR

}  // namespace swingup
