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
// first, did not verify to 1e-6 even at 600 intervals (docs/collocation.md, 'Why multiple
// shooting on the control grid, and not Hermite-Simpson').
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
// model's analytic linearisation. The Hessian is Ipopt's limited-memory approximation, or
// (Hessian::Exact) the objective's exact one plus each segment's, differenced from its
// analytic Jacobian.
#include "swingup/optimisation/collocation_types.hpp"
#include "swingup/numerics/rk4.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <functional>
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
    if (s.hessian == Hessian::Exact) hessian_structure();
  }

  /// Whether eval_h gives the Hessian (Hessian::Exact) or Ipopt approximates it.
  bool provides_hessian() const { return s_.hessian == Hessian::Exact; }

  Samples<NX> solution;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  int iterations = 0;
  std::function<void(int, double)> progress;  ///< SolveOptions::progress, set by solve_transcription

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
    nnz_h = static_cast<Index>(h_row_.size());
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

  bool get_starting_point(Index n, bool, Number* z, bool init_z, Number* z_lo, Number* z_hi, Index m,
                          bool init_lambda, Number* lambda) override {
    std::copy(z_.begin(), z_.begin() + n, z);
    if ((init_z || init_lambda) && warm_.empty()) return false;  // a warm start needs multipliers
    for (Index i = 0; init_z && i < n; ++i) z_lo[i] = warm_.lower[old_variable(i)], z_hi[i] = warm_.upper[old_variable(i)];
    for (Index r = 0; init_lambda && r < m; ++r) lambda[r] = warm_.constraints[old_constraint(r)];
    return true;
  }

  /// Begin from a solve of this problem on another grid or t_s: its torque envelope
  /// at this grid's knots, and its multipliers mapped segment by segment and knot by
  /// knot (the states come from the guess).
  void warm_start(const WarmStart& w) {
    warm_ = w;
    if (w.knots.empty()) return;
    const int Ko = w.segments, Mo = (w.samples + Ko - 1) / Ko;
    for (int k = 0; k <= K_; ++k) {  // linear in time between the old knots, like the envelope
      const double t = static_cast<double>(std::min(first(k), N_)) / N_ * w.samples;
      const int a = std::min(static_cast<int>(t / Mo), Ko - 1);
      const double ta = a * Mo, tb = std::min((a + 1) * Mo, w.samples);
      const double c = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
      z_[iv(k)] = (1 - c) * w.knots[a] + c * w.knots[a + 1];
    }
  }
  WarmStart warm;  ///< the last iterate's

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
    if (provides_hessian()) sens_.resize(K_), z_sens_.assign(z, z + n());
    for (int k = 0; k < K_; ++k) {
      const SegSens S = segment_sensitivity(k, z);
      if (provides_hessian()) sens_[k] = S;  // constraint_blocks differences from it
      for (int i = 0; i < NX; ++i) {  // the order of structure(): x_k, x_k+1, v_k, v_k+1, T
        for (int j = 0; j < NX; ++j) val[e++] = -S(i, j);
        for (int j = 0; j < NX; ++j) val[e++] = i == j ? 1.0 : 0.0;
        for (int j = NX; j < P; ++j) val[e++] = -S(i, j);
      }
    }
    for (int k = 0; peak_ && k <= K_; ++k) val[e++] = 1, val[e++] = -1, val[e++] = 1, val[e++] = 1;
    return true;
  }

  /// The Lagrangian's Hessian (lower triangle): obj_factor times the objective's exact
  /// one, plus each segment's block (constraint_blocks). Ipopt corrects its inertia.
  bool eval_h(Index, const Number* z, bool, Number sigma, Index, const Number* lambda, bool, Index nele,
              Index* row, Index* col, Number* val) override {
    if (!val) {
      if (!row || !col) return false;  // Ipopt asks for the structure with both arrays
      std::copy(h_row_.begin(), h_row_.end(), row);
      std::copy(h_col_.begin(), h_col_.end(), col);
      return true;
    }
    std::fill(val, val + nele, 0.0);
    objective_hessian(z, sigma, val);
    constraint_blocks(z, lambda);
    for (int k = 0; k < K_; ++k)
      for (int a = 0; a < P; ++a)
        for (int b = 0; b <= a; ++b) val[seg_slot_[k][a * P + b]] += blocks_[k](a, b);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn st, Index n, const Number* z, const Number* z_lo, const Number* z_hi,
                         Index m, const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = st;
    solution = unpack(z);
    warm = {N_, K_, std::vector<double>(z + iv(0), z + iv(K_) + 1), std::vector<double>(lambda, lambda + m),
            std::vector<double>(z_lo, z_lo + n), std::vector<double>(z_hi, z_hi + n)};
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number inf_pr, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    if (progress) progress(iter, inf_pr);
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

  // The exact Hessian (Hessian::Exact).
  using PVec = Eigen::Matrix<double, P, 1>;
  /// Global index of a segment's local parameter a: x_k, then v_k, v_k+1, T.
  int global(int k, int a) const { return a < NX ? ix(k) + a : a == NX ? iv(k) : a == NX + 1 ? iv(k + 1) : iT(); }
  void hessian_structure() {
    std::map<std::pair<int, int>, int> slot;
    auto at = [&](int r, int c) {
      if (r < c) std::swap(r, c);
      const auto [it, fresh] = slot.emplace(std::make_pair(r, c), static_cast<int>(h_row_.size()));
      if (fresh) h_row_.push_back(r), h_col_.push_back(c);
      return it->second;
    };
    seg_slot_.resize(K_);
    for (int k = 0; k < K_; ++k)
      for (int a = 0; a < P; ++a)
        for (int b = 0; b <= a; ++b) seg_slot_[k][a * P + b] = at(global(k, a), global(k, b));
    vv_slot_.assign(K_ + 1, {-1, -1, -1});  // the objective couples knots at most two apart
    vT_slot_.resize(K_ + 1);
    for (int a = 0; a <= K_; ++a) {
      for (int d = 0; d < 3 && a + d <= K_; ++d) vv_slot_[a][d] = at(iv(a + d), iv(a));
      vT_slot_[a] = at(iT(), iv(a));
    }
    TT_slot_ = at(iT(), iT());
    blocks_.resize(K_);
  }
  /// The objective's exact Hessian times sigma, into val: effort a T/N sum u_j^2 and
  /// roughness b N/T sum (u_j+1 - u_j)^2, with u_j linear in two knots.
  void objective_hessian(const Number* z, double sigma, Number* val) {
    std::vector<double>& u = u_;
    held(z, u);
    const double T = z[iT()], a = effort_scale_, b = smooth_weight();
    struct Term { int knot; double w; };
    auto weights = [&](int j, Term* t) {  // du_j / dv, two knots
      const int k = std::min(j / M_, K_ - 1);
      const double c = weight(k, j - first(k));
      t[0] = {k, 1 - c}, t[1] = {k + 1, c};
    };
    auto add = [&](const Term* t, int nt, double vv, double vT) {  // vv t t' + vT (t e_T' + e_T t')
      for (int i = 0; i < nt; ++i) {
        val[vT_slot_[t[i].knot]] += vT * t[i].w;
        for (int l = 0; l < nt; ++l)
          if (t[i].knot >= t[l].knot) val[vv_slot_[t[l].knot][t[i].knot - t[l].knot]] += vv * t[i].w * t[l].w;
      }
    };
    Term w[4];
    for (int j = 0; j < N_; ++j) {
      weights(j, w);
      add(w, 2, sigma * 2 * a * T / N_, sigma * 2 * a / N_ * u[j]);
    }
    for (int j = 0; b > 0 && j + 1 < N_; ++j) {
      weights(j + 1, w);
      weights(j, w + 2);
      w[2].w = -w[2].w, w[3].w = -w[3].w;
      const double du = u[j + 1] - u[j];
      add(w, 4, sigma * 2 * b * N_ / T, -sigma * 2 * b * N_ / (T * T) * du);
      val[TT_slot_] += sigma * 2 * b * N_ / (T * T * T) * du * du;
    }
  }
  /// Each segment's block of the constraints' part, -sum_i lambda_k,i d^2 Phi_k,i / dp^2:
  /// forward differences over its P parameters of the analytic gradient -S_k(p)' lambda_k
  /// (the defect rows x_k+1 - Phi_k have no curvature in x_k+1), symmetrised.
  void constraint_blocks(const Number* z, const Number* lambda) {
    const bool cached = z_sens_.size() == static_cast<size_t>(n()) && std::equal(z_sens_.begin(), z_sens_.end(), z);
    z_work_.assign(z, z + n());
    for (int k = 0; k < K_; ++k) {
      const Eigen::Map<const Vec> lam(lambda + NX * k);
      const PVec g0 = -(cached ? sens_[k] : segment_sensitivity(k, z)).transpose() * lam;
      Eigen::Matrix<double, P, P>& B = blocks_[k];
      for (int a = 0; a < P; ++a) {
        const int i = global(k, a);
        const double e = 1e-6 * std::max(1.0, std::abs(z[i]));  // about sqrt(machine epsilon)
        z_work_[i] = z[i] + e;
        B.col(a) = (-segment_sensitivity(k, z_work_.data()).transpose() * lam - g0) / e;
        z_work_[i] = z[i];
      }
      B = (0.5 * (B + B.transpose())).eval();
    }
  }

  /// The node (or knot) of the warm start's grid at the same place as node k of this one.
  int old_node(int k) const { return static_cast<int>(std::lround(static_cast<double>(k) * warm_.segments / K_)); }
  /// Variable i's counterpart in the warm start's layout.
  int old_variable(int i) const {
    const int Ko = warm_.segments;
    if (i < iv(0)) return NX * old_node(i / NX) + i % NX;
    if (i < iT()) return NX * (Ko + 1) + old_node(i - iv(0));
    return NX * (Ko + 1) + Ko + 1 + (i - iT());  // T, then s
  }
  /// Constraint row r's counterpart: the segment at the same place, or the knot's bound.
  int old_constraint(int r) const {
    const int Ko = warm_.segments;
    if (r < NX * K_) return NX * std::min(old_node(r / NX), Ko - 1) + r % NX;
    const int k = (r - NX * K_) / 2;
    return NX * Ko + 2 * old_node(k) + (r - NX * K_) % 2;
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
  WarmStart warm_;
  std::vector<Index> h_row_, h_col_;                 // the Hessian's lower triangle
  std::vector<std::array<int, P * P>> seg_slot_;     // per segment: the slot of its (a, b), a >= b
  std::vector<std::array<int, 3>> vv_slot_;          // per knot a: the slots of (v_a+d, v_a), d = 0..2
  std::vector<int> vT_slot_;
  int TT_slot_ = -1;
  std::vector<Eigen::Matrix<double, P, P>> blocks_;
  std::vector<SegSens> sens_;  // the last Jacobian's segment sensitivities, at z_sens_
  std::vector<double> z_sens_, z_work_;
};

std::string solver_return_name(Ipopt::SolverReturn s);

/// An Ipopt application set up for a shooting transcription (limited-memory Hessian;
/// solve_transcription switches to the transcription's own where it provides one).
Ipopt::SmartPtr<Ipopt::IpoptApplication> shooting_application(const SolveOptions& o);

/// Solves `nlp` (a transcription with the members `solution`, `status`, `iterations`
/// and `max_defect()`), copying its last iterate into `out`.
template <class Nlp, class S>
SolveReport solve_transcription(Ipopt::SmartPtr<Nlp> nlp, const SolveOptions& o, S& out) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = shooting_application(o);
  if (nlp->provides_hessian()) app->Options()->SetStringValue("hessian_approximation", "exact");
  SolveReport r;
  nlp->progress = o.progress;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.status = "Ipopt could not be initialised";
    return r;
  }
  const auto start = std::chrono::steady_clock::now();
  app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out = nlp->solution;
  r.warm = nlp->warm;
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
/// With o.warm_start, `warm` is a solve's of the same problem on another grid or t_s
/// (its SolveReport's), and `guess` that solve's samples on this grid.
template <int NX, class F>
SolveReport solve_shooting(F f, const Eigen::Matrix<double, NX, 1>& x0, const Eigen::Matrix<double, NX, 1>& xf,
                           const ShootingSetup& setup, const Samples<NX>& guess, const SolveOptions& o,
                           Samples<NX>& out, const WarmStart& warm = {}) {
  Ipopt::SmartPtr<ShootingNlp<NX, F>> nlp = new ShootingNlp<NX, F>(f, x0, xf, setup, guess);
  nlp->warm_start(warm);
  return solve_transcription(nlp, o, out);
}

}  // namespace swingup::collocation
