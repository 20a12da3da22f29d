#pragma once
// What every stage after the model asks of a plant (docs/plants.md, 'Adding a plant'):
// the plant concept, and the few generic pieces written once on it. A plant kind is a
// const model type M, made once from a validated parameter struct (the Pinocchio habit),
// that provides
//
//   static constexpr int kDof;            generalised coordinates q; the state is x = [q, dq]
//   static constexpr const char* kKind;   its plant.kind in a plant file ("chain", ...)
//   using Params;                         plain parameters; validate(const Params&) throws InvalidParameter
//   static bool is_angle(int i);          q_i wraps (a joint angle), or not (a cart's position)
//   static bool fits(TableReader&);       this plant file's [plant] is for M (the chain: its link count)
//   static Params read(TableReader&);     every [plant] key but name and kind, validated
//   Params params;                        what it was made from
//   Eigen::Matrix<double, kDof, 1> select;   1 on actuated coordinates, 0 on passive ones
//
// and, found by argument-dependent lookup in namespace swingup,
//
//   M make_model(const Params&);                          validated
//   forward_dynamics(m, q, dq, tau, d) -> ddq             tau on actuated coordinates, d on every one
//   linearise(m, x, tau) -> PlantLinearisation<kDof>      analytic
//   total_energy(m, q, dq) -> double
//   M design_model(const M&);                             what an LQR is designed on (the chain: no Coulomb friction)
//   Params varied(const Params&, const PlantVariation&);  validated
//   PlantNominalValues nominal_values(const Params&);     what relative draws multiply
//
// The registry of kinds, which every stage is instantiated for, is model/plant_kinds.hpp.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "swingup/numerics/counter_rng.hpp"

namespace swingup {

class TableReader;

/// A parameter outside its range: names the struct, the field, the value and the range.
class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(const std::string& params, std::string field_, double value_, std::string range_)
      : std::invalid_argument(params + "." + field_ + " = " + std::to_string(value_) + ": allowed " + range_),
        field(std::move(field_)), value(value_), range(std::move(range_)) {}
  std::string field;  ///< e.g. "m[2]" (0-based, as the struct holds it)
  double value;
  std::string range;
};

/// dx/dt ~ A dx + B dtau about (x, tau); dx the derivative there.
template <int N>
struct PlantLinearisation {
  Eigen::Matrix<double, 2 * N, 2 * N> A;
  Eigen::Matrix<double, 2 * N, N> B;
  Eigen::Matrix<double, 2 * N, 1> dx;
};

/// A perturbed plant: relative factors on each body's mass, length (its centre of mass
/// moves with it), centre-of-mass distance and own inertia, friction added on each
/// coordinate, gravity scaled; a kind ignores the factors of what it does not have (a
/// cart's length). The identity leaves the plant as it is.
struct PlantVariation {
  std::array<double, 4> mass{1, 1, 1, 1}, length{1, 1, 1, 1}, com{1, 1, 1, 1}, inertia{1, 1, 1, 1};
  std::array<double, 4> viscous{}, coulomb{};  ///< added [N m s/rad] or [N s/m], [N m] or [N]
  double gravity = 1;
};

/// Each body's nominal values, which a sweep's relative draws multiply (inertia: the
/// body's own, about its centre of mass); 0 where the body has none.
struct PlantNominalValues {
  std::array<double, 4> mass{}, length{}, com{}, inertia{};
  double gravity = 0;
};

/// The plant of trial `trial` with every mass, length and inertia off by a seeded uniform
/// factor in [1 - spread, 1 + spread] (trial-keyed streams 3 i + {0, 1, 2} for body i);
/// validated.
template <class Params>
Params perturbed_plant(const Params& p, double spread, std::uint64_t seed, std::uint64_t trial) {
  const CounterRng rng{seed, 0x666c6967ULL};  // "flig"
  PlantVariation v;
  for (int i = 0; i < Params::kDof; ++i) {
    v.mass[i] = 1 + spread * rng.symmetric(trial, 3 * i), v.length[i] = 1 + spread * rng.symmetric(trial, 3 * i + 1);
    v.inertia[i] = 1 + spread * rng.symmetric(trial, 3 * i + 2);
  }
  return varied(p, v);
}

/// The one actuated coordinate (0-based); throws std::invalid_argument unless exactly one
/// is (the swing-up transcription and the TVLQR take a scalar input).
template <class Plant>
int single_actuated_joint(const Plant& c) {
  int joint = -1, count = 0;
  for (int j = 0; j < Plant::kDof; ++j)
    if (c.select(j) != 0) joint = j, ++count;
  if (count != 1)
    throw std::invalid_argument("the plant has " + std::to_string(count) +
                                " actuated joints; the swing-up and its TVLQR take exactly one");
  return joint;
}

namespace plant_detail {
// The kind's linearise, found by argument-dependent lookup where a member of the same
// name would hide it.
template <class Plant, class X, class U>
auto linearisation(const Plant& c, const X& x, const U& tau) {
  return linearise(c, x, tau);
}
}  // namespace plant_detail

/// A plant as rk4.hpp's model type: x = [q, dq], the input the force or torque of `joint`.
template <class Plant>
struct PlantInputModel {
  static constexpr int N = Plant::kDof;
  static constexpr bool kSecondOrder = true;
  const Plant* c;
  int joint;
  /// External forces on every coordinate (a flight's disturbance steps; passive ones
  /// too); the linearisation, for the solvers, leaves them out.
  Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, 2 * N, 1> derivative(const Eigen::Matrix<double, 2 * N, 1>& x, double u) const {
    Eigen::Matrix<double, 2 * N, 1> dx;
    dx.template head<N>() = x.template tail<N>();
    dx.template tail<N>() = forward_dynamics(*c, x.template head<N>(), x.template tail<N>(),
                                             Eigen::Matrix<double, N, 1>::Unit(joint) * u, d);
    return dx;
  }
  void linearise(const Eigen::Matrix<double, 2 * N, 1>& x, double u, Eigen::Matrix<double, 2 * N, 1>& dx,
                 Eigen::Matrix<double, 2 * N, 2 * N>& A, Eigen::Matrix<double, 2 * N, 1>& B) const {
    const PlantLinearisation<N> lin = plant_detail::linearisation(*c, x, Eigen::Matrix<double, N, 1>::Unit(joint) * u);
    dx = lin.dx, A = lin.A, B = lin.B.col(joint);
  }
};

}  // namespace swingup
