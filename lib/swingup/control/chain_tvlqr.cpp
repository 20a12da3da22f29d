#include "swingup/control/chain_tvlqr.hpp"

#include "swingup/numerics/riccati.hpp"
#include "swingup/numerics/rk4.hpp"

namespace swingup {

namespace {

// The Jacobians [A B] of one sample's map x_k+1 = Phi(x_k, u_k) (`steps` RK4 steps).
template <class Plant, int N = Plant::kDof>
void sample_map(const PlantInputModel<Plant>& m, const Eigen::Matrix<double, 2 * N, 1>& x0, double u, double h, int steps,
                Eigen::Matrix<double, 2 * N, 2 * N>& A, Eigen::Matrix<double, 2 * N, 1>& B) {
  constexpr int NX = 2 * N, P = NX + 1;
  Eigen::Matrix<double, NX, 1> x = x0;
  Eigen::Matrix<double, NX, P> S = Eigen::Matrix<double, NX, P>::Zero();
  S.template leftCols<NX>().setIdentity();
  Eigen::Matrix<double, 1, P> du = Eigen::Matrix<double, 1, P>::Zero(), dh = Eigen::Matrix<double, 1, P>::Zero();
  du(NX) = 1;
  for (int i = 0; i < steps; ++i) rk4::step_with_sensitivity<NX, P>(m, x, u, h / steps, du, dh, S);
  A = S.template leftCols<NX>();
  B = S.col(NX);
}

template <int N>
struct Riccati {
  using MatX = Eigen::Matrix<double, 2 * N, 2 * N>;
  using VecX = Eigen::Matrix<double, 2 * N, 1>;
  MatX Q;
  double R;
  // One backward step: returns K and updates P.
  Eigen::Matrix<double, 1, 2 * N> step(const MatX& A, const VecX& B, MatX& P) const {
    const Eigen::Matrix<double, 1, 2 * N> BtPA = B.transpose() * P * A;
    const double s = R + B.dot(P * B);
    const Eigen::Matrix<double, 1, 2 * N> K = BtPA / s;
    const MatX next = Q + A.transpose() * P * (A - B * K);
    P = 0.5 * (next + next.transpose());
    return K;
  }
};

}  // namespace

template <class Plant>
ChainTvlqr<Plant::kDof> design_chain_tvlqr(const Plant& model, int joint, const Samples<2 * Plant::kDof>& nominal, int steps,
                                           const ChainLqrWeights& w) {
  constexpr int N = Plant::kDof;
  w.validate();
  const Plant design = design_model(model);
  const PlantInputModel<Plant> m{&design, joint};
  const int n = nominal.samples();
  const double h = nominal.T / n;
  Riccati<N> ric;
  Eigen::Matrix<double, 2 * N, 1> q;
  q << Eigen::Matrix<double, N, 1>::Constant(w.angle * h), Eigen::Matrix<double, N, 1>::Constant(w.velocity * h);
  ric.Q = q.asDiagonal();
  ric.R = w.input * h;
  Eigen::Matrix<double, 2 * N, 2 * N> A, P = ric.Q;
  Eigen::Matrix<double, 2 * N, 1> B;
  ChainTvlqr<N> out;
  sample_map(m, nominal.x.back(), 0.0, h, steps, A, B);
  int it = 0;
  for (; it < 200000; ++it) {  // the goal's discrete algebraic Riccati equation, by iteration
    const Eigen::Matrix<double, 2 * N, 2 * N> before = P;
    out.K_goal = ric.step(A, B, P);
    if ((P - before).norm() <= 1e-12 * P.norm()) break;
  }
  if (it == 200000 || !P.allFinite())
    throw RiccatiError("TVLQR: the goal's discrete Riccati iteration did not converge (not stabilisable?)");
  out.K.resize(n);
  for (int k = n - 1; k >= 0; --k) {
    sample_map(m, nominal.x[k], nominal.u[k], h, steps, A, B);
    out.K[k] = ric.step(A, B, P);
  }
  return out;
}

#define SWINGUP_CHAIN_TVLQR(P) \
  template ChainTvlqr<P::kDof> design_chain_tvlqr<P>(const P&, int, const Samples<2 * P::kDof>&, int, const ChainLqrWeights&);
SWINGUP_FOR_EACH_PLANT(SWINGUP_CHAIN_TVLQR)
#undef SWINGUP_CHAIN_TVLQR

}  // namespace swingup
