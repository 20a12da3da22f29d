#pragma once
// Building blocks of the report pages: the page under construction, number formatting
// and the colours shared by every figure.
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace swingup::report {

struct Html {
  std::ostringstream body, toc;
  void section(const std::string& id, const std::string& title);
  /// `attrs` are extra attributes of <figure> (data-x / data-y / data-limit) that the
  /// browser test reads to know which axis ranges are sensible.
  void figure(const std::string& svg, const std::string& caption, const std::string& attrs = "");
};

/// A whole page: head with the shared style sheet, a table of contents, the body.
std::string html_page(const std::string& title, const Html& h);

/// printf-style; "&ndash;" for a non-finite value.
std::string fmt(double v, const char* f = "%.3g");
/// The number in `j`, NaN if it is not one (null, missing metric).
double num(const nlohmann::json& j);
/// `j[key]` as a number, NaN when j is not an object or has no such key.
double num_at(const nlohmann::json& j, const std::string& key);

/// Colour of the k-th pipeline or series (cycles).
std::string colour(size_t k);
/// A coloured line sample and a name, for legends written in HTML.
std::string legend_item(const std::string& colour, const std::string& name, const std::string& dash = "");

}  // namespace swingup::report
