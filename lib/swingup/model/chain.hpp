#pragma once
// A planar serial chain of N links on revolute joints (docs/plants.md): the APP of the
// paper (N = 3, Table 2) and DFKI's double pendulum (N = 2, as acrobot or pendubot) are
// instances. In the manner of Pinocchio: a plain parameter struct (ChainParams), a const
// model derived from it once (ChainModel), and free functions over the model for the
// dynamics, its analytic linearisation and the energy.
//
// Conventions (docs/plants.md, 'Conventions'):
//   q relative joint angles, counter-clockwise positive; theta = T q absolute link
//   angles (T lower-triangular ones); q1 measured from the upward vertical
//   (AngleZero::Upright, the APP) or from the downward one (AngleZero::Hanging, DFKI).
//   Link i: mass m_i, length L_i (joint i to joint i + 1), centre of mass at r_i from
//   joint i, inertia I_i about the centre of mass or the pivot (InertiaAbout).
//   Motor j sits on the body before joint j (the base for joint 1); its rotor turns at
//   theta_{j-1} - gr_j q_j, so it adds the constant Ir_j (e_{j-1} - gr_j e_j)(...)^T to
//   M (DFKI's M11 += (gr^2 + 1) Ir, M12 -= gr Ir, M22 += gr^2 Ir for N = 2).
//   Friction on joint i: b_i dq_i + cf_i s(k dq_i), s = tanh (the APP's sweeps) or atan
//   (DFKI), k the plant's coulomb_scale.
//   Potential energy zero at the height of joint 1.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swingup/enum_names.hpp"
#include "swingup/model/plant.hpp"

namespace swingup {

enum class InertiaAbout { CentreOfMass, Pivot };
inline constexpr Named<InertiaAbout> kInertiaAboutNames[] = {{InertiaAbout::CentreOfMass, "com"},
                                                             {InertiaAbout::Pivot, "pivot"}};
enum class CoulombForm { Tanh, Atan };
inline constexpr Named<CoulombForm> kCoulombFormNames[] = {{CoulombForm::Tanh, "tanh"}, {CoulombForm::Atan, "atan"}};
enum class AngleZero { Upright, Hanging };
inline constexpr Named<AngleZero> kAngleZeroNames[] = {{AngleZero::Upright, "upright"},
                                                       {AngleZero::Hanging, "hanging"}};

/// Physical parameters of an N-link chain (SI units). One set of defaults: a chain of
/// unit links that validate() accepts, with nothing actuated until a config says so.
template <int N>
struct ChainParams {
  static_assert(N >= 2 && N <= 4, "chains of 2 to 4 links");
  static constexpr int kLinks = N, kDof = N;
  using VecN = Eigen::Matrix<double, N, 1>;
  VecN m = VecN::Ones();                 ///< link masses [kg]
  VecN L = VecN::Ones();                 ///< link lengths, joint i to joint i + 1 [m]
  VecN r = VecN::Constant(0.5);          ///< joint i to the centre of mass of link i [m]
  VecN I = VecN::Constant(1.0 / 12.0);   ///< link inertias [kg m^2], about inertia_about
  InertiaAbout inertia_about = InertiaAbout::CentreOfMass;
  VecN rotor_inertia = VecN::Zero();     ///< Ir_j [kg m^2]
  VecN gear_ratio = VecN::Ones();        ///< gr_j
  VecN viscous = VecN::Zero();           ///< b_j [N m s/rad]
  VecN coulomb = VecN::Zero();           ///< cf_j [N m]
  CoulombForm coulomb_form = CoulombForm::Tanh;
  double coulomb_scale = 1000.0;         ///< k [s/rad] in s(k dq)
  double g = 9.81;                       ///< [m/s^2]
  AngleZero zero = AngleZero::Upright;
  std::array<bool, N> actuated{};        ///< which joints a motor drives
  /// The RealAIGym protocol's one-at-a-time variations (docs/realaigym.md): a centre of
  /// mass beyond its link, a pivot inertia below m r^2 and negative friction (their
  /// anti-damping) are allowed; M stays positive definite through the pivot inertias.
  bool relaxed = false;
};

/// Throws InvalidParameter on the first field outside its range: masses, lengths and
/// inertias positive (an inertia about the pivot at least m r^2), 0 <= r_i <= L_i, rotor
/// inertias, friction and gravity non-negative, gear ratios positive, at least one
/// actuated joint. Called by the plant's reader and by make_chain_model alike.
template <int N>
void validate(const ChainParams<N>& p) {
  auto field = [](const char* name, int i) { return std::string(name) + "[" + std::to_string(i) + "]"; };
  int actuated = 0;
  for (int i = 0; i < N; ++i) {
    if (!(p.m(i) > 0 && std::isfinite(p.m(i)))) throw InvalidParameter("ChainParams", field("m", i), p.m(i), "(0, inf)");
    if (!(p.L(i) > 0 && std::isfinite(p.L(i)))) throw InvalidParameter("ChainParams", field("L", i), p.L(i), "(0, inf)");
    if (!(p.r(i) >= 0 && (p.r(i) <= p.L(i) || (p.relaxed && std::isfinite(p.r(i))))))
      throw InvalidParameter("ChainParams", field("r", i), p.r(i), "[0, L[" + std::to_string(i) + "] = " + std::to_string(p.L(i)) + "]");
    const double lo = p.inertia_about == InertiaAbout::Pivot && !p.relaxed ? p.m(i) * p.r(i) * p.r(i) : 0.0;
    if (!(p.I(i) > lo && std::isfinite(p.I(i))))
      throw InvalidParameter("ChainParams", field("I", i), p.I(i), lo > 0 ? "(m r^2 = " + std::to_string(lo) + ", inf)" : "(0, inf)");
    if (!(p.rotor_inertia(i) >= 0 && std::isfinite(p.rotor_inertia(i))))
      throw InvalidParameter("ChainParams", field("rotor_inertia", i), p.rotor_inertia(i), "[0, inf)");
    if (!(p.gear_ratio(i) > 0 && std::isfinite(p.gear_ratio(i))))
      throw InvalidParameter("ChainParams", field("gear_ratio", i), p.gear_ratio(i), "(0, inf)");
    if (!((p.viscous(i) >= 0 || p.relaxed) && std::isfinite(p.viscous(i))))
      throw InvalidParameter("ChainParams", field("viscous", i), p.viscous(i), "[0, inf)");
    if (!((p.coulomb(i) >= 0 || p.relaxed) && std::isfinite(p.coulomb(i))))
      throw InvalidParameter("ChainParams", field("coulomb", i), p.coulomb(i), "[0, inf)");
    actuated += p.actuated[i] ? 1 : 0;
  }
  if (!(p.coulomb_scale > 0 && std::isfinite(p.coulomb_scale)))
    throw InvalidParameter("ChainParams", "coulomb_scale", p.coulomb_scale, "(0, inf)");
  if (!(p.g >= 0 && std::isfinite(p.g))) throw InvalidParameter("ChainParams", "g", p.g, "[0, inf)");
  if (actuated == 0) throw InvalidParameter("ChainParams", "actuated", 0, "at least one of joints 1.." + std::to_string(N));
}

/// The parameter combinations the equations use, derived once (the model of the
/// model/data split; trials share it read-only).
///   absolute-angle inertia D_ii = d_i, D_ij = b_ij cos(theta_i - theta_j),
///   potential V = g sum_i a_i cos(theta_i + offset), rotor matrix Mr (constant).
template <int N>
struct ChainModel {
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  static constexpr int kLinks = N, kDof = N;
  static constexpr const char* kKind = "chain";
  using Params = ChainParams<N>;
  static constexpr bool is_angle(int) { return true; }
  /// A [plant] of kind "chain" whose plant.mass has N entries (model/chain_config.cpp).
  static bool fits(TableReader& plant);
  static Params read(TableReader& plant);
  ChainParams<N> params;
  VecN d, a;
  MatN b;          ///< symmetric, zero diagonal
  MatN rotor;      ///< Mr, added to T^T D T
  double offset;   ///< 0 (upright zero) or pi (hanging zero)
  VecN select;     ///< 1 on actuated joints, 0 on passive ones
};

/// The model of a validated parameter set (validate() is called here too).
template <int N>
ChainModel<N> make_chain_model(const ChainParams<N>& p) {
  validate(p);
  ChainModel<N> c;
  c.params = p;
  c.b.setZero();
  for (int i = 0; i < N; ++i) {
    double beyond = 0;  // mass of the links past i
    for (int k = i + 1; k < N; ++k) beyond += p.m(k);
    const double I_com = p.inertia_about == InertiaAbout::Pivot ? p.I(i) - p.m(i) * p.r(i) * p.r(i) : p.I(i);
    c.d(i) = I_com + p.m(i) * p.r(i) * p.r(i) + beyond * p.L(i) * p.L(i);
    c.a(i) = p.m(i) * p.r(i) + beyond * p.L(i);
    for (int j = i + 1; j < N; ++j) {
      double past_j = 0;
      for (int k = j + 1; k < N; ++k) past_j += p.m(k);
      c.b(i, j) = c.b(j, i) = p.L(i) * (p.m(j) * p.r(j) + past_j * p.L(j));
    }
    c.select(i) = p.actuated[i] ? 1.0 : 0.0;
  }
  c.rotor.setZero();
  for (int j = 0; j < N; ++j) {  // rotor velocity w = theta_{j-1} - gr q_j, theta_{j-1} = q_1 + .. + q_{j-1}
    Eigen::Matrix<double, N, 1> w = Eigen::Matrix<double, N, 1>::Zero();
    for (int k = 0; k < j; ++k) w(k) = 1.0;
    w(j) = -p.gear_ratio(j);
    c.rotor += p.rotor_inertia(j) * w * w.transpose();
  }
  c.offset = p.zero == AngleZero::Hanging ? M_PI : 0.0;
  return c;
}

template <int N>
ChainModel<N> make_model(const ChainParams<N>& p) {
  return make_chain_model(p);
}

namespace chain_detail {
// The functions take their scalar from the template argument (double unless given), not
// from their arguments, so that Eigen expressions convert at the call.
template <class T>
struct Id {
  using type = T;
};
template <class T>
using NonDeduced = typename Id<T>::type;
template <class S, int N>
using V = Eigen::Matrix<S, N, 1>;
template <class S, int N>
using M = Eigen::Matrix<S, N, N>;

/// Absolute angles theta_i = q_1 + ... + q_i (and the same sums of any vector).
template <class S, int N>
V<S, N> cumulative(const V<S, N>& q) {
  V<S, N> t;
  S s = 0;
  for (int i = 0; i < N; ++i) t(i) = s += q(i);
  return t;
}
/// T^T v: the relative-coordinate force of absolute-angle forces v (suffix sums).
template <class S, int N>
V<S, N> suffix(const V<S, N>& v) {
  V<S, N> t;
  S s = 0;
  for (int i = N - 1; i >= 0; --i) t(i) = s += v(i);
  return t;
}
}  // namespace chain_detail

namespace chain_detail {
/// sin and cos of the absolute angles, once: every sin and cos of a difference follows
/// by angle subtraction (N sincos instead of N^2 of each in M and h).
template <class S, int N>
struct Trig {
  V<S, N> s, c;
  explicit Trig(const V<S, N>& q) {
    using std::cos;
    using std::sin;
    const V<S, N> th = cumulative<S, N>(q);
    for (int i = 0; i < N; ++i) s(i) = sin(th(i)), c(i) = cos(th(i));
  }
  S cos_diff(int i, int j) const { return c(i) * c(j) + s(i) * s(j); }  // cos(th_i - th_j)
  S sin_diff(int i, int j) const { return s(i) * c(j) - c(i) * s(j); }  // sin(th_i - th_j)
};

template <int N, class S>
M<S, N> mass_matrix(const ChainModel<N>& c, const Trig<S, N>& t) {
  M<S, N> D;
  for (int i = 0; i < N; ++i) {
    D(i, i) = S(c.d(i));
    for (int j = i + 1; j < N; ++j) D(i, j) = D(j, i) = S(c.b(i, j)) * t.cos_diff(i, j);
  }
  // T^T D T: (T^T D T)_ij = sum_{k >= i, l >= j} D_kl, by suffix sums along both axes.
  M<S, N> R;
  for (int i = N - 1; i >= 0; --i)
    for (int j = N - 1; j >= 0; --j)
      R(i, j) = D(i, j) + (i + 1 < N ? R(i + 1, j) : S(0)) + (j + 1 < N ? R(i, j + 1) : S(0)) -
                (i + 1 < N && j + 1 < N ? R(i + 1, j + 1) : S(0));
  return R + c.rotor.template cast<S>();
}

template <int N, class S>
V<S, N> bias(const ChainModel<N>& c, const Trig<S, N>& t, const V<S, N>& dq) {
  const V<S, N> w = cumulative<S, N>(dq);
  const S sign = c.offset == 0 ? S(1) : S(-1);  // sin(th + pi) = -sin(th)
  V<S, N> f;  // per absolute angle: sum_j b_ij sin(th_i - th_j) w_j^2 - g a_i sin(th_i + offset)
  for (int i = 0; i < N; ++i) {
    S v = -S(c.params.g * c.a(i)) * sign * t.s(i);
    for (int j = 0; j < N; ++j)
      if (j != i) v += S(c.b(i, j)) * t.sin_diff(i, j) * w(j) * w(j);
    f(i) = v;
  }
  return suffix<S, N>(f);
}
}  // namespace chain_detail

/// M(q) = T^T D(theta) T + Mr: symmetric positive definite.
template <int N, class S = double>
Eigen::Matrix<S, N, N> mass_matrix(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& q) {
  return chain_detail::mass_matrix<N, S>(c, chain_detail::Trig<S, N>(q));
}

/// h(q, dq) = C(q, dq) dq + dV/dq: the Coriolis, centrifugal and gravity torques.
template <int N, class S = double>
Eigen::Matrix<S, N, 1> bias(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& q, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& dq) {
  return chain_detail::bias<N, S>(c, chain_detail::Trig<S, N>(q), dq);
}

/// Joint friction b dq + cf s(k dq) (s = tanh or atan).
template <int N, class S = double>
Eigen::Matrix<S, N, 1> friction(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& dq) {
  using std::atan;
  using std::tanh;
  Eigen::Matrix<S, N, 1> f;
  const S k = S(c.params.coulomb_scale);
  for (int i = 0; i < N; ++i) {
    const S v = k * dq(i);
    f(i) = S(c.params.viscous(i)) * dq(i) +
           (c.params.coulomb(i) == 0 ? S(0) : S(c.params.coulomb(i)) * (c.params.coulomb_form == CoulombForm::Atan ? atan(v) : tanh(v)));
  }
  return f;
}

/// ddq = M^-1 (S tau - h - F + d): tau the joint torques (entries on passive joints are
/// ignored: the selection S zeroes them), d external torques on every joint.
template <int N, class S = double>
Eigen::Matrix<S, N, 1> forward_dynamics(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& q,
                                        const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& dq, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& tau,
                                        const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& d = Eigen::Matrix<S, N, 1>::Zero()) {
  const chain_detail::Trig<S, N> t(q);
  const Eigen::Matrix<S, N, 1> rhs =
      c.select.template cast<S>().cwiseProduct(tau) - chain_detail::bias<N, S>(c, t, dq) - friction<N, S>(c, dq) + d;
  return chain_detail::mass_matrix<N, S>(c, t).llt().solve(rhs);
}

/// dx/dt for x = [q, dq].
template <int N, class S = double>
Eigen::Matrix<S, 2 * N, 1> state_derivative(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, 2 * N, 1>>& x,
                                            const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& tau) {
  Eigen::Matrix<S, 2 * N, 1> dx;
  dx.template head<N>() = x.template tail<N>();
  dx.template tail<N>() = forward_dynamics<N, S>(c, x.template head<N>(), x.template tail<N>(), tau);
  return dx;
}

template <int N, class S = double>
S kinetic_energy(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& q, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& dq) {
  return S(0.5) * dq.dot(mass_matrix<N, S>(c, q) * dq);
}
template <int N, class S = double>
S potential_energy(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& q) {
  using std::cos;
  const auto th = chain_detail::cumulative<S, N>(q);
  S v = 0;
  for (int i = 0; i < N; ++i) v += S(c.a(i)) * cos(th(i));
  return S(c.params.g) * (c.offset == 0 ? v : -v);  // cos(th + pi) = -cos(th), exactly
}
template <int N, class S = double>
S total_energy(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& q, const chain_detail::NonDeduced<Eigen::Matrix<S, N, 1>>& dq) {
  return kinetic_energy<N, S>(c, q, dq) + potential_energy<N, S>(c, q);
}

/// dx/dt ~ A dx + B dtau about (x, tau), analytic. With E(theta, w, a) = D a + c + g_theta
/// in absolute angles and M ddq = S tau - T^T E - Mr ddq - F:
///   d ddq/dq = -M^-1 T^T (dE/dtheta) T,  d ddq/d dq = -M^-1 (T^T (dE/dw) T + dF/d dq),
///   d ddq/dtau = M^-1 S.
template <int N>
using ChainLinearisation = PlantLinearisation<N>;

template <int N>
ChainLinearisation<N> linearise(const ChainModel<N>& c, const chain_detail::NonDeduced<Eigen::Matrix<double, 2 * N, 1>>& x,
                                const chain_detail::NonDeduced<Eigen::Matrix<double, N, 1>>& tau) {
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  const VecN q = x.template head<N>(), dq = x.template tail<N>();
  const MatN Mq = mass_matrix(c, q);
  const Eigen::LLT<MatN> llt(Mq);
  const VecN ddq = llt.solve(c.select.cwiseProduct(tau) - bias(c, q, dq) - friction(c, dq));
  const VecN th = chain_detail::cumulative<double, N>(q), w = chain_detail::cumulative<double, N>(dq);
  const VecN acc = chain_detail::cumulative<double, N>(ddq);
  MatN dE_dth = MatN::Zero(), dE_dw = MatN::Zero();
  for (int i = 0; i < N; ++i) {
    dE_dth(i, i) = -c.params.g * c.a(i) * std::cos(th(i) + c.offset);
    for (int j = 0; j < N; ++j) {
      if (j == i) continue;
      const double s = std::sin(th(i) - th(j)), co = std::cos(th(i) - th(j)), bij = c.b(i, j);
      // D_ij acc_j = b_ij cos(th_i - th_j) acc_j and c_i's b_ij sin(th_i - th_j) w_j^2
      dE_dth(i, i) += -bij * s * acc(j) + bij * co * w(j) * w(j);
      dE_dth(i, j) += bij * s * acc(j) - bij * co * w(j) * w(j);
      dE_dw(i, j) += 2 * bij * s * w(j);
    }
  }
  MatN T = MatN::Zero();
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j) T(i, j) = 1;
  VecN dF = VecN::Zero();
  for (int i = 0; i < N; ++i) {
    const double v = c.params.coulomb_scale * dq(i), k = c.params.coulomb_scale, cf = c.params.coulomb(i);
    const double ds = c.params.coulomb_form == CoulombForm::Atan ? k / (1 + v * v) : k * (1 - std::tanh(v) * std::tanh(v));
    dF(i) = c.params.viscous(i) + cf * ds;
  }
  ChainLinearisation<N> lin;
  lin.A.setZero();
  lin.A.template topRightCorner<N, N>().setIdentity();
  lin.A.template bottomLeftCorner<N, N>() = -llt.solve(T.transpose() * dE_dth * T);
  lin.A.template bottomRightCorner<N, N>() = -llt.solve(T.transpose() * dE_dw * T + MatN(dF.asDiagonal()));
  lin.B.setZero();
  lin.B.template bottomRows<N>() = llt.solve(MatN(c.select.asDiagonal()));
  lin.dx << dq, ddq;
  return lin;
}

/// The model an LQR is designed on: the plant without Coulomb friction, whose smoothed
/// slope at rest is no damping the plant has (docs/plants.md, 'Measured').
template <int N>
ChainModel<N> design_model(const ChainModel<N>& c) {
  ChainParams<N> p = c.params;
  p.coulomb.setZero();
  return make_chain_model(p);
}

template <int N>
using ChainInputModel = PlantInputModel<ChainModel<N>>;

/// The chain varied by `v` (model/plant.hpp): with a pivot inertia, the link's own
/// inertia scales and its m r^2 part follows m and r. Throws InvalidParameter when the
/// varied plant is not a valid one.
template <int N>
ChainParams<N> varied(const ChainParams<N>& p, const PlantVariation& v) {
  ChainParams<N> q = p;
  for (int i = 0; i < N; ++i) {
    q.m(i) *= v.mass[i], q.L(i) *= v.length[i], q.r(i) *= v.length[i] * v.com[i];
    if (q.inertia_about == InertiaAbout::Pivot)  // the link's own inertia moves; its m r^2 with m and r
      q.I(i) = v.inertia[i] * (p.I(i) - p.m(i) * p.r(i) * p.r(i)) + q.m(i) * q.r(i) * q.r(i);
    else
      q.I(i) *= v.inertia[i];
    q.viscous(i) += v.viscous[i], q.coulomb(i) += v.coulomb[i];
  }
  q.g *= v.gravity;
  validate(q);
  return q;
}

template <int N>
PlantNominalValues nominal_values(const ChainParams<N>& p) {
  PlantNominalValues v;
  for (int i = 0; i < N; ++i) {
    v.mass[i] = p.m(i), v.length[i] = p.L(i), v.com[i] = p.r(i);
    v.inertia[i] = p.inertia_about == InertiaAbout::Pivot ? p.I(i) - p.m(i) * p.r(i) * p.r(i) : p.I(i);
  }
  v.gravity = p.g;
  return v;
}

}  // namespace swingup
