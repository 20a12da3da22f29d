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

JsonLineReader::JsonLineReader(const std::string& path, TornTail tail) : path_(path), tail_(tail) {
  try {
    in_ = std::make_unique<GzipReader>(path);  // gzip or plain: offsets are of the content
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "", e.what());
  }
}
JsonLineReader::~JsonLineReader() = default;
JsonLineReader::JsonLineReader(JsonLineReader&&) noexcept = default;

bool JsonLineReader::fill() {
  buf_.erase(0, from_), from_ = 0;
  try {
    if (!in_->next(block_)) return false;
  } catch (const std::runtime_error& e) {
    throw ConfigError(path_, "", e.what());
  }
  buf_ += block_;
  return true;
}

bool JsonLineReader::next(nlohmann::json& row, long& line, size_t& offset, size_t& length) {
  for (;;) {
    const size_t nl = buf_.find('\n', from_);
    if (nl == std::string::npos) {
      if (buf_.size() - from_ > kMaxLineBytes)
        throw ConfigError(line_of(path_, line_ + 1), "", "is longer than " + describe_bytes(kMaxLineBytes) + "; allowed: at most that (a row is a few kB)");
      if (fill()) continue;
      if (buf_.empty()) return false;
      if (tail_ == TornTail::Refuse)  // no newline: the write was cut short
        throw ConfigError(line_of(path_, line_ + 1), "", "is cut short (no newline at the end of the file)");
      torn_ = true, buf_.clear();
      return false;
    }
    const size_t at = complete_, n = nl - from_;
    if (n > kMaxLineBytes)
      throw ConfigError(line_of(path_, line_ + 1), "", "is longer than " + describe_bytes(kMaxLineBytes) + "; allowed: at most that (a row is a few kB)");
    complete_ += n + 1, ++line_;
    const size_t start = from_;
    from_ = nl + 1;
    if (n == 0) continue;
    row = parse_json(buf_.substr(start, n), line_of(path_, line_));
    line = line_, offset = at, length = n;
    return true;
  }
}

JsonLines for_each_json_line(const std::string& path, TornTail tail, bool missing_ok, const JsonLineVisitor& take) {
  JsonLines out;
  if (missing_ok && ::access(path.c_str(), F_OK) != 0) return out;
  JsonLineReader in(path, tail);
  nlohmann::json row;
  long line = 0;
  size_t offset = 0, length = 0;
  while (in.next(row, line, offset, length)) take(row, line, offset, length);
  out.complete_bytes = in.complete_bytes();
  out.torn_tail = in.torn_tail();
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
