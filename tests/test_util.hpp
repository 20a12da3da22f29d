#pragma once
#include <catch2/catch.hpp>

#include <functional>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <array>
#include <random>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "swingup/invalid_option.hpp"
#include "swingup/io/config.hpp"
#include "swingup/simulation/closed_loop.hpp"
#include "swingup/model/model.hpp"
#include "swingup/model/problem.hpp"
#include "swingup/trajectory/trajectory.hpp"

namespace swingup::test {

inline Vec3 random_vec3(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Vec3(u(rng), u(rng), u(rng));
}

/// An eq. (6) vector of the paper's two Gaussian terms.
inline TrajectoryParams eq6_vector(double ts, std::array<double, 2> A, std::array<double, 2> t,
                                   std::array<double, 2> s, double k) {
  TrajectoryParams p;
  p.ts = ts;
  for (int i = 0; i < 2; ++i) p.A[i] = A[i], p.t[i] = t[i], p.s[i] = s[i];
  p.k = k;
  return p;
}

/// A smooth eq. (6) vector: moderate amplitudes, the passive links swing rather than
/// tumble, so the end state is well conditioned (f about 16-19 in the three cases).
inline TrajectoryParams smooth_vector() { return eq6_vector(2.7, {-1.0, 0.5}, {0.5, 1.2}, {0.3, 0.3}, 2.0); }

/// The paper's printed vector (32): the passive links tumble at 30-40 rad/s (f = 110 on
/// case 2 under this model, docs/paper-deviations.md, 'Published vectors (eq. 31-34)').
inline TrajectoryParams paper_vector_32() {
  return eq6_vector(2.86, {-6.8, 7.5151}, {0.0703, 0.6026}, {0.2320, 0.4164}, 4.5037);
}

/// Case 2 with the best eq. (6) vector alone (hybrid mode, seed 2: f = 1.79, the
/// passive links end 1.8 from upright): the set-up on which the closed-loop studies of
/// the paper's pipeline were first measured (Fig. 8, the state switch, the simulator's
/// agreement with eq. 10). The shipped case2.toml carries a terminal correction.
inline Config case2_eq6() {
  Config c = load_config(std::string(SWINGUP_SOURCE_DIR) + "/configs/case2.toml");
  TrajectoryParams& p = c.trajectory;
  p = TrajectoryParams{};
  p.ts = 2.706105970754272;
  p.A = {-0.12011296813103874, 0.5884790018865708};
  p.t = {2.5641667088920834, 1.2814605930975738};
  p.s = {0.4067015479286486, 0.42498221895149746};
  p.k = 2.9085559298504697;
  return c;
}

/// Eq. (10) integrated by the test itself, independently of PassivePredictor and its
/// ARKODE solver: classical fixed-step RK4 with n steps of h = t_s / n on
/// y = [q2, q3, dq2, dq3], driven by the eq. (6) reference q1(t), dq1(t), ddq1(t); the
/// passive rows of M ddq + H = 0 are solved for [ddq2, ddq3] by LU. Returns the full
/// states [q, dq] at t_k = k h, k = 0..n.
inline std::vector<Vec6> rk4_passive(const SwingUpProblem& pb, const TrajectoryParams& p, int n) {
  const PlantCoefficients c = coefficients(pb.plant);
  const ActiveTrajectory ref{p, pb.x0(0), pb.q_target(0)};
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  auto full = [&](double t, const Vec4& y) {
    const ReferenceSample r = ref(t);
    return (Vec6() << r.q, y(0), y(1), r.dq, y(2), y(3)).finished();
  };
  auto rhs = [&](double t, const Vec4& y) {
    const Vec6 x = full(t, y);
    const Vec3 q = x.head<3>(), dq = x.tail<3>();
    const Mat3 M = mass_matrix(c, q);
    const Eigen::Vector2d b = -bias(c, q, dq).tail<2>() - M.block<2, 1>(1, 0) * ref(t).ddq;
    const Eigen::Vector2d acc = M.block<2, 2>(1, 1).partialPivLu().solve(b);
    return (Vec4() << y(2), y(3), acc).finished();
  };
  const double h = p.ts / n;
  Vec4 y(pb.x0(1), pb.x0(2), pb.x0(4), pb.x0(5));
  std::vector<Vec6> out{full(0.0, y)};
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const Vec4 k1 = rhs(t, y), k2 = rhs(t + h / 2, y + h / 2 * k1), k3 = rhs(t + h / 2, y + h / 2 * k2),
               k4 = rhs(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    out.push_back(full((k + 1) * h, y));
  }
  return out;
}

/// `text` written as DIR/`name` in a new directory of its own under /tmp (remove_temp
/// removes both); configs that name other files there use absolute paths.
inline std::string write_temp(const std::string& name, const std::string& text) {
  char dir[] = "/tmp/swingup-test-XXXXXX";
  if (::mkdtemp(dir) == nullptr) throw std::runtime_error("mkdtemp failed");
  const std::string path = std::string(dir) + "/" + name;
  std::ofstream(path) << text;
  return path;
}
inline void remove_temp(const std::string& path) {
  std::remove(path.c_str());
  std::remove(path.substr(0, path.rfind('/')).c_str());
}

/// Writes `text` to a temporary file `name`, reads it with `read` and expects a
/// ConfigError whose message names the file, `where` (its key or line) and `what`.
inline void refused_file(const std::string& name, const std::string& text, const std::function<void(const std::string&)>& read,
                         const std::string& where, const std::string& what) {
  const std::string path = write_temp(name, text);
  try {
    read(path);
    FAIL("accepted: " << text);
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find(path) != std::string::npos);
    CHECK(m.find(where) != std::string::npos);
    CHECK(m.find(what) != std::string::npos);
  }
  remove_temp(path);
}

/// `o` with the trace kept (ClosedLoopOptions::record_trace), for tests that read it.
/// Checks that `change` applied to `base` makes its validate() throw InvalidOption naming
/// `field` (the message starting "Struct.field = ").
template <class Options>
void refused(const Options& base, const std::string& field, const std::function<void(Options&)>& change) {
  Options o = base;
  change(o);
  INFO(field);
  try {
    o.validate();
    FAIL("accepted");
  } catch (const InvalidOption& e) {
    CHECK(e.field == field);
    CHECK(std::string(e.what()).find(e.structure + "." + field + " = ") == 0);
  }
}

inline ClosedLoopOptions traced(ClosedLoopOptions o) {
  o.record_trace = true;
  return o;
}

}  // namespace swingup::test
