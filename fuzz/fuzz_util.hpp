#pragma once
// What the fuzz harnesses share: a scratch directory for inputs that the readers take as
// files, and the contract under test: bad input is a ConfigError, nothing else escapes.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "swingup/files/config_reader.hpp"

namespace swingup::fuzz {

inline std::string& scratch_path() {
  static std::string dir;
  return dir;
}
inline void remove_scratch() {
  std::error_code ec;
  std::filesystem::remove_all(scratch_path(), ec);
}
/// A directory of this process's own, removed at exit.
inline const std::string& scratch_dir() {
  if (scratch_path().empty()) {
    char tmpl[] = "/tmp/swingup-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl)) std::abort();
    scratch_path() = tmpl;
    std::atexit(remove_scratch);
  }
  return scratch_path();
}
/// Writes bytes to scratch_dir()/name and returns its path.
inline std::string write_scratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
  return path;
}
/// Runs f; a ConfigError (documented bad input, exit 2) is fine, anything else escapes
/// to libFuzzer and counts as a crash.
template <class F>
void bad_input_is_config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError&) {
  }
}

}  // namespace swingup::fuzz
