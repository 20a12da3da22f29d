#pragma once
// Every controller swingup knows, in one list. The config tables, the command line's
// allowed values and --help, the sweep's pipelines and the report's legends all read
// it. Adding a controller: its own header, its test, and one entry in `Controllers`
// below (docs/controllers.md).
#include <string>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

#include "swingup/control/balance_lqr.hpp"
#include "swingup/control/feedforward.hpp"
#include "swingup/control/nftsmc.hpp"
#include "swingup/control/smc.hpp"
#include "swingup/control/super_twisting.hpp"
#include "swingup/control/tvlqr.hpp"

namespace swingup {

namespace registry_detail {
// std::variant<U..., T...> with each type once (the controllers' Data types repeat NoData).
template <class V, class... T>
struct Unique {
  using type = V;
};
template <class... U, class T, class... Rest>
struct Unique<std::variant<U...>, T, Rest...> {
  using type = typename Unique<std::conditional_t<(std::is_same_v<T, U> || ...), std::variant<U...>, std::variant<U..., T>>,
                               Rest...>::type;
};
}  // namespace registry_detail

template <class... C>
struct ControllerList {
  using Any = std::variant<C...>;
  using Params = std::tuple<typename C::Params...>;
  using AnyData = typename registry_detail::Unique<std::variant<NoData>, typename C::Data...>::type;
};

using Controllers = ControllerList<NftsmcController, SmcController, SuperTwistingController, Tvlqr, Feedforward, BalanceLqr>;

/// A designed controller of any registered type (dispatch by std::visit, no virtuals).
using AnyController = Controllers::Any;
/// One run's data of a controller of any registered type (NoData for most).
using AnyControllerData = Controllers::AnyData;

/// Every registered controller's parameters, each read from its own config table.
struct ControllerSettings {
  Controllers::Params params;
  template <class C>
  typename C::Params& of() { return std::get<typename C::Params>(params); }
  template <class C>
  const typename C::Params& of() const { return std::get<typename C::Params>(params); }
};

struct ControllerInfo {
  std::string name, summary;
  unsigned stages;
  bool keeps_state;  ///< has a per-run Data: a digital controller only
};
const std::vector<ControllerInfo>& registered_controllers();
/// Names of the controllers that can fill `stage`, in registry order.
std::vector<std::string> controller_names(Stage stage);

/// Whether the named controller keeps per-run data (a digital controller only); false
/// for a name that is not registered.
bool controller_keeps_state(const std::string& name);
/// The controllers for `stage` without per-run data: those a continuous loop may run.
std::vector<std::string> stateless_controllers(Stage stage);

/// One line per controller for `stage` ("\n  name  summary"), for --help texts.
std::string controller_help(Stage stage);

/// Reads the table [name] of every registered controller (an absent table keeps the
/// defaults); a bad key is a ConfigError naming file, key and allowed range.
ControllerSettings read_controller_tables(TableReader& root);

/// Designs the named controller for `stage`; std::invalid_argument lists the allowed names.
AnyController design_controller(const std::string& name, Stage stage, const DesignContext& c,
                                const ControllerSettings& s);

/// True for a controller type with per-run data.
template <class C>
inline constexpr bool kKeepsState = !std::is_same_v<typename C::Data, NoData>;

/// A fresh per-run data for `c`: each run makes its own at its start.
inline AnyControllerData make_data(const AnyController& c) {
  return std::visit(
      [](const auto& k) -> AnyControllerData {
        if constexpr (kKeepsState<std::decay_t<decltype(k)>>) return k.data();
        else return NoData{};
      },
      c);
}
inline bool keeps_state(const AnyController& c) {
  return std::visit([](const auto& k) { return kKeepsState<std::decay_t<decltype(k)>>; }, c);
}
inline const char* controller_name(const AnyController& c) {
  return std::visit([](const auto& k) { return std::decay_t<decltype(k)>::name; }, c);
}

/// The command at t from the measured state x, to be held for `hold` seconds (0:
/// continuous); `d` is this run's data of `c` (make_data; std::bad_variant_access if it
/// is another controller's).
inline Command command(const AnyController& c, AnyControllerData& d, double t, const Vec6& x, double hold) {
  return std::visit(
      [&](const auto& k) {
        using C = std::decay_t<decltype(k)>;
        if constexpr (kKeepsState<C>) return k.command(std::get<typename C::Data>(d), t, x, hold);
        else return k.command(t, x, hold);
      },
      c);
}

}  // namespace swingup
