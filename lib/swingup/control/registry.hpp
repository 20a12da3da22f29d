#pragma once
// Every controller swingup knows, in one list. The config tables, the command line's
// allowed values and --help, the sweep's pipelines and the report's legends all read
// it. Adding a controller: its own header, its test, and one entry in `Controllers`
// below (docs/controllers.md).
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "swingup/control/balance_lqr.hpp"
#include "swingup/control/feedforward.hpp"
#include "swingup/control/nftsmc.hpp"
#include "swingup/control/smc.hpp"
#include "swingup/control/tvlqr.hpp"

namespace swingup {

template <class... C>
struct ControllerList {
  using Any = std::variant<C...>;
  using Params = std::tuple<typename C::Params...>;
};

using Controllers = ControllerList<NftsmcController, SmcController, Tvlqr, Feedforward, BalanceLqr>;

/// A designed controller of any registered type (dispatch by std::visit, no virtuals).
using AnyController = Controllers::Any;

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
};
const std::vector<ControllerInfo>& registered_controllers();
/// Names of the controllers that can fill `stage`, in registry order.
std::vector<std::string> controller_names(Stage stage);

/// One line per controller for `stage` ("\n  name  summary"), for --help texts.
std::string controller_help(Stage stage);

/// Reads the table [name] of every registered controller (an absent table keeps the
/// defaults); a bad key is a ConfigError naming file, key and allowed range.
ControllerSettings read_controller_tables(TableReader& root);

/// Designs the named controller for `stage`; std::invalid_argument lists the allowed names.
AnyController design_controller(const std::string& name, Stage stage, const DesignContext& c,
                                const ControllerSettings& s);

/// The command at t from the measured state x, to be held for `hold` seconds (0: continuous).
inline Command command(const AnyController& c, double t, const Vec6& x, double hold) {
  return std::visit([&](const auto& k) { return k.command(t, x, hold); }, c);
}

}  // namespace swingup
