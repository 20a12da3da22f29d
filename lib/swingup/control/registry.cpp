#include "swingup/control/registry.hpp"

#include <optional>
#include <stdexcept>
#include <type_traits>

#include "swingup/invalid_option.hpp"

namespace swingup {

namespace {
// Calls f(C*) for every registered type C, in registry order.
template <class... C, class F>
void for_each_controller(ControllerList<C...>*, F&& f) {
  (f(static_cast<C*>(nullptr)), ...);
}
template <class F>
void for_each_controller(F&& f) {
  for_each_controller(static_cast<Controllers*>(nullptr), f);
}
}  // namespace

const std::vector<ControllerInfo>& registered_controllers() {
  static const std::vector<ControllerInfo> all = [] {
    std::vector<ControllerInfo> v;
    for_each_controller([&](auto* tag) {
      using C = std::remove_pointer_t<decltype(tag)>;
      v.push_back({C::name, C::summary, C::stages, kKeepsState<C>});
    });
    return v;
  }();
  return all;
}

std::vector<std::string> controller_names(Stage stage) {
  std::vector<std::string> names;
  for (const ControllerInfo& c : registered_controllers())
    if (c.stages & stage) names.push_back(c.name);
  return names;
}

bool controller_keeps_state(const std::string& name) {
  for (const ControllerInfo& c : registered_controllers())
    if (c.name == name) return c.keeps_state;
  return false;
}

std::vector<std::string> stateless_controllers(Stage stage) {
  std::vector<std::string> names;
  for (const ControllerInfo& c : registered_controllers())
    if ((c.stages & stage) && !c.keeps_state) names.push_back(c.name);
  return names;
}

std::string controller_help(Stage stage) {
  std::string s;
  for (const ControllerInfo& c : registered_controllers())
    if (c.stages & stage) s += "\n  " + c.name + std::string(c.name.size() < 8 ? 8 - c.name.size() : 1, ' ') + c.summary;
  return s;
}

ControllerSettings read_controller_tables(TableReader& root) {
  ControllerSettings s;
  for_each_controller([&](auto* tag) {
    using C = std::remove_pointer_t<decltype(tag)>;
    TableReader t = root.table(C::name, true);
    s.of<C>() = C::read(t);
    try {  // the struct's own ranges, as the key that set the field (the fields are the keys)
      s.of<C>().validate();
    } catch (const InvalidOption& e) {
      t.fail(e.field, e.problem());
    }
    t.finish();
  });
  return s;
}

AnyController design_controller(const std::string& name, Stage stage, const DesignContext& c,
                                const ControllerSettings& s) {
  std::optional<AnyController> out;
  for_each_controller([&](auto* tag) {
    using C = std::remove_pointer_t<decltype(tag)>;
    if (!out && (C::stages & stage) && name == C::name) {
      s.of<C>().validate();  // InvalidOption: the library's callers get the check the reader makes
      out.emplace(std::in_place_type<C>, C::design(c, s.of<C>()));
    }
  });
  if (!out)
    throw std::invalid_argument("no " + std::string(stage == kSwingUp ? "swing-up" : "balance") + " controller \"" +
                                name + "\"; allowed: " + join_names(controller_names(stage), ", "));
  return std::move(*out);
}

}  // namespace swingup
