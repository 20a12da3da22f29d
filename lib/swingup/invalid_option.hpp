#pragma once
// The error of an options struct's validate() (the habit of Ceres' Solver::Options::IsValid):
// the struct, the field, its value and the allowed range. The TOML readers turn it into a
// ConfigError naming the file and the key; the command line exits 2 on it; a library
// caller gets it from the entry point it called.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

namespace swingup {

class InvalidOption : public std::invalid_argument {
 public:
  InvalidOption(std::string structure_, std::string field_, double value_, std::string range_)
      : std::invalid_argument(structure_ + "." + field_ + " = " + number(value_) + ": allowed " + range_),
        structure(std::move(structure_)), field(std::move(field_)), value(value_), range(std::move(range_)) {}
  std::string structure, field;
  double value;
  std::string range;
  /// "= value; allowed: range", for a reader that names the key itself.
  std::string problem() const { return "= " + number(value) + "; allowed: " + range; }

 private:
  static std::string number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
  }
};

/// Throws InvalidOption(structure, field, v, range) unless `ok`.
inline void require_option(bool ok, const char* structure, const char* field, double v, const std::string& range) {
  if (!ok) throw InvalidOption(structure, field, v, range);
}

}  // namespace swingup
