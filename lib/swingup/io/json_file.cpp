#include "swingup/io/json_file.hpp"

#include <unistd.h>

#include "swingup/io/atomic_file.hpp"

namespace swingup {

nlohmann::json parse_json(const std::string& text, const std::string& file) {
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

JsonLines read_json_lines(const std::string& path, TornTail tail, bool missing_ok) {
  JsonLines out;
  std::string all;
  try {
    all = read_file(path);
  } catch (const std::exception& e) {
    if (missing_ok && ::access(path.c_str(), F_OK) != 0) return out;
    throw ConfigError(path, "", e.what());
  }
  size_t start = 0;
  long line = 0;
  while (start < all.size()) {
    ++line;
    const size_t nl = all.find('\n', start);
    if (nl == std::string::npos) {  // no newline: the write was cut short
      if (tail == TornTail::Refuse)
        throw ConfigError(line_of(path, line), "", "is cut short (no newline at the end of the file)");
      out.torn_tail = true;
      break;
    }
    if (nl > start) {
      out.rows.push_back(parse_json(all.substr(start, nl - start), line_of(path, line)));
      out.lines.push_back(line);
    }
    start = nl + 1;
    out.complete_bytes = start;
  }
  return out;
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
