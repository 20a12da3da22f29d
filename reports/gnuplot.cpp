#include "gnuplot.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "swingup/io/atomic_file.hpp"

namespace swingup::report {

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
      for (size_t k = 0; k < row.size(); ++k) out << (k ? " " : "") << (std::isfinite(row[k]) ? row[k] : NAN);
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
  return at == std::string::npos ? text : text.substr(at);
}

}  // namespace swingup::report
