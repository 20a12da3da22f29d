#pragma once
// One name table per enum, read by the config readers, the command line and the
// outputs alike, so an enum's spelling is written once (docs/architecture.md).
//   inline constexpr Named<SwitchRule> kSwitchRuleNames[] = {{SwitchRule::Time, "time"}, ...};
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace swingup {

template <class E>
struct Named {
  E value;
  const char* name;
};

template <class E, std::size_t N>
const char* name_of(const Named<E> (&table)[N], E v) {
  for (const Named<E>& n : table)
    if (n.value == v) return n.name;
  return "?";
}

template <class E, std::size_t N>
std::optional<E> parse_name(const Named<E> (&table)[N], const std::string& s) {
  for (const Named<E>& n : table)
    if (s == n.name) return n.value;
  return std::nullopt;
}

template <class E, std::size_t N>
std::vector<std::string> names_of(const Named<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const Named<E>& n : table) out.emplace_back(n.name);
  return out;
}

/// "a | b | c": allowed values as the command line's --help and errors print them.
inline std::string join_names(const std::vector<std::string>& names, const char* sep = " | ") {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : sep) + n;
  return s;
}

}  // namespace swingup
