#pragma once
// Checked reading of the JSON files the program reads back (params files, sweep
// manifests, trials and journals, summaries, roa.json). Nothing from the JSON library
// escapes: a file that cannot be read or parsed, a missing key, a value of the wrong
// type or out of range is a ConfigError naming the file, the key (or the line) and
// what was expected, so the program exits with code 2 and a message, never with an
// exception from nlohmann or undefined behaviour from a const operator[].
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "swingup/files/config_reader.hpp"

namespace swingup {

/// Arrays and objects nested deeper than this are refused (the files the program writes
/// nest fewer than ten levels).
inline constexpr size_t kMaxJsonDepth = 100;
/// Parses JSON text from `file` (for a JSON Lines row: line_of(path, n)). Syntax errors,
/// nesting deeper than kMaxJsonDepth and numbers out of the double range (1e999) are
/// ConfigErrors.
nlohmann::json parse_json(const std::string& text, const std::string& file);
/// "PATH line N": how errors name a row of a JSON Lines file.
inline std::string line_of(const std::string& path, long line) { return path + " line " + std::to_string(line); }
/// Reads and parses a whole file (ConfigError if it is missing, unreadable or not JSON).
nlohmann::json read_json_file(const std::string& path);

/// The rows of a JSON Lines file, each with its 1-based line number.
struct JsonLines {
  std::vector<nlohmann::json> rows;
  std::vector<long> lines;
  size_t complete_bytes = 0;  ///< bytes up to and including the last newline
  bool torn_tail = false;     ///< the file ends in a line without a newline (dropped)
};
enum class TornTail { Refuse, Drop };
/// Every line must parse (ConfigError naming the file and the line); an empty line is
/// skipped. A last line without a newline is refused, or dropped with TornTail::Drop
/// (a journal cut short by a kill). A missing file gives no rows if missing_ok.
JsonLines read_json_lines(const std::string& path, TornTail tail, bool missing_ok);
/// The same, one row at a time and none kept: `take` gets each parsed row with its line
/// number and its bytes [offset, offset + length) in the file (the newline not counted).
/// Returns rows empty, with complete_bytes and torn_tail set.
using JsonLineVisitor = std::function<void(nlohmann::json& row, long line, size_t offset, size_t length)>;
JsonLines for_each_json_line(const std::string& path, TornTail tail, bool missing_ok, const JsonLineVisitor& take);

class GzipReader;
/// The same rows pulled one at a time (a merge reads several files in step): next() gives
/// the next parsed row, its line and its bytes, false at the end. Errors as above; a
/// line over kMaxLineBytes is refused. A missing file is an error.
class JsonLineReader {
 public:
  JsonLineReader(const std::string& path, TornTail tail);
  ~JsonLineReader();
  JsonLineReader(JsonLineReader&&) noexcept;
  bool next(nlohmann::json& row, long& line, size_t& offset, size_t& length);
  size_t complete_bytes() const { return complete_; }  ///< bytes up to and including the last newline read
  bool torn_tail() const { return torn_; }             ///< after the end: the last line had no newline (dropped)
  const std::string& path() const { return path_; }

 private:
  bool fill();  // more of the file into buf_; false at its end
  std::string path_;
  TornTail tail_;
  std::unique_ptr<GzipReader> in_;
  std::string buf_, block_;
  size_t from_ = 0, complete_ = 0;
  long line_ = 0;
  bool torn_ = false;
};

/// j[key] of an object, or ConfigError(file, where + key, "missing").
const nlohmann::json& need(const nlohmann::json& j, const std::string& key, const std::string& file,
                           const std::string& where = "");
/// j[key] converted to T, or ConfigError naming the key and the type found.
template <class T>
T need_as(const nlohmann::json& j, const std::string& key, const std::string& file, const std::string& where = "") {
  const nlohmann::json& v = need(j, key, file, where);
  try {
    if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) throw std::invalid_argument("");
    } else if constexpr (std::is_integral_v<T>) {
      if (!v.is_number_integer()) throw std::invalid_argument("");
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!v.is_number()) throw std::invalid_argument("");
    }
    return v.get<T>();
  } catch (const std::exception&) {
    throw ConfigError(file, where + key, "has the wrong type (" + std::string(v.type_name()) + ")");
  }
}
/// An integer in [lo, hi].
long need_integer(const nlohmann::json& j, const std::string& key, long lo, long hi, const std::string& file,
                  const std::string& where = "");
/// A finite number in r.
double need_number(const nlohmann::json& j, const std::string& key, Range r, const std::string& file,
                   const std::string& where = "");

}  // namespace swingup
