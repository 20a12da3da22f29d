#include "html.hpp"

#include <cmath>
#include <cstdio>

#include "gnuplot.hpp"

namespace swingup::report {

void Html::section(const std::string& id, const std::string& title) {
  body << "<h2 id='" << id << "'>" << html_escape(title) << "</h2>\n";
  toc << "<li><a href='#" << id << "'>" << html_escape(title) << "</a></li>\n";
}

void Html::figure(const std::string& svg, const std::string& caption, const std::string& attrs) {
  body << "<figure" << (attrs.empty() ? "" : " " + attrs) << ">" << svg << "<figcaption>" << caption
       << "</figcaption></figure>\n";
}

std::string html_page(const std::string& title, const Html& h) {
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>" << html_escape(title)
       << "</title>\n<style>"
       << "body{font-family:sans-serif;margin:2em;max-width:1400px;color:#222}h2{border-bottom:1px solid #ccc;margin-top:2em}"
       << "table{border-collapse:collapse;font-size:0.9em}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}"
       << "td.n{text-align:right}figure{display:inline-block;margin:0.5em}figcaption{font-size:0.85em;color:#555;"
       << "max-width:60em}.row{display:flex;flex-wrap:wrap}tr.moved{background:#fdd}tr.better{background:#dfd}"
       << "ul.toc{padding:0}ul.toc li{display:inline;margin-right:1.2em}"
       << ".grid{display:grid;gap:0 0.3em;align-items:center;justify-content:start}.grid figure{margin:0}.colhead{text-align:center;font-weight:bold}"
       << ".rowhead{font-weight:bold;writing-mode:vertical-rl;transform:rotate(180deg);text-align:center}"
       << ".headline{font-size:1.2em;font-weight:bold}.warning{color:#a40000;font-weight:bold}pre{background:#f6f6f6;padding:1em;font-size:0.8em}"
       << ".legend span{margin-right:1.5em;white-space:nowrap}"
       << "</style></head><body>\n<h1>" << html_escape(title) << "</h1>\n<ul class='toc'>" << h.toc.str() << "</ul>\n"
       << h.body.str() << "</body></html>\n";
  return page.str();
}

std::string fmt(double v, const char* f) {
  if (!std::isfinite(v)) return "&ndash;";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double num(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

double num_at(const nlohmann::json& j, const std::string& key) {
  if (!j.is_object()) return NAN;
  const auto it = j.find(key);
  return it == j.end() ? NAN : num(*it);
}

std::string colour(size_t k) {
  static const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  return kColours[k % 6];
}

std::string legend_item(const std::string& colour, const std::string& name, const std::string& dash) {
  return "<span><svg width='28' height='10'><line x1='0' y1='5' x2='28' y2='5' stroke='" + colour +
         "' stroke-width='2.5'" + (dash.empty() ? "" : " stroke-dasharray='" + dash + "'") + "/></svg> " +
         html_escape(name) + "</span>";
}

}  // namespace swingup::report
