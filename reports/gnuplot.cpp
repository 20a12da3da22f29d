#include "gnuplot.hpp"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "swingup/files/atomic_file.hpp"

namespace swingup::report {

std::string gnuplot_quoted(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    // A line break would end the command inside the string: control characters go.
    if (std::iscntrl(static_cast<unsigned char>(c))) o += ' ';
    else if (c == '\'') o += "''";  // a single quote inside a single-quoted string
    else if (std::string("@^_&~{}\\").find(c) != std::string::npos) o += std::string("\\") + c;  // enhanced text's markup
    else o += c;
  }
  return o + "'";
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string gnuplot_svg(const std::string& setup, const std::string& plot, const std::vector<Series>& series,
                        int width, int height) {
  char dir_template[] = "/tmp/swingup-plot-XXXXXX";
  const char* dir = ::mkdtemp(dir_template);
  if (!dir) throw std::runtime_error("cannot create a temporary directory for gnuplot");
  const std::string d = dir;
  std::string p = plot;
  for (size_t i = series.size(); i-- > 0;) {  // replace $10 before $1
    const std::string file = d + "/s" + std::to_string(i) + ".dat";
    std::ofstream out(file);
    out.precision(10);
    for (const auto& row : series[i].rows) {
      for (size_t k = 0; k < row.size(); ++k)  // missing beyond kMaxPlotted: gnuplot's autoscale would overflow
        out << (k ? " " : "") << (std::isfinite(row[k]) && std::abs(row[k]) <= kMaxPlotted ? row[k] : NAN);
      out << '\n';
    }
    const std::string tag = "$" + std::to_string(i);
    for (size_t pos; (pos = p.find(tag)) != std::string::npos;) p.replace(pos, tag.size(), "'" + file + "'");
  }
  const std::string svg = d + "/out.svg", script = d + "/plot.gp";
  {
    std::ofstream g(script);
    g << "set terminal svg size " << width << "," << height << " font 'sans,11' background rgb 'white'\n"
      << "set output '" << svg << "'\n"
      << "set datafile missing 'nan'\nset grid\nset key outside right top\n"
      // Plain numbers on every axis (no 10^{n} markup), so that readers and the browser
      // test see the ranges as written.
      << "set format x '%g'\nset format y '%g'\n"
      << setup << "\n" << p << "\n";
  }
  const std::string cmd = "gnuplot '" + script + "' 2>'" + d + "/err.txt'";
  const int rc = std::system(cmd.c_str());
  std::string text;
  try {
    text = read_file(svg);
  } catch (...) {
  }
  std::string err;
  try {
    err = read_file(d + "/err.txt");
  } catch (...) {
  }
  std::system(("rm -rf '" + d + "'").c_str());
  if (rc != 0 || text.empty())
    throw std::runtime_error("gnuplot failed (is gnuplot-nox installed? scripts/setup.sh installs it): " + err);
  // Drop the XML prolog so the SVG can be inlined in HTML.
  const size_t at = text.find("<svg");
  return compact_svg(at == std::string::npos ? text : text.substr(at));
}

namespace {
std::string tenths(long v) {
  const long a = v < 0 ? -v : v;
  std::string s = (v < 0 ? "-" : "") + std::to_string(a / 10);
  if (a % 10) s += "." + std::to_string(a % 10);
  return s;
}

// gnuplot's "M x,y L x,y ..." as relative moves in tenths of a pixel, h / v for the
// axis-parallel segments (steps, grid, ticks); anything else is left as it is.
std::string compact_path(const std::string& d) {
  std::string out;
  long cx = 0, cy = 0, sx = 0, sy = 0;
  const char* p = d.c_str();
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (!*p) return out;
    const char c = *p++;
    if (c == 'Z' || c == 'z') {
      out += 'z';
      cx = sx, cy = sy;
      continue;
    }
    if (c != 'M' && c != 'L') return d;
    char* end;
    const double x = std::strtod(p, &end);
    if (end == p || *end != ',') return d;
    p = end + 1;
    const double y = std::strtod(p, &end);
    if (end == p) return d;
    p = end;
    const long X = std::lround(x * 10), Y = std::lround(y * 10);
    if (c == 'M') {
      out += "M" + tenths(X) + "," + tenths(Y);
      sx = X, sy = Y;
    } else if (X == cx && Y == cy) {
      continue;
    } else if (Y == cy) {
      out += "h" + tenths(X - cx);
    } else if (X == cx) {
      out += "v" + tenths(Y - cy);
    } else {
      out += "l" + tenths(X - cx) + "," + tenths(Y - cy);
    }
    cx = X, cy = Y;
  }
}

// Copies `s` with runs of white space as one space, and none between tags.
std::string squeeze_space(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (!std::isspace(static_cast<unsigned char>(s[i]))) {
      o += s[i];
      continue;
    }
    size_t j = i;
    while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    const bool between_tags = o.empty() || j == s.size() || (o.back() == '>' && s[j] == '<');
    if (!between_tags) o += ' ';
    i = j - 1;
  }
  return o;
}

void erase_between(std::string& s, const std::string& open, const std::string& close) {
  const size_t a = s.find(open);
  const size_t b = a == std::string::npos ? a : s.find(close, a);
  if (b != std::string::npos) s.erase(a, b + close.size() - a);
}

// Groups that hold nothing (gnuplot opens one per pen change), innermost first.
std::string drop_empty_groups(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    if (s.compare(i, 3, "<g ") == 0 || s.compare(i, 3, "<g>") == 0) {
      const size_t close = s.find('>', i);
      if (close != std::string::npos && s.compare(close + 1, 4, "</g>") == 0) {
        i = close + 5;
        continue;
      }
    }
    o += s[i++];
  }
  return o;
}
}  // namespace

std::string compact_svg(const std::string& svg) {
  std::string s = squeeze_space(svg);
  erase_between(s, "<title>", "</title>");
  erase_between(s, "<desc>", "</desc>");
  // Point symbols and text boxes are defined per figure; without a use of them the
  // definitions are dead weight (and repeat their ids on every figure of a page).
  const size_t defs_end = s.find("</defs>");
  if (defs_end != std::string::npos && s.find("<use", defs_end) == std::string::npos &&
      s.find("url(#", defs_end) == std::string::npos)
    erase_between(s, "<defs>", "</defs>");
  std::string o;
  o.reserve(s.size());
  for (size_t i = 0; i < s.size();) {
    const size_t at = s.find(" d='", i);
    if (at == std::string::npos) {
      o.append(s, i, std::string::npos);
      break;
    }
    const size_t end = s.find('\'', at + 4);
    if (end == std::string::npos) {
      o.append(s, i, std::string::npos);
      break;
    }
    o.append(s, i, at + 4 - i);
    o += compact_path(s.substr(at + 4, end - at - 4));
    i = end;
  }
  for (std::string prev; prev != o;) prev = o, o = drop_empty_groups(o);
  return o;
}

std::vector<double> log_axis_ticks(double lo, double hi) {
  if (!(lo > 0) || !(hi > lo)) return {};
  auto ticks = [lo, hi](std::initializer_list<double> mantissas) {
    std::vector<double> t;
    for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= static_cast<int>(std::ceil(std::log10(hi))); ++e)
      for (double m : mantissas) {
        const double v = m * std::pow(10.0, e);
        if (v >= lo && v <= hi) t.push_back(v);
      }
    return t;
  };
  std::vector<double> t = ticks({1.0, 2.0, 5.0});
  if (const std::vector<double> decades = ticks({1.0}); t.size() > 4 && decades.size() >= 2) t = decades;
  if (t.size() < 2) t = ticks({1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0});
  if (t.size() > 6) {  // every other one, or every third ... : at most six labels (a chain's 1e-13 to 100)
    const size_t stride = (t.size() + 5) / 6;
    std::vector<double> thinned;
    for (size_t i = 0; i < t.size(); i += stride) thinned.push_back(t[i]);
    t = thinned;
  }
  if (t.size() < 2) {  // within one step of the 1..9 ladder: the ends, rounded inwards
    const double p = std::pow(10.0, std::floor(std::log10(lo)) - 1);
    t = {std::ceil(lo / p) * p, std::floor(hi / p) * p};
    if (!(t[1] > t[0])) return {};
  }
  return t;
}

}  // namespace swingup::report
