#pragma once
// A cart-pole (docs/plants.md, 'The cart-pole'): a cart on a horizontal rail carrying a
// pole on a revolute joint, q = [x, theta], the force on the cart the input. A plant kind
// of its own (model/plant.hpp's concept): everything the stages need is in this header,
// and one line of model/plant_kinds.hpp registers it.
//
// Conventions: x [m] positive to the right, theta [rad] counter-clockwise from the
// downward vertical (angle_zero = "hanging") or from the upward one ("upright"); the pole
// of mass m_p, length L, centre of mass at r from the pivot, inertia I about its centre of
// mass. With phi = theta (+ pi for "upright"), the centre of mass sits at
// (x + r sin phi, -r cos phi), and Lagrange's equations give
//   M(q) = [m_c + m_p, m_p r cos phi; m_p r cos phi, I + m_p r^2],
//   h(q, dq) = [-m_p r sin phi dtheta^2, m_p g r sin phi],
//   M ddq = S u - h - F(dq) + d,  F_i = b_i dq_i + cf_i tanh(k dq_i),
// the potential energy zero at the rail's height.
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>

#include "swingup/files/config_reader.hpp"
#include "swingup/model/chain.hpp"
#include "swingup/model/plant.hpp"

namespace swingup {

struct CartPoleParams {
  static constexpr int kDof = 2;
  double cart_mass = 1.0;      ///< m_c [kg]
  double pole_mass = 1.0;      ///< m_p [kg]
  double length = 1.0;         ///< L [m], pivot to tip
  double com = 0.5;            ///< r [m], pivot to the pole's centre of mass
  double inertia = 1.0 / 12;   ///< I [kg m^2] about the pole's centre of mass
  Eigen::Vector2d viscous = Eigen::Vector2d::Zero();  ///< b: cart [N s/m], pole [N m s/rad]
  Eigen::Vector2d coulomb = Eigen::Vector2d::Zero();  ///< cf: cart [N], pole [N m]
  double coulomb_scale = 1000.0;  ///< k [s/m or s/rad] in tanh(k dq)
  double g = 9.81;
  AngleZero zero = AngleZero::Hanging;
  std::array<bool, 2> actuated{true, false};  ///< the cart's force, the pole's torque
};

inline void validate(const CartPoleParams& p) {
  auto positive = [](const char* f, double v) {
    if (!(v > 0 && std::isfinite(v))) throw InvalidParameter("CartPoleParams", f, v, "(0, inf)");
  };
  positive("cart_mass", p.cart_mass), positive("pole_mass", p.pole_mass), positive("length", p.length);
  positive("inertia", p.inertia), positive("coulomb_scale", p.coulomb_scale);
  if (!(p.com >= 0 && p.com <= p.length))
    throw InvalidParameter("CartPoleParams", "com", p.com, "[0, length = " + std::to_string(p.length) + "]");
  for (int i = 0; i < 2; ++i) {
    if (!(p.viscous(i) >= 0 && std::isfinite(p.viscous(i))))
      throw InvalidParameter("CartPoleParams", "viscous[" + std::to_string(i) + "]", p.viscous(i), "[0, inf)");
    if (!(p.coulomb(i) >= 0 && std::isfinite(p.coulomb(i))))
      throw InvalidParameter("CartPoleParams", "coulomb[" + std::to_string(i) + "]", p.coulomb(i), "[0, inf)");
  }
  if (!(p.g >= 0 && std::isfinite(p.g))) throw InvalidParameter("CartPoleParams", "g", p.g, "[0, inf)");
  if (!p.actuated[0] && !p.actuated[1]) throw InvalidParameter("CartPoleParams", "actuated", 0, "at least one of 1 (cart), 2 (pole)");
}

struct CartPoleModel {
  static constexpr int kDof = 2;
  static constexpr const char* kKind = "cart_pole";
  using Params = CartPoleParams;
  static constexpr bool is_angle(int i) { return i == 1; }
  static bool fits(TableReader&) { return true; }
  static Params read(TableReader& t);
  Params params;
  Eigen::Vector2d select;
  double offset = 0;  ///< 0 (hanging zero) or pi (upright zero)
};

inline CartPoleModel make_model(const CartPoleParams& p) {
  validate(p);
  CartPoleModel c;
  c.params = p;
  c.select << (p.actuated[0] ? 1.0 : 0.0), (p.actuated[1] ? 1.0 : 0.0);
  c.offset = p.zero == AngleZero::Upright ? M_PI : 0.0;
  return c;
}

namespace cart_pole_detail {
inline Eigen::Matrix2d mass_matrix(const CartPoleParams& p, double cos_phi) {
  const double c = p.pole_mass * p.com * cos_phi;
  return (Eigen::Matrix2d() << p.cart_mass + p.pole_mass, c, c, p.inertia + p.pole_mass * p.com * p.com).finished();
}
inline Eigen::Vector2d friction(const CartPoleParams& p, const Eigen::Vector2d& dq) {
  Eigen::Vector2d f;
  for (int i = 0; i < 2; ++i) f(i) = p.viscous(i) * dq(i) + (p.coulomb(i) == 0 ? 0.0 : p.coulomb(i) * std::tanh(p.coulomb_scale * dq(i)));
  return f;
}
}  // namespace cart_pole_detail

inline Eigen::Vector2d forward_dynamics(const CartPoleModel& c, const Eigen::Vector2d& q, const Eigen::Vector2d& dq,
                                        const Eigen::Vector2d& u, const Eigen::Vector2d& d = Eigen::Vector2d::Zero()) {
  const CartPoleParams& p = c.params;
  const double phi = q(1) + c.offset, s = std::sin(phi), co = std::cos(phi);
  const Eigen::Vector2d h(-p.pole_mass * p.com * s * dq(1) * dq(1), p.pole_mass * p.g * p.com * s);
  return cart_pole_detail::mass_matrix(p, co).inverse() * (c.select.cwiseProduct(u) - h - cart_pole_detail::friction(p, dq) + d);
}

inline double total_energy(const CartPoleModel& c, const Eigen::Vector2d& q, const Eigen::Vector2d& dq) {
  const double co = std::cos(q(1) + c.offset);
  return 0.5 * dq.dot(cart_pole_detail::mass_matrix(c.params, co) * dq) - c.params.pole_mass * c.params.g * c.params.com * co;
}

/// Analytic: d ddq/dtheta = -M^-1 (dM/dtheta ddq + dh/dtheta), d ddq/d dq = -M^-1 (dh/d dq
/// + dF/d dq), d ddq/du = M^-1 S; nothing depends on x.
inline PlantLinearisation<2> linearise(const CartPoleModel& c, const Eigen::Vector4d& x, const Eigen::Vector2d& u) {
  const CartPoleParams& p = c.params;
  const double phi = x(1) + c.offset, s = std::sin(phi), co = std::cos(phi), w = x(3), mr = p.pole_mass * p.com;
  const Eigen::Matrix2d Mi = cart_pole_detail::mass_matrix(p, co).inverse();
  const Eigen::Vector2d ddq = forward_dynamics(c, x.head<2>(), x.tail<2>(), u);
  const Eigen::Vector2d dM_ddq(-mr * s * ddq(1), -mr * s * ddq(0)), dh_dth(-mr * co * w * w, mr * p.g * co);
  Eigen::Matrix2d dh_ddq = Eigen::Matrix2d::Zero();
  dh_ddq(0, 1) = -2 * mr * s * w;
  for (int i = 0; i < 2; ++i) {
    const double t = std::tanh(p.coulomb_scale * x(2 + i));
    dh_ddq(i, i) += p.viscous(i) + p.coulomb(i) * p.coulomb_scale * (1 - t * t);
  }
  PlantLinearisation<2> lin;
  lin.A.setZero();
  lin.A.topRightCorner<2, 2>().setIdentity();
  lin.A.block<2, 1>(2, 1) = -Mi * (dM_ddq + dh_dth);
  lin.A.bottomRightCorner<2, 2>() = -Mi * dh_ddq;
  lin.B.setZero();
  lin.B.bottomRows<2>() = Mi * Eigen::Matrix2d(c.select.asDiagonal());
  lin.dx << x.tail<2>(), ddq;
  return lin;
}

/// The model an LQR is designed on: without Coulomb friction, as for a chain.
inline CartPoleModel design_model(const CartPoleModel& c) {
  CartPoleParams p = c.params;
  p.coulomb.setZero();
  return make_model(p);
}

/// Body 0 the cart (its mass only), body 1 the pole.
inline CartPoleParams varied(const CartPoleParams& p, const PlantVariation& v) {
  CartPoleParams q = p;
  q.cart_mass *= v.mass[0];
  q.pole_mass *= v.mass[1], q.length *= v.length[1], q.com *= v.length[1] * v.com[1], q.inertia *= v.inertia[1];
  for (int i = 0; i < 2; ++i) q.viscous(i) += v.viscous[i], q.coulomb(i) += v.coulomb[i];
  q.g *= v.gravity;
  validate(q);
  return q;
}

inline PlantNominalValues nominal_values(const CartPoleParams& p) {
  PlantNominalValues v;
  v.mass = {p.cart_mass, p.pole_mass, 0, 0};
  v.length = {0, p.length, 0, 0}, v.com = {0, p.com, 0, 0}, v.inertia = {0, p.inertia, 0, 0};
  v.gravity = p.g;
  return v;
}

/// The [plant] keys of kind "cart_pole"; a parameter validate() refuses is the key's error.
inline CartPoleParams CartPoleModel::read(TableReader& t) {
  CartPoleParams p;
  p.cart_mass = t.number_or("cart_mass", p.cart_mass, Range::positive());
  p.pole_mass = t.number_or("pole_mass", p.pole_mass, Range::positive());
  p.length = t.number_or("pole_length", p.length, Range::positive());
  p.com = t.number_or("pole_com", p.com, Range::non_negative());
  p.inertia = t.number_or("pole_inertia", p.inertia, Range::positive());
  for (const char* key : {"viscous", "coulomb"}) {
    if (!t.has(key)) continue;
    const std::vector<double> v = t.numbers(key, 2, Range::non_negative());
    (std::string(key) == "viscous" ? p.viscous : p.coulomb) << v[0], v[1];
  }
  p.coulomb_scale = t.number_or("coulomb_scale", p.coulomb_scale, Range::positive());
  p.g = t.number_or("gravity", p.g, Range::non_negative());
  p.zero = t.enum_or("angle_zero", AngleZero::Hanging, kAngleZeroNames);
  p.actuated = {false, false};
  for (double j : t.number_list("actuated", Range::closed(1, 2))) {
    if (j != std::floor(j)) t.fail("actuated", "= " + std::to_string(j) + " is not 1 (the cart) or 2 (the pole)");
    p.actuated[static_cast<int>(j) - 1] = true;
  }
  try {
    validate(p);
  } catch (const InvalidParameter& e) {
    const std::string f = e.field.substr(0, e.field.find('['));
    const std::string key = f == "length" ? "pole_length" : f == "com" ? "pole_com" : f == "inertia" ? "pole_inertia" : f == "g" ? "gravity" : f;
    t.fail(key + e.field.substr(f.size()), "= " + std::to_string(e.value) + " is outside " + e.range + " (" + e.what() + ")");
  }
  return p;
}

}  // namespace swingup
