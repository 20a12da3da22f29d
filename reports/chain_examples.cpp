// Example runs of a chain sweep (docs/plants.md, 'Sweeps'): the nominal plant of each case
// under each pipeline, one panel per joint's angle with the nominal's own, then the
// velocities and the actuated joint's torque.
#include <cmath>
#include <functional>
#include <string>

#include "chain_sweep.hpp"
#include "gnuplot.hpp"
#include "plot_data.hpp"
#include "sections.hpp"

namespace swingup::report {

namespace {
constexpr int kW = 340, kH = 260;
constexpr size_t kBuckets = (kW - 70) / 2;
const std::string kKey = "set key outside bottom center horizontal\n";

Series curve(const std::vector<ChainTraceRow>& tr, const std::function<double(const ChainTraceRow&)>& f) {
  std::vector<double> t, v;
  for (const ChainTraceRow& r : tr) t.push_back(r.t), v.push_back(f(r));
  return {"", decimate_minmax(t, v, kBuckets)};
}

std::string hand_over(double t) {
  const std::string s = std::to_string(t);
  return "set arrow from " + s + ", graph 0 to " + s + ", graph 1 nohead dt 2 lc rgb 'black'\nset label 'LQR' at " + s +
         ", graph 0.95 offset 0.5,0\n";
}

// A coordinate's unit: an angle's, or a position's (a cart-pole's cart).
std::string unit(const mc::ChainExample& ex, int j, const char* angle, const char* position) {
  return ex.angle[j] ? angle : position;
}

void joint_figure(Html& h, const mc::ChainExample& ex, int j) {
  const std::string q = "q" + std::to_string(j + 1);
  const auto at = [j](const ChainTraceRow& r) { return r.x[j]; };
  h.figure(gnuplot_svg(kKey + hand_over(ex.switch_time) + "set xlabel 't [s]'\nset ylabel '" + q + " [" + unit(ex, j, "rad", "m") + "]'",
                       "plot $0 u 1:2 w l lw 2 lc rgb '" + colour(j) + "' t '" + q + "', $1 u 1:2 w l lw 1.5 dt 3 lc rgb 'black' t 'nominal'",
                       {curve(ex.trace, at), curve(ex.reference, at)}, kW, kH),
           unit(ex, j, "joint ", "coordinate ") + std::to_string(j + 1) + (j == ex.actuated_joint ? " (actuated)" : " (passive)") + ": " +
               unit(ex, j, "angle", "position") + " and the nominal's",
           "data-y='angle'");
}

void velocity_figure(Html& h, const mc::ChainExample& ex) {
  std::vector<Series> s;
  std::string plot = "plot ";
  for (int j = 0; j < ex.links; ++j) {
    s.push_back(curve(ex.trace, [j, &ex](const ChainTraceRow& r) { return r.x[ex.links + j]; }));
    plot += std::string(j ? ", " : "") + "$" + std::to_string(j) + " u 1:2 w l lw 2 lc rgb '" + colour(j) + "' t 'dq" +
            std::to_string(j + 1) + "'";
  }
  std::string units;
  for (int j = 0; j < ex.links; ++j)
    if (units.find(unit(ex, j, "rad/s", "m/s")) == std::string::npos) units += (units.empty() ? "" : ", ") + unit(ex, j, "rad/s", "m/s");
  h.figure(gnuplot_svg(kKey + hand_over(ex.switch_time) + "set xlabel 't [s]'\nset ylabel 'velocity [" + units + "]'", plot, s, kW, kH),
           "velocities", "data-y='velocity'");
}

void torque_figure(Html& h, const mc::ChainExample& ex) {
  std::vector<ChainTraceRow> flown(ex.trace.begin(), ex.trace.end() - (ex.trace.empty() ? 0 : 1));  // the last row holds no torque
  const std::string tau = "tau" + std::to_string(ex.actuated_joint + 1);
  const std::string u = unit(ex, ex.actuated_joint, "N m", "N");
  std::string plot = "plot $0 u 1:2 w l lw 1 lc rgb '" + colour(1) + "' t 'command', $1 u 1:2 w l lw 2 lc rgb '" + colour(0) +
                     "' t 'applied'";
  std::string setup = kKey + hand_over(ex.switch_time) + "set xlabel 't [s]'\nset ylabel '" + tau + " [" + u + "]'\n";
  std::string what = unit(ex, ex.actuated_joint, "torque on joint ", "force on coordinate ") + std::to_string(ex.actuated_joint + 1);
  std::string attrs = "data-y='torque'";
  if (ex.torque_limit > 0) {
    const std::string l = std::to_string(ex.torque_limit);
    plot += ", " + l + " w l lw 1.5 dt 2 lc rgb 'black' t 'limit', -" + l + " w l lw 1.5 dt 2 lc rgb 'black' notitle";
    setup += "set yrange [" + std::to_string(-1.2 * ex.torque_limit) + ":" + std::to_string(1.2 * ex.torque_limit) + "]\n";
    what += "; dashed: the limit &plusmn;" + fmt(ex.torque_limit) + " " + u;
    attrs += " data-limit='" + l + "'";
  }
  h.figure(gnuplot_svg(setup, plot,
                       {curve(flown, [](const ChainTraceRow& r) { return r.command; }),
                        curve(flown, [](const ChainTraceRow& r) { return r.applied; })},
                       kW, kH),
           what, attrs);
}
}  // namespace

void chain_examples_section(Html& h, const mc::ChainSweepConfig& s) {
  h.section("examples", "Example runs (nominal plant)");
  h.body << "<p>Each case's nominal plant from the nominal's start; the dashed line marks the nominal's end, where the "
            "goal's LQR takes over.</p>\n";
  for (size_t c = 0; c < s.cases.size(); ++c)
    for (const std::string& pipeline : s.pipelines) {
      const mc::ChainExample ex = mc::chain_example(s, c, pipeline);
      h.body << "<h3>" << html_escape(ex.plant + ", " + pipeline + " + LQR: " + (ex.result.success ? "stabilised" : "failed")) << "</h3>\n"
             << "<div class='row'>";
      for (int j = 0; j < ex.links; ++j) joint_figure(h, ex, j);
      velocity_figure(h, ex);
      torque_figure(h, ex);
      h.body << "</div>\n";
    }
}

}  // namespace swingup::report
