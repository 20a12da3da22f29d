#include "swingup/files/config_reader.hpp"
#include "swingup/files/atomic_file.hpp"

#include <cctype>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <toml++/toml.h>

namespace swingup {

namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}
// `name` relative to the directory of the file `from` (absolute names and "" as they are).
std::string relative_to(const std::string& from, const std::string& name) {
  if (name.empty() || name[0] == '/') return name;
  const size_t slash = from.find_last_of('/');
  return slash == std::string::npos ? name : from.substr(0, slash + 1) + name;
}

}  // namespace

ConfigError::ConfigError(const std::string& f, const std::string& k, const std::string& problem)
    : std::runtime_error(f + (k.empty() ? "" : ": key '" + k + "'") + ": " + problem), file(f), key(k) {}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

namespace {
// A range's end: 1e300 and beyond stand for no bound (a value itself prints as it is).
std::string bound(double v) { return v >= 1e300 ? "inf" : v <= -1e300 ? "-inf" : fmt(v); }
}  // namespace

std::string Range::describe() const {
  return std::string(lo_open ? "(" : "[") + bound(lo) + ", " + bound(hi) + (hi_open || hi >= 1e300 ? ")" : "]");
}

TableReader::TableReader(const toml::table& t, std::string file, std::string prefix)
    : t_(&t), file_(std::move(file)), prefix_(std::move(prefix)) {}
TableReader::~TableReader() = default;
TableReader::TableReader(TableReader&&) noexcept = default;

std::string TableReader::full_key(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void TableReader::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(file_, full_key(key), problem);
}

bool TableReader::has(const std::string& key) const { return t_->contains(key); }

namespace {
// A number from an integer or float node; false if the node is neither.
bool as_number(const toml::node& n, double& v) {
  if (auto f = n.as_floating_point()) {
    v = f->get();
    return true;
  }
  if (auto i = n.as_integer()) {
    v = static_cast<double>(i->get());
    return true;
  }
  return false;
}
}  // namespace

double TableReader::number(const std::string& key, Range r) {
  const toml::node* n = t_->get(key);
  if (!n) fail(key, "missing; expected a number in " + r.describe());
  seen_.push_back(key);
  double v = 0;
  if (!as_number(*n, v)) fail(key, "is " + type_name(*n) + "; expected a number in " + r.describe());
  if (!std::isfinite(v)) fail(key, "is not finite; expected a number in " + r.describe());
  if (!r.contains(v)) fail(key, "= " + fmt(v) + " is out of range; allowed: " + r.describe());
  return v;
}

double TableReader::number_or(const std::string& key, double def, Range r) {
  return has(key) ? number(key, r) : (seen_.push_back(key), def);
}

long TableReader::integer(const std::string& key, long lo, long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const toml::node* n = t_->get(key);
  if (!n) fail(key, "missing; expected an integer in " + range);
  seen_.push_back(key);
  auto i = n->as_integer();
  if (!i) fail(key, "is " + type_name(*n) + "; expected an integer in " + range);
  const long v = static_cast<long>(i->get());
  if (v < lo || v > hi) fail(key, "= " + std::to_string(v) + " is out of range; allowed: " + range);
  return v;
}

long TableReader::integer_or(const std::string& key, long def, long lo, long hi) {
  return has(key) ? integer(key, lo, hi) : (seen_.push_back(key), def);
}

bool TableReader::boolean_or(const std::string& key, bool def) {
  seen_.push_back(key);
  const toml::node* n = t_->get(key);
  if (!n) return def;
  auto b = n->as_boolean();
  if (!b) fail(key, "is " + type_name(*n) + "; expected true or false");
  return b->get();
}

std::string TableReader::choice(const std::string& key, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  const toml::node* n = t_->get(key);
  if (!n) fail(key, "missing; expected one of " + list);
  seen_.push_back(key);
  auto s = n->as_string();
  if (!s) fail(key, "is " + type_name(*n) + "; expected one of " + list);
  if (std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end())
    fail(key, "= \"" + s->get() + "\" is not allowed; expected one of " + list);
  return s->get();
}

std::string TableReader::choice_or(const std::string& key, const std::string& def,
                                   const std::vector<std::string>& allowed) {
  return has(key) ? choice(key, allowed) : (seen_.push_back(key), def);
}

std::string TableReader::string_or(const std::string& key, const std::string& def) {
  seen_.push_back(key);
  const toml::node* n = t_->get(key);
  if (!n) return def;
  auto s = n->as_string();
  if (!s) fail(key, "is " + type_name(*n) + "; expected a string");
  return s->get();
}

bool is_plain_name(const std::string& s) {
  if (s.empty() || s.size() > kMaxNameLength) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && std::string(" _.,:@+=/()-").find(c) == std::string::npos) return false;
  return true;
}

std::string plain_name_rule() {
  return "allowed: 1 to " + std::to_string(kMaxNameLength) + " letters, digits, spaces and _ . , : @ + = / ( ) - (names are data)";
}

std::string TableReader::name_or(const std::string& key, const std::string& def) {
  const std::string name = string_or(key, def);
  if (!(name.empty() && def.empty()) && !is_plain_name(name)) {
    std::string shown;  // the name as far as it can be shown: control characters as '?'
    for (char c : name.substr(0, 60)) shown += std::iscntrl(static_cast<unsigned char>(c)) ? '?' : c;
    fail(key, "= \"" + shown + (name.size() > 60 ? "..." : "") + "\"; " + plain_name_rule());
  }
  return name;
}

namespace {
// `name` relative to the directory of the file `node` was parsed from (toml++ records it),
// else relative to `fallback`'s directory: a relative name means the same file whichever
// config includes the one that writes it.
std::string resolve_against(const toml::node& node, const std::string& name, const std::string& fallback) {
  return relative_to(node.source().path ? *node.source().path : fallback, name);
}
}  // namespace

std::string TableReader::path_or(const std::string& key, const std::string& def) {
  const std::string name = string_or(key, def);
  const toml::node* n = t_->get(key);
  return n ? resolve_against(*n, name, file_) : name;
}

std::vector<std::string> TableReader::paths_or(const std::string& key, const std::vector<std::string>& def) {
  std::vector<std::string> names = strings_or(key, def, {});
  if (const toml::node* n = t_->get(key))
    for (std::string& name : names) name = resolve_against(*n, name, file_);
  return names;
}

std::vector<double> TableReader::numbers(const std::string& key, int count, Range r) {
  const std::string expect = "expected an array of " + std::to_string(count) + " numbers in " + r.describe();
  const toml::node* n = t_->get(key);
  if (!n) fail(key, "missing; " + expect);
  seen_.push_back(key);
  auto a = n->as_array();
  if (!a) fail(key, "is " + type_name(*n) + "; " + expect);
  if (static_cast<int>(a->size()) != count)
    fail(key, "has " + std::to_string(a->size()) + " entries; " + expect);
  std::vector<double> out(count);
  for (int i = 0; i < count; ++i) {
    const std::string ki = key + "[" + std::to_string(i) + "]";
    if (!as_number(*a->get(i), out[i])) fail(ki, "is " + type_name(*a->get(i)) + "; " + expect);
    if (!std::isfinite(out[i])) fail(ki, "is not finite; allowed: " + r.describe());
    if (!r.contains(out[i])) fail(ki, "= " + fmt(out[i]) + " is out of range; allowed: " + r.describe());
  }
  return out;
}

std::vector<double> TableReader::number_list(const std::string& key, Range r) {
  const toml::node* n = t_->get(key);
  if (!n) fail(key, "missing; expected an array of numbers in " + r.describe());
  auto a = n->as_array();
  if (!a) fail(key, "is " + type_name(*n) + "; expected an array of numbers in " + r.describe());
  return numbers(key, static_cast<int>(a->size()), r);
}

std::vector<std::string> TableReader::strings_or(const std::string& key, const std::vector<std::string>& def,
                                                 const std::vector<std::string>& allowed) {
  seen_.push_back(key);
  const toml::node* n = t_->get(key);
  if (!n) return def;
  auto a = n->as_array();
  if (!a) fail(key, "is " + type_name(*n) + "; expected an array of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < a->size(); ++i) {
    const std::string ki = key + "[" + std::to_string(i) + "]";
    auto s = a->get(i)->as_string();
    if (!s) fail(ki, "is " + type_name(*a->get(i)) + "; expected a string");
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end()) {
      std::string list;
      for (const auto& x : allowed) list += (list.empty() ? "\"" : ", \"") + x + "\"";
      fail(ki, "= \"" + s->get() + "\" is not allowed; expected one of " + list);
    }
    out.push_back(s->get());
  }
  return out;
}

Eigen::Vector3d TableReader::vec3(const std::string& key, Range r) {
  const auto v = numbers(key, 3, r);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

bool parse_angle(const std::string& text, double& out) {
  std::string s;
  for (char ch : text)
    if (ch != ' ' && ch != '*') s += ch;
  if (s.size() < 2 || s.compare(s.size() - 2, 2, "pi") != 0) return false;
  std::string coef = s.substr(0, s.size() - 2);
  double c = 1.0;
  if (coef == "-") c = -1.0;
  else if (coef == "+" || coef.empty()) c = 1.0;
  else {
    try {
      size_t used = 0;
      c = std::stod(coef, &used);
      if (used != coef.size()) return false;
    } catch (...) {
      return false;
    }
  }
  out = c * 3.14159265358979323846;
  return std::isfinite(out);
}

std::vector<double> TableReader::angles(const std::string& key, int count) {
  const std::string expect = "expected an array of " + std::to_string(count) +
                             " angles in rad (numbers, or strings like \"pi\", \"-2pi\", \"0.5pi\")";
  const toml::node* n = t_->get(key);
  if (!n) fail(key, "missing; " + expect);
  seen_.push_back(key);
  auto a = n->as_array();
  if (!a || static_cast<int>(a->size()) != count)
    fail(key, (a ? "has " + std::to_string(a->size()) + " entries" : "is " + type_name(*n)) + "; " + expect);
  std::vector<double> out(count);
  for (int i = 0; i < count; ++i) {
    const toml::node& e = *a->get(i);
    const std::string ki = key + "[" + std::to_string(i) + "]";
    double v = 0;
    if (auto s = e.as_string()) {
      if (!parse_angle(s->get(), v)) fail(ki, "= \"" + s->get() + "\" is not an angle; " + expect);
    } else if (!as_number(e, v)) {
      fail(ki, "is " + type_name(e) + "; " + expect);
    }
    if (!std::isfinite(v) || std::abs(v) > 1e6) fail(ki, "is not a finite angle in [-1e6, 1e6] rad");
    out[i] = v;
  }
  return out;
}

Eigen::Vector3d TableReader::angles3(const std::string& key) {
  const std::vector<double> a = angles(key, 3);
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

TableReader TableReader::table(const std::string& key, bool optional) {
  static const toml::table empty;
  seen_.push_back(key);
  const toml::node* n = t_->get(key);
  if (!n) {
    if (optional) return TableReader(empty, file_, full_key(key));
    fail(key, "missing table [" + full_key(key) + "]");
  }
  auto t = n->as_table();
  if (!t) fail(key, "is " + type_name(*n) + "; expected a table [" + full_key(key) + "]");
  return TableReader(*t, file_, full_key(key));
}

std::vector<TableReader> TableReader::array_of_tables(const std::string& key) {
  seen_.push_back(key);
  std::vector<TableReader> out;
  const toml::node* n = t_->get(key);
  if (!n) return out;
  auto a = n->as_array();
  if (!a || !a->is_array_of_tables()) fail(key, "is " + type_name(*n) + "; expected an array of tables [[" + full_key(key) + "]]");
  for (size_t i = 0; i < a->size(); ++i)
    out.emplace_back(*a->get(i)->as_table(), file_, full_key(key) + "[" + std::to_string(i) + "]");
  return out;
}

void TableReader::finish() const {
  for (auto&& [k, v] : *t_) {
    const std::string key(k.str());
    if (std::find(seen_.begin(), seen_.end(), key) == seen_.end())
      fail(key, "unknown key (not part of the config format; a typo?)");
  }
}

namespace {
toml::table parse_toml(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);  // a regular file of bounded size (input_file.hpp)
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "", e.what());
  }
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    std::string where = b.line ? "line " + std::to_string(b.line) + ", column " + std::to_string(b.column) + ": " : "";
    throw ConfigError(path, "", "cannot parse TOML: " + where + std::string(e.description()));
  }
}

// Tables merge key by key; anything else in `over` replaces what `base` had. The nodes
// are moved, not copied: toml++ keeps a node's source file only on a move, and relative
// file names resolve against it (TableReader::path_or).
void merge_into(toml::table& base, toml::table&& over) {
  for (auto&& [k, v] : over) {
    toml::node* b = base.get(k);
    if (b && b->is_table() && v.is_table()) merge_into(*b->as_table(), std::move(*v.as_table()));
    else base.insert_or_assign(k, std::move(v));
  }
}

// `include = "other.toml"` (relative to the including file) starts from that file's
// tables; the including file overrides them. Study configs stay a few lines long.
toml::table load_with_includes(const std::string& path, int depth) {
  toml::table t = parse_toml(path);
  const toml::node* inc = t.get("include");
  if (!inc) return t;
  auto s = inc->as_string();
  if (!s) throw ConfigError(path, "include", "expected a file name (string)");
  if (depth > 8) throw ConfigError(path, "include", "nested more than 8 levels deep (a cycle?)");
  toml::table merged = load_with_includes(relative_to(path, s->get()), depth + 1);
  t.erase("include");
  merge_into(merged, std::move(t));
  return merged;
}
}  // namespace

TomlDocument::TomlDocument(const std::string& path) : path_(path), doc_(new toml::table(load_with_includes(path, 0))) {}

TomlDocument::~TomlDocument() { delete doc_; }

TableReader TomlDocument::root() const { return TableReader(*doc_, path_, ""); }

}  // namespace swingup
