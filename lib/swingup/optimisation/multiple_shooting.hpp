#pragma once
// Direct multiple shooting on the control grid, generic over dx/dt = f(x, u) with a
// scalar input held constant over each sample (a zero-order hold), for Ipopt (beyond
// the paper).
//
// Why shooting and not a collocation polynomial: the controllers hold each command
// for one sample, so a nominal whose torque is piecewise constant on that grid is one
// the closed loop can apply exactly; and each sample's end state is an integration
// (rk4.hpp: `steps` fixed RK4 steps per sample), so the transcription's defect is the
// integration error of that method, which the re-integration check measures and the
// step count controls (docs/collocation.md). Hermite-Simpson on a uniform mesh, tried
// first, did not verify to 1e-6 even at 600 intervals (docs/collocation.md, 'Why not
// Hermite-Simpson').
//
// Variables z = [x_0 .. x_K, v_0 .. v_K, T, (s)]: the N samples of h = T / N are
// grouped into K segments of `segment` samples (the last may be shorter); x_k is the
// state at the start of segment k, v_k the torque at that instant. The torque is
// linear in time between the knots v_k and v_k+1, and each sample holds its mean over
// the sample (the value at the sample's midpoint): piecewise constant on the control
// grid, so a zero-order hold applies it exactly, with a smooth envelope and 1/segment
// as many inputs. T is the free final time; s the Peak objective's epigraph variable.
// Constraints, per segment: x_k+1 - Phi_k(x_k, v_k, v_k+1, T) = 0 (NX rows), Phi_k the
// RK4 map over the segment's samples (`steps` steps each); for Peak also v_k - s <= 0
// and v_k + s >= 0 (the held values lie between knots, so they obey the same bound).
// The boundary states, the input bound and the window of T are variable bounds. The
// Jacobian is exact: the RK4 map's derivatives carried through its stages from the
// model's analytic linearisation. The Hessian is Ipopt's limited-memory approximation.
#include "swingup/optimisation/collocation_types.hpp"
#include "swingup/simulation/rk4.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace swingup::collocation {

template <int NX, class F>
class ShootingNlp : public Ipopt::TNLP {
 public:
  using Vec = Eigen::Matrix<double, NX, 1>;
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;
  static constexpr int P = NX + 3;  // a segment's parameters: x_k, v_k, v_k+1, T
  using Row = Eigen::Matrix<double, 1, P>;
  using SegSens = Eigen::Matrix<double, NX, P>;

  ShootingNlp(F f, const Vec& x0, const Vec& xf, const ShootingSetup& s, const Samples<NX>& guess)
      : f_(f), x0_(x0), xf_(xf), s_(s), N_(guess.samples()), M_(std::max(1, std::min(s.segment, N_))),
        K_((N_ + M_ - 1) / M_), peak_(s.objective.kind == Objective::Peak) {
    z_ = pack(guess);
    const double U = s.input_scale, T = s.bounds.T_max;
    base_scale_ = 1.0 / (U * U * T);  // effort * base_scale_ <= 1 within the bound
    effort_scale_ = peak_ ? base_scale_ * s.objective.peak_effort_weight : base_scale_;
  }

  Samples<NX> solution;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  int iterations = 0;

  int ix(int k) const { return NX * k; }
  int iv(int k) const { return NX * (K_ + 1) + k; }
  int iT() const { return NX * (K_ + 1) + K_ + 1; }
  int is() const { return iT() + 1; }
  int n() const { return iT() + 1 + (peak_ ? 1 : 0); }
  int m() const { return NX * K_ + (peak_ ? 2 * (K_ + 1) : 0); }
  int segments() const { return K_; }
  int samples() const { return N_; }
  int first(int k) const { return k * M_; }                      // first sample of segment k
  int length(int k) const { return std::min(M_, N_ - k * M_); }  // its samples
  /// Weight of v_k+1 in the held torque of sample j of segment k.
  double weight(int k, int j) const { return (j + 0.5) / length(k); }

  /// The held torques of all samples, into `u` (size N).
  void held(const Number* z, std::vector<double>& u) const {
    u.resize(N_);
    for (int k = 0; k < K_; ++k)
      for (int j = 0; j < length(k); ++j) {
        const double c = weight(k, j);
        u[first(k) + j] = (1 - c) * z[iv(k)] + c * z[iv(k + 1)];
      }
  }

  /// Segment k from state x under the knots va, vb for a horizon T; `out` (if given)
  /// receives the state at each sample boundary after the first.
  Vec advance(int k, const Number* x, double va, double vb, double T, std::vector<Vec>* out = nullptr) const {
    Vec y = Eigen::Map<const Vec>(x);
    for (int j = 0; j < length(k); ++j) {
      const double c = weight(k, j);
      rk4::integrate<NX>(f_, y, (1 - c) * va + c * vb, T / (N_ * s_.steps), s_.steps);
      if (out) out->push_back(y);
    }
    return y;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = this->n();
    m = this->m();
    nnz_jac = NX * (NX + P) * K_ + (peak_ ? 4 * (K_ + 1) : 0);
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* lo, Number* hi, Index m, Number* g_lo, Number* g_hi) override {
    const double inf = 2e19;  // Ipopt's "no bound"
    std::fill(lo, lo + n, -inf);
    std::fill(hi, hi + n, inf);
    for (int i = 0; i < NX; ++i) {
      lo[ix(0) + i] = hi[ix(0) + i] = x0_(i);
      lo[ix(K_) + i] = hi[ix(K_) + i] = xf_(i);
    }
    const double ul = s_.bounds.u_limit;
    if (ul > 0)
      for (int k = 0; k <= K_; ++k) lo[iv(k)] = -ul, hi[iv(k)] = ul;
    lo[iT()] = s_.bounds.T_min;
    hi[iT()] = s_.bounds.T_max;
    if (peak_) lo[is()] = 0, hi[is()] = ul > 0 ? ul : inf;
    std::fill(g_lo, g_lo + m, 0.0);
    std::fill(g_hi, g_hi + m, 0.0);
    for (int k = 0; peak_ && k <= K_; ++k) g_lo[NX * K_ + 2 * k] = -inf, g_hi[NX * K_ + 2 * k + 1] = inf;
    return true;
  }

  bool get_starting_point(Index n, bool, Number* z, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(z_.begin(), z_.begin() + n, z);
    return true;
  }

  bool eval_f(Index, const Number* z, bool, Number& J) override {
    std::vector<double>& u = u_;
    held(z, u);
    J = effort_scale_ * effort(u, z[iT()]) + smooth_weight() * roughness(u, z[iT()]) +
        (peak_ ? z[is()] / s_.input_scale : 0.0);
    return true;
  }

  bool eval_grad_f(Index n, const Number* z, bool, Number* g) override {
    std::fill(g, g + n, 0.0);
    std::vector<double>&u = u_, &du = du_;  // du: dJ / du_j, then mapped to the knots
    held(z, u);
    du.resize(N_);
    const double T = z[iT()], h = T / N_, ws = smooth_weight() / h;
    for (int j = 0; j < N_; ++j) du[j] = 2 * effort_scale_ * h * u[j];
    for (int j = 0; j + 1 < N_; ++j) du[j + 1] += 2 * ws * (u[j + 1] - u[j]), du[j] -= 2 * ws * (u[j + 1] - u[j]);
    for (int k = 0; k < K_; ++k)
      for (int j = 0; j < length(k); ++j) {
        const double c = weight(k, j);
        g[iv(k)] += (1 - c) * du[first(k) + j];
        g[iv(k + 1)] += c * du[first(k) + j];
      }
    g[iT()] = effort_scale_ * effort(u, T) / T - smooth_weight() * roughness(u, T) / T;
    if (peak_) g[is()] = 1.0 / s_.input_scale;
    return true;
  }

  bool eval_g(Index, const Number* z, bool, Index, Number* g) override {
    for (int k = 0; k < K_; ++k)
      Eigen::Map<Vec>(g + NX * k) =
          Eigen::Map<const Vec>(z + ix(k + 1)) - advance(k, z + ix(k), z[iv(k)], z[iv(k + 1)], z[iT()]);
    for (int k = 0; peak_ && k <= K_; ++k) {
      g[NX * K_ + 2 * k] = z[iv(k)] - z[is()];
      g[NX * K_ + 2 * k + 1] = z[iv(k)] + z[is()];
    }
    return true;
  }

  /// d Phi_k / d [x_k, v_k, v_k+1, T].
  SegSens segment_sensitivity(int k, const Number* z) const {
    SegSens S = SegSens::Zero();
    S.template leftCols<NX>().setIdentity();
    Vec y = Eigen::Map<const Vec>(z + ix(k));
    const double T = z[iT()], h = T / (N_ * s_.steps);
    Row dh = Row::Zero();
    dh(P - 1) = 1.0 / (N_ * s_.steps);
    for (int j = 0; j < length(k); ++j) {
      const double c = weight(k, j), u = (1 - c) * z[iv(k)] + c * z[iv(k + 1)];
      Row du = Row::Zero();
      du(NX) = 1 - c, du(NX + 1) = c;
      for (int i = 0; i < s_.steps; ++i) rk4::step_with_sensitivity<NX, P>(f_, y, u, h, du, dh, S);
    }
    return S;
  }

  bool eval_jac_g(Index, const Number* z, bool, Index, Index, Index* row, Index* col, Number* val) override {
    if (!val) {
      structure(row, col);
      return true;
    }
    int e = 0;
    for (int k = 0; k < K_; ++k) {
      const SegSens S = segment_sensitivity(k, z);
      for (int i = 0; i < NX; ++i) {  // the order of structure(): x_k, x_k+1, v_k, v_k+1, T
        for (int j = 0; j < NX; ++j) val[e++] = -S(i, j);
        for (int j = 0; j < NX; ++j) val[e++] = i == j ? 1.0 : 0.0;
        for (int j = NX; j < P; ++j) val[e++] = -S(i, j);
      }
    }
    for (int k = 0; peak_ && k <= K_; ++k) val[e++] = 1, val[e++] = -1, val[e++] = 1, val[e++] = 1;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn st, Index, const Number* z, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = st;
    solution = unpack(z);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    return true;
  }

  /// Largest |x_k+1 - Phi_k| over the segments of z (the dynamics' constraint violation).
  double max_defect() const { return max_defect_; }

  /// The samples of z: each segment integrated from its node state, so the states inside
  /// a segment are the RK4 map's and the node states are z's.
  Samples<NX> unpack(const double* z) {
    Samples<NX> s;
    s.T = z[iT()];
    held(z, s.u);
    max_defect_ = 0;
    for (int k = 0; k < K_; ++k) {
      s.x.push_back(Eigen::Map<const Vec>(z + ix(k)));
      const Vec end = advance(k, z + ix(k), z[iv(k)], z[iv(k + 1)], s.T, &s.x);
      s.x.pop_back();
      max_defect_ = std::max(max_defect_, (end - Eigen::Map<const Vec>(z + ix(k + 1))).cwiseAbs().maxCoeff());
    }
    s.x.push_back(Eigen::Map<const Vec>(z + ix(K_)));
    return s;
  }

 private:
  static double effort(const std::vector<double>& u, double T) {
    double e = 0;
    for (double v : u) e += v * v;
    return e * T / static_cast<double>(u.size());
  }
  static double roughness(const std::vector<double>& u, double T) {  // sum of (u_j+1 - u_j)^2 / h
    double r = 0;
    for (size_t j = 0; j + 1 < u.size(); ++j) r += (u[j + 1] - u[j]) * (u[j + 1] - u[j]);
    return r * static_cast<double>(u.size()) / T;
  }
  double smooth_weight() const { return base_scale_ * s_.objective.smoothness; }

  void structure(Index* row, Index* col) const {
    int e = 0;
    for (int k = 0; k < K_; ++k)
      for (int i = 0; i < NX; ++i) {
        const int r = NX * k + i;
        for (int j = 0; j < NX; ++j) row[e] = r, col[e++] = ix(k) + j;
        for (int j = 0; j < NX; ++j) row[e] = r, col[e++] = ix(k + 1) + j;
        row[e] = r, col[e++] = iv(k);
        row[e] = r, col[e++] = iv(k + 1);
        row[e] = r, col[e++] = iT();
      }
    for (int k = 0; peak_ && k <= K_; ++k) {
      const int r = NX * K_ + 2 * k;
      row[e] = r, col[e++] = iv(k);
      row[e] = r, col[e++] = is();
      row[e] = r + 1, col[e++] = iv(k);
      row[e] = r + 1, col[e++] = is();
    }
  }

  /// Nodes from the samples' states; knots from the held torques either side.
  std::vector<double> pack(const Samples<NX>& s) const {
    std::vector<double> z;
    for (int k = 0; k <= K_; ++k) {
      const Vec& x = s.x[std::min(first(k), N_)];
      z.insert(z.end(), x.data(), x.data() + NX);
    }
    for (int k = 0; k <= K_; ++k) {
      const int j = std::min(first(k), N_);
      z.push_back(j == 0 ? s.u.front() : j == N_ ? s.u.back() : 0.5 * (s.u[j - 1] + s.u[j]));
    }
    z.push_back(s.T);
    if (peak_) {
      double p = 0;
      for (int k = 0; k <= K_; ++k) p = std::max(p, std::abs(z[iv(k)]));
      z.push_back(p);
    }
    return z;
  }

  F f_;
  Vec x0_, xf_;
  ShootingSetup s_;
  std::vector<double> z_;
  int N_, M_, K_;
  bool peak_;
  double base_scale_ = 1, effort_scale_ = 1, max_defect_ = NAN;
  std::vector<double> u_, du_;  // the objective's work space, sized once
};

std::string solver_return_name(Ipopt::SolverReturn s);

/// An Ipopt application set up for a shooting transcription (limited-memory Hessian).
Ipopt::SmartPtr<Ipopt::IpoptApplication> shooting_application(const SolveOptions& o);

/// Solves `nlp` (a transcription with the members `solution`, `status`, `iterations`
/// and `max_defect()`), copying its last iterate into `out`.
template <class Nlp, class S>
SolveReport solve_transcription(Ipopt::SmartPtr<Nlp> nlp, const SolveOptions& o, S& out) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = shooting_application(o);
  SolveReport r;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.status = "Ipopt could not be initialised";
    return r;
  }
  app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  out = nlp->solution;
  r.status = solver_return_name(nlp->status);
  r.success = nlp->status == Ipopt::SUCCESS || nlp->status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  r.iterations = nlp->iterations;
  if (!out.x.empty()) {
    r.max_defect = nlp->max_defect();
    r.effort = 0, r.peak = 0;
    for (double u : out.u) r.effort += u * u * out.T / out.samples(), r.peak = std::max(r.peak, std::abs(u));
  }
  return r;
}

/// Solves the transcription from `guess` (its sample count sets the grid); `out` is
/// Ipopt's last iterate.
template <int NX, class F>
SolveReport solve_shooting(F f, const Eigen::Matrix<double, NX, 1>& x0, const Eigen::Matrix<double, NX, 1>& xf,
                           const ShootingSetup& setup, const Samples<NX>& guess, const SolveOptions& o,
                           Samples<NX>& out) {
  return solve_transcription(Ipopt::SmartPtr<ShootingNlp<NX, F>>(new ShootingNlp<NX, F>(f, x0, xf, setup, guess)), o, out);
}

}  // namespace swingup::collocation
