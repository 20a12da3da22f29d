#pragma once
// The registry of plant kinds (docs/plants.md, 'Adding a plant'): every model type the
// stages after the model are instantiated for, and the variants a plant file is read
// into. A new kind is its header (model/plant.hpp's concept) and its entry in
// SWINGUP_FOR_EACH_PLANT.
#include <string>
#include <utility>
#include <variant>

#include "swingup/model/cart_pole.hpp"
#include "swingup/model/chain.hpp"

// X(model type) for every registered model; the stages' explicit instantiations expand it.
#define SWINGUP_FOR_EACH_PLANT(X) X(ChainModel<2>) X(ChainModel<3>) X(ChainModel<4>) X(CartPoleModel)

namespace swingup {

namespace plant_kinds_detail {
struct End {};
template <class Acc, class... Rest>
struct Models;
template <class... A>
struct Models<std::variant<A...>, End> {
  using type = std::variant<A...>;
  using params = std::variant<typename A::Params...>;
  template <template <class> class T>
  using map = std::variant<T<A>...>;
};
template <class... A, class H, class... R>
struct Models<std::variant<A...>, H, R...> : Models<std::variant<A..., H>, R...> {};
#define SWINGUP_PLANT_LIST_ENTRY(M) M,
using List = Models<std::variant<>, SWINGUP_FOR_EACH_PLANT(SWINGUP_PLANT_LIST_ENTRY) End>;
#undef SWINGUP_PLANT_LIST_ENTRY
}  // namespace plant_kinds_detail

/// One of the registered models, and the parameters of one (alternative k of each is
/// the same kind).
using AnyPlantModel = plant_kinds_detail::List::type;
using AnyPlantParams = plant_kinds_detail::List::params;
/// std::variant<T<M>...> over the registered models M, in the registry's order.
template <template <class> class T>
using OverPlants = typename plant_kinds_detail::List::template map<T>;

inline AnyPlantModel make_any_plant_model(const AnyPlantParams& p) {
  return std::visit([](const auto& q) -> AnyPlantModel { return make_model(q); }, p);
}
/// The number of generalised coordinates.
inline int dof_of(const AnyPlantParams& p) {
  return std::visit([](const auto& q) { return std::decay_t<decltype(q)>::kDof; }, p);
}
template <class M>
struct PlantTag {
  using type = M;
};
namespace plant_kinds_detail {
template <class F, size_t... I>
void for_each(F& f, std::index_sequence<I...>) {
  (f(PlantTag<std::variant_alternative_t<I, AnyPlantModel>>{}), ...);
}
}  // namespace plant_kinds_detail
/// f(PlantTag<M>{}) for every registered model M, in the registry's order.
template <class F>
void for_each_plant_model(F&& f) {
  plant_kinds_detail::for_each(f, std::make_index_sequence<std::variant_size_v<AnyPlantModel>>{});
}

/// plant.kind of the model held.
inline std::string kind_of(const AnyPlantModel& m) {
  return std::visit([](const auto& c) { return std::string(std::decay_t<decltype(c)>::kKind); }, m);
}

}  // namespace swingup
