#include "swingup/files/json_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <fstream>

#include "swingup/files/atomic_file.hpp"
#include "swingup/files/gzip_file.hpp"
#include "swingup/files/input_file.hpp"

namespace swingup {

namespace {
// The deepest nesting of arrays and objects in `text`, strings skipped: measured before
// parsing, since copying, comparing or printing a deeper document recurses once a level.
size_t nesting_depth(const std::string& text, size_t stop_above) {
  size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if ((deepest = std::max(deepest, ++depth)) > stop_above) return deepest;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}
}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& file) {
  if (nesting_depth(text, kMaxJsonDepth) > kMaxJsonDepth)
    throw ConfigError(file, "", "nests arrays and objects more than " + std::to_string(kMaxJsonDepth) + " deep; allowed: at most that");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw ConfigError(file, "", std::string("cannot parse JSON: ") + e.what());
  }
}

nlohmann::json read_json_file(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception& e) {
    throw ConfigError(path, "", e.what());
  }
  return parse_json(text, path);
}

JsonLines for_each_json_line(const std::string& path, TornTail tail, bool missing_ok, const JsonLineVisitor& take) {
  JsonLines out;
  if (missing_ok && ::access(path.c_str(), F_OK) != 0) return out;
  std::string block, text;
  long line = 0;
  try {
    GzipReader in(path);  // gzip or plain: offsets are of the content
    while (in.next(block))
      for (size_t from = 0; from < block.size();) {
        const size_t nl = block.find('\n', from);
        text.append(block, from, nl == std::string::npos ? std::string::npos : nl - from);
        if (text.size() > kMaxLineBytes)
          throw ConfigError(line_of(path, line + 1), "", "is longer than " + describe_bytes(kMaxLineBytes) + "; allowed: at most that (a row is a few kB)");
        if (nl == std::string::npos) break;
        from = nl + 1;
        ++line;
        if (!text.empty()) {
          nlohmann::json row = parse_json(text, line_of(path, line));
          take(row, line, out.complete_bytes, text.size());
        }
        out.complete_bytes += text.size() + 1;
        text.clear();
      }
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const ConfigError*>(&e)) throw;
    throw ConfigError(path, "", e.what());
  }
  if (!text.empty()) {  // no newline: the write was cut short
    if (tail == TornTail::Refuse)
      throw ConfigError(line_of(path, line + 1), "", "is cut short (no newline at the end of the file)");
    out.torn_tail = true;
  }
  return out;
}

JsonLines read_json_lines(const std::string& path, TornTail tail, bool missing_ok) {
  JsonLines rows;
  const JsonLines end = for_each_json_line(path, tail, missing_ok, [&](nlohmann::json& row, long line, size_t, size_t) {
    rows.rows.push_back(std::move(row));
    rows.lines.push_back(line);
  });
  rows.complete_bytes = end.complete_bytes;
  rows.torn_tail = end.torn_tail;
  return rows;
}

const nlohmann::json& need(const nlohmann::json& j, const std::string& key, const std::string& file,
                           const std::string& where) {
  if (key.empty()) return j;
  if (!j.is_object() || !j.contains(key)) throw ConfigError(file, where + key, "missing");
  return j.at(key);
}

long need_integer(const nlohmann::json& j, const std::string& key, long lo, long hi, const std::string& file,
                  const std::string& where) {
  const nlohmann::json& v = need(j, key, file, where);
  const std::string allowed = "; allowed: an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (!v.is_number_integer()) throw ConfigError(file, where + key, "is " + std::string(v.type_name()) + allowed);
  bool fits;
  if (v.is_number_unsigned()) {
    const unsigned long long u = v.get<unsigned long long>();
    fits = u <= static_cast<unsigned long long>(hi) && (lo <= 0 || u >= static_cast<unsigned long long>(lo));
  } else {
    fits = v.get<long long>() >= lo && v.get<long long>() <= hi;
  }
  if (!fits) throw ConfigError(file, where + key, "= " + v.dump() + allowed);
  return v.get<long>();
}

double need_number(const nlohmann::json& j, const std::string& key, Range r, const std::string& file,
                   const std::string& where) {
  const nlohmann::json& v = need(j, key, file, where);
  if (!v.is_number() || !r.contains(v.get<double>()))
    throw ConfigError(file, where + key, "= " + v.dump() + "; allowed: a number in " + r.describe());
  return v.get<double>();
}

}  // namespace swingup
