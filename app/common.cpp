// Options and helpers every subcommand shares (swingup and swingup-collocate).
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "commands.hpp"

namespace swingup::cli {

CLI::Validator in_range_of(double lo, double hi, bool integer, bool lo_open) {
  std::ostringstream d;
  d << (integer ? "INT" : "FLOAT") << " in " << (lo_open ? "(" : "[") << lo << " - " << hi << "]";
  const std::string range = d.str();
  return CLI::Validator(
      [lo, hi, lo_open, integer, range](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        // An integer as CLI11 converts it (base 0: "010" is 8), so the value checked is the value used.
        const double v = integer ? static_cast<double>(std::strtoll(text.c_str(), &end, 0)) : std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return "Value " + text + " is not a number; allowed: " + range;
        if (!std::isfinite(v) || v < lo || (lo_open && v == lo) || v > hi) return "Value " + text + " not in range; allowed: " + range;
        return std::string();
      },
      range);
}

CLI::Validator seed_range() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
        if (digits && (text.size() < 20 || text <= "18446744073709551615")) return "";
        return "= " + text + " is out of range; allowed: an integer from 0 to 18446744073709551615 (2^64 - 1)";
      },
      "0 to 2^64-1");
}

void add_common_options(CLI::App& sub, CommonOptions& o, bool config_required) {
  auto* c = sub.add_option("--config", o.config, "config file (TOML), e.g. configs/case2.toml");
  if (config_required) c->required();
  sub.add_option("--seed", o.seed, "random seed (same seed, same numbers), 0 to 2^64 - 1")
      ->check(seed_range())
      ->capture_default_str();
  sub.add_option("--threads", o.threads, "OpenMP threads (0: all cores)")
      ->check(in_range(0, 1024))
      ->capture_default_str();
  sub.add_flag("--quiet", o.quiet, "no progress or summary on the terminal");
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace swingup::cli
