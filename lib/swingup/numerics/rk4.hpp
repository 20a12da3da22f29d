#pragma once
// The classical 4th-order Runge-Kutta method at a fixed step, with a constant input
// over the step (a zero-order hold), and the exact derivatives of the discrete map.
//
// Why a fixed-step explicit method: over one control sample the input is constant and
// the motion smooth, so a few steps of a 4th-order method reach the accuracy of an
// adaptive integrator without its per-sample start-up cost, and the discrete map is a
// fixed sequence of operations, so its Jacobian can be propagated through the stages
// (forward sensitivities) instead of differenced. The shooting transcription
// (optimisation/multiple_shooting.hpp) uses both.
//
// A model type F provides
//   Vec  derivative(const Vec& x, double u) const;                        dx/dt = f(x, u)
//   void linearise(const Vec& x, double u, Vec& dx, Mat& A, Vec& B) const; f, df/dx, df/du
// and may declare `static constexpr bool kSecondOrder = true` when x = [q, dq] (A's top
// rows [0 I], B's top half zero): the sensitivities' top half is then a copy, not a product.
#include <Eigen/Core>
#include <type_traits>

namespace swingup::rk4 {

template <int NX>
using Vec = Eigen::Matrix<double, NX, 1>;
template <int NX>
using Mat = Eigen::Matrix<double, NX, NX>;

template <class F, class = void>
struct is_second_order : std::false_type {};
template <class F>
struct is_second_order<F, std::void_t<decltype(F::kSecondOrder)>> : std::bool_constant<F::kSecondOrder> {};

/// n steps of length h under input u, from x (in place).
template <int NX, class F>
void integrate(const F& f, Vec<NX>& x, double u, double h, int n) {
  for (int i = 0; i < n; ++i) {
    const Vec<NX> k1 = f.derivative(x, u);
    const Vec<NX> k2 = f.derivative(x + 0.5 * h * k1, u);
    const Vec<NX> k3 = f.derivative(x + 0.5 * h * k2, u);
    const Vec<NX> k4 = f.derivative(x + h * k3, u);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

/// One step of length h under input u from x (in place), and the sensitivity S of x
/// to P parameters carried through it (S = dx/dp on entry, updated): du and dh are the
/// input's and the step length's derivatives with respect to the same parameters.
template <int NX, int P, class F>
void step_with_sensitivity(const F& f, Vec<NX>& x, double u, double h, const Eigen::Matrix<double, 1, P>& du,
                           const Eigen::Matrix<double, 1, P>& dh, Eigen::Matrix<double, NX, P>& S) {
  using SensP = Eigen::Matrix<double, NX, P>;
  Mat<NX> A;
  Vec<NX> B;
  // A stage derivative k = f(y, u) varies as dk = A dy + B du; a stage state
  // y = x + c h k_prev varies as dy = dx + c (h dk_prev + k_prev dh).
  auto stage = [&](const Vec<NX>& y, const SensP& dy, Vec<NX>& k, SensP& dk) {
    f.linearise(y, u, k, A, B);
    if constexpr (is_second_order<F>::value) {
      constexpr int H = NX / 2;
      dk.template topRows<H>() = dy.template bottomRows<H>();
      dk.template bottomRows<H>().noalias() = A.template bottomRows<H>() * dy;
      dk.template bottomRows<H>().noalias() += B.template tail<H>() * du;
    } else {
      dk.noalias() = A * dy;
      dk.noalias() += B * du;
    }
  };
  Vec<NX> k1, k2, k3, k4;
  SensP d1, d2, d3, d4, dy;
  stage(x, S, k1, d1);
  dy = S + 0.5 * h * d1 + 0.5 * k1 * dh;
  stage(x + 0.5 * h * k1, dy, k2, d2);
  dy = S + 0.5 * h * d2 + 0.5 * k2 * dh;
  stage(x + 0.5 * h * k2, dy, k3, d3);
  dy = S + h * d3 + k3 * dh;
  stage(x + h * k3, dy, k4, d4);
  const Vec<NX> sum = k1 + 2.0 * k2 + 2.0 * k3 + k4;
  S += h / 6.0 * (d1 + 2.0 * d2 + 2.0 * d3 + d4) + sum * dh / 6.0;
  x += h / 6.0 * sum;
}

}  // namespace swingup::rk4
