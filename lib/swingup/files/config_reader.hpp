#pragma once
// Validated reading of TOML tables (toml++). Every accessor names the file, the full
// key and the allowed range in its error; finish() rejects keys nobody read, so a typo
// in a config is an error rather than a silently ignored setting.
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "swingup/enum_names.hpp"

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace swingup {

/// A config that cannot be used. what() is the full message for the user.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& problem);
  std::string file, key;
};

/// Names (of sweeps, cases, plants, pipelines, scenarios, entries) are data: they reach
/// file names, HTML and gnuplot scripts, and none of them may mean anything there. A name
/// is 1 to kMaxNameLength characters of letters, digits, space and _ . , : @ + = / ( ) -
/// (docs/architecture.md, 'Rules the code keeps'); the readers refuse others (exit 2).
inline constexpr std::size_t kMaxNameLength = 200;
bool is_plain_name(const std::string& s);
/// The rule above as an error message's "allowed: ..." part.
std::string plain_name_rule();

/// Interval of allowed values; open or closed at each end.
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  static Range positive() { return {0.0, 1e300, true, false}; }
  static Range non_negative() { return {0.0, 1e300}; }
  static Range any() { return {-1e300, 1e300}; }
  static Range closed(double a, double b) { return {a, b}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
  bool contains(double v) const;
  std::string describe() const;
};

class TableReader {
 public:
  TableReader(const toml::table& t, std::string file, std::string prefix);
  ~TableReader();
  TableReader(TableReader&&) noexcept;

  bool has(const std::string& key) const;
  double number(const std::string& key, Range r);
  double number_or(const std::string& key, double def, Range r);
  long integer(const std::string& key, long lo, long hi);
  long integer_or(const std::string& key, long def, long lo, long hi);
  bool boolean_or(const std::string& key, bool def);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed);
  std::string choice_or(const std::string& key, const std::string& def,
                        const std::vector<std::string>& allowed);
  std::string string_or(const std::string& key, const std::string& def);
  /// A name (is_plain_name); "" when absent and def is "".
  std::string name_or(const std::string& key, const std::string& def);
  /// A file name written under `key`, resolved against the directory of the file that
  /// wrote it (an included file's own directory for a key it sets); absolute names and
  /// "" pass through.
  std::string path_or(const std::string& key, const std::string& def);
  /// The same for each element of an array of file names.
  std::vector<std::string> paths_or(const std::string& key, const std::vector<std::string>& def);
  /// A choice among an enum's names (enum_names.hpp).
  template <class E, std::size_t N>
  E enum_or(const std::string& key, E def, const Named<E> (&table)[N]) {
    return *parse_name(table, choice_or(key, name_of(table, def), names_of(table)));
  }
  /// Array of exactly n numbers, each in r.
  std::vector<double> numbers(const std::string& key, int n, Range r);
  Eigen::Vector3d vec3(const std::string& key, Range r);
  /// Array of any length of numbers, each in r (required).
  std::vector<double> number_list(const std::string& key, Range r);
  /// Array of strings; each must be in `allowed` unless it is empty.
  std::vector<std::string> strings_or(const std::string& key, const std::vector<std::string>& def,
                                      const std::vector<std::string>& allowed);
  /// Array of 3 angles: numbers in rad, or strings such as "pi", "-2pi", "0.5pi".
  Eigen::Vector3d angles3(const std::string& key);
  /// Array of exactly `count` angles, as angles3.
  std::vector<double> angles(const std::string& key, int count);
  /// Sub-table; required unless optional, in which case an empty table is read.
  TableReader table(const std::string& key, bool optional = false);
  /// Array of tables ([[key]] in TOML); empty if absent.
  std::vector<TableReader> array_of_tables(const std::string& key);
  /// Throws on any key of this table that no accessor read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  std::string full_key(const std::string& key) const;
  const std::string& file() const { return file_; }

 private:
  const toml::table* t_;
  std::string file_, prefix_;
  std::vector<std::string> seen_;
};

/// Parses a TOML file; a syntax error is a ConfigError with the line and column.
/// The table is owned by the returned handle.
class TomlDocument {
 public:
  explicit TomlDocument(const std::string& path);
  ~TomlDocument();
  TomlDocument(const TomlDocument&) = delete;
  TableReader root() const;

 private:
  std::string path_;
  toml::table* doc_;
};

/// Parses one angle: a number, or "[+-][number]pi".
bool parse_angle(const std::string& text, double& out);

}  // namespace swingup
