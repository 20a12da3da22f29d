#include "swingup/control/dfki_tvlqr.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "swingup/invalid_option.hpp"
#include "swingup/numerics/riccati.hpp"

namespace swingup {

void DfkiTvlqrParams::validate() const {
  const char* S = "DfkiTvlqrParams";
  for (int i = 0; i < 4; ++i) {
    require_option(Q(i) >= 0 && Q(i) < 1e12, S, "Q", Q(i), "[0, 1e12)");
    require_option(lqr_Q(i) >= 0 && lqr_Q(i) < 1e12, S, "lqr_Q", lqr_Q(i), "[0, 1e12)");
    require_option(switch_eps(i) >= 0 && switch_eps(i) < 1e6, S, "switch_eps", switch_eps(i), "[0, 1e6)");
  }
  require_option(R > 0 && R < 1e12, S, "R", R, "(0, 1e12)");
  require_option(lqr_R > 0 && lqr_R < 1e12, S, "lqr_R", lqr_R, "(0, 1e12)");
  require_option(Qf_scale >= 0 && Qf_scale < 1e12, S, "Qf_scale", Qf_scale, "[0, 1e12)");
  require_option(cost_cut > 0, S, "cost_cut", cost_cut, "(0, inf)");
  require_option(segments >= 1 && segments <= 100000, S, "segments", segments, "[1, 100000]");
  for (int j = 0; j < 2; ++j) require_option(torque_limit(j) >= 0 && torque_limit(j) < 1e6, S, "torque_limit", torque_limit(j), "[0, 1e6)");
}

size_t PiecewiseCubic::piece(double t) const {
  size_t k = 0;
  while (k + 1 < t_last.size() && t_last[k] < t) ++k;
  return k;
}

double PiecewiseCubic::at(size_t k, double t) const {
  const double s = t - t0[k];
  const Eigen::Vector4d& a = c[k];
  return a(0) + s * (a(1) + s * (a(2) + s * a(3)));
}

PiecewiseCubic fit_piecewise_cubic(const std::vector<double>& t, const std::vector<double>& y, int segments) {
  const size_t n = t.size(), m = static_cast<size_t>(segments);
  PiecewiseCubic f;
  const bool zero = std::all_of(y.begin(), y.end(), [](double v) { return v == 0; });
  for (size_t k = 0, first = 0; k < m; ++k) {  // numpy's array_split: the first n % m pieces one longer
    const size_t len = n / m + (k < n % m ? 1 : 0), last = first + len - 1;
    Eigen::MatrixXd V(len, 4);
    Eigen::VectorXd b(len);
    for (size_t i = 0; i < len; ++i) {
      const double s = t[first + i] - t[first];
      V.row(i) << 1, s, s * s, s * s * s;
      b(i) = y[first + i];
    }
    f.t0.push_back(t[first]);
    f.t_last.push_back(t[last]);
    f.c.push_back(zero ? Eigen::Vector4d::Zero() : Eigen::Vector4d(V.colPivHouseholderQr().solve(b)));
    first = last + 1;
  }
  return f;
}

namespace {
// The goal's LQR on the frictionless model: continuous Riccati, both joints' inputs (the
// passive one's column of B is zero, so its row of K is).
void design_goal_lqr(const ChainModel<2>& model, DfkiTvlqr& d) {
  const PlantLinearisation<2> lin = linearise(model, d.goal, Eigen::Vector2d::Zero());
  const CareSolution s = solve_care(lin.A, lin.B, d.p.lqr_Q.asDiagonal().toDenseMatrix(), Eigen::Matrix2d::Identity() * d.p.lqr_R);
  d.lqr_K = s.K;
  d.lqr_S = s.P;
}

// Their iterative_riccati on the trajectory's grid: K_i for i < N - 1, K_(N-1) = 0.
std::vector<Eigen::Matrix<double, 2, 4>> riccati_gains(const ChainModel<2>& model, const DfkiTrajectory& tr, const DfkiTvlqr& d) {
  const size_t N = tr.t.size();
  const double dt = (tr.t.back() - tr.t.front()) / static_cast<double>(N - 1);
  const Eigen::Matrix4d Q = d.p.Q.asDiagonal();
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * d.p.R;
  Eigen::Matrix4d P = d.p.Qf_from_lqr ? d.lqr_S : Eigen::Matrix4d(d.p.Qf_scale * Q);
  std::vector<Eigen::Matrix<double, 2, 4>> K(N, Eigen::Matrix<double, 2, 4>::Zero());
  for (size_t i = N - 1; i-- > 0;) {
    const PlantLinearisation<2> lin = linearise(model, tr.x[i], tr.u[i]);
    const Eigen::Matrix4d A = Eigen::Matrix4d::Identity() + dt * lin.A;
    const Eigen::Matrix<double, 4, 2> B = dt * lin.B;
    K[i] = (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
    P = Q + A.transpose() * P * (A - B * K[i]);
  }
  return K;
}
}  // namespace

DfkiTvlqr design_dfki_tvlqr(const ChainModel<2>& model, const DfkiTrajectory& tr, const DfkiTvlqrParams& p) {
  p.validate();
  if (tr.t.size() < static_cast<size_t>(4 * p.segments) || tr.x.size() != tr.t.size() || tr.u.size() != tr.t.size())
    throw InvalidOption("DfkiTvlqrParams", "segments", p.segments, "at most a quarter of the trajectory's samples (" +
                                                                         std::to_string(tr.t.size()) + ")");
  DfkiTvlqr d;
  d.p = p;
  d.t_max = tr.t.back();
  design_goal_lqr(model, d);
  const std::vector<Eigen::Matrix<double, 2, 4>> K = riccati_gains(model, tr, d);
  std::vector<double> y(tr.t.size());
  for (int i = 0; i < 4; ++i) {
    for (size_t k = 0; k < y.size(); ++k) y[k] = tr.x[k](i);
    d.X[i] = fit_piecewise_cubic(tr.t, y, p.segments);
  }
  for (int j = 0; j < 2; ++j) {
    for (size_t k = 0; k < y.size(); ++k) y[k] = tr.u[k](j);
    d.U[j] = fit_piecewise_cubic(tr.t, y, p.segments);
    for (int i = 0; i < 4; ++i) {
      for (size_t k = 0; k < y.size(); ++k) y[k] = K[k](j, i);
      d.K[4 * j + i] = fit_piecewise_cubic(tr.t, y, p.segments);
    }
  }
  return d;
}

namespace {
constexpr double kTwoPi = 2 * M_PI;
double mod(double a, double m) { return a - m * std::floor(a / m); }  // Python's %: [0, m)
}  // namespace

Eigen::Vector2d DfkiTvlqrController::command(double t, const Eigen::Vector4d& x) {
  const DfkiTvlqrParams& p = d->p;
  const Eigen::Vector4d top = wrap_angles_top(x);
  if (!lqr) lqr = ((top - d->goal).cwiseAbs() - p.switch_eps).maxCoeff() <= 0;
  Eigen::Vector2d u;
  if (lqr) {
    const Eigen::Vector4d y = top - d->goal;
    u = y.dot(d->lqr_S * y) > p.cost_cut ? Eigen::Vector2d::Zero() : Eigen::Vector2d(-d->lqr_K * y);
  } else {
    const double tt = std::min(t, d->t_max);
    const size_t k = d->X[0].piece(tt);  // every series' (DfkiTvlqr)
    Eigen::Vector4d e;
    for (int i = 0; i < 4; ++i) e(i) = x(i) - d->X[i].at(k, tt);
    e(0) = mod(e(0) + M_PI, kTwoPi) - M_PI, e(1) = mod(e(1) + M_PI, kTwoPi) - M_PI;  // their wrap_angles_diff
    for (int j = 0; j < 2; ++j) {
      u(j) = d->U[j].at(k, tt);
      for (int i = 0; i < 4; ++i) u(j) -= d->K[4 * j + i].at(k, tt) * e(i);
    }
  }
  return u.cwiseMax(-p.torque_limit).cwiseMin(p.torque_limit);
}

}  // namespace swingup
