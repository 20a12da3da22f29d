#pragma once
// Direct collocation by the Hermite-Simpson rule (compressed form), generic over the
// dynamics dx/dt = f(x, u) with a scalar input, for Ipopt (beyond the paper).
//
// Why Hermite-Simpson: it is of 4th order in the step (the state is a cubic Hermite
// spline through the knots, the input quadratic through knot, midpoint and knot), needs
// one extra input per interval and no extra state, and its defects are local: the
// Jacobian is block-banded, so Ipopt's sparse factorisation costs O(N).
//
// Variables z = [x_0 .. x_N, u_0 .. u_N, u_c0 .. u_c(N-1), T]: N intervals of h = T / N,
// the knot inputs, the midpoint (collocation-point) inputs, and the free final time.
// Constraints, per interval k (NX rows):
//   x_c = (x_k + x_k+1) / 2 + h / 8 (f_k - f_k+1),   f_c = f(x_c, u_ck)
//   x_k+1 - x_k - h / 6 (f_k + 4 f_c + f_k+1) = 0
// The boundary states and the input bound |u| <= limit are variable bounds, so they hold
// at every knot and collocation point exactly. Objective: effort, the Simpson quadrature
// of the integral of u^2 (exact for the quadratic input). The Jacobian is by central
// differences of each interval's defect (16 columns for NX = 6); the Hessian is Ipopt's
// limited-memory approximation.
#include "swingup/optimisation/collocation_types.hpp"

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace swingup::collocation {

template <int NX, class F>
class HermiteSimpsonNlp : public Ipopt::TNLP {
 public:
  using Vec = Eigen::Matrix<double, NX, 1>;
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  HermiteSimpsonNlp(F f, const Vec& x0, const Vec& xf, const Bounds& b, Knots<NX> guess, double effort_scale)
      : f_(f), x0_(x0), xf_(xf), b_(b), z_(pack(guess)), N_(guess.intervals()), scale_(effort_scale) {}

  Knots<NX> solution;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;

  static constexpr int kBlock = 2 * NX + 4;  // columns a defect depends on

  // Layout of z.
  int ix(int k) const { return NX * k; }
  int iu(int k) const { return NX * (N_ + 1) + k; }
  int ic(int k) const { return NX * (N_ + 1) + (N_ + 1) + k; }
  int iT() const { return NX * (N_ + 1) + 2 * N_ + 1; }
  int n() const { return iT() + 1; }

  /// The columns of interval k's defect, in the order of `defect`'s argument.
  void columns(int k, int* col) const {
    for (int i = 0; i < NX; ++i) col[i] = ix(k) + i;
    col[NX] = iu(k);
    col[NX + 1] = ic(k);
    for (int i = 0; i < NX; ++i) col[NX + 2 + i] = ix(k + 1) + i;
    col[2 * NX + 2] = iu(k + 1);
    col[2 * NX + 3] = iT();
  }

  /// Interval defect from its local variables v (the `columns` order).
  Vec defect(const double* v) const {
    const Eigen::Map<const Vec> xa(v), xb(v + NX + 2);
    const double ua = v[NX], uc = v[NX + 1], ub = v[2 * NX + 2], h = v[2 * NX + 3] / N_;
    const Vec fa = f_(xa, ua), fb = f_(xb, ub);
    const Vec xc = 0.5 * (xa + xb) + h / 8.0 * (fa - fb);
    return xb - xa - h / 6.0 * (fa + 4.0 * f_(xc, uc) + fb);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = this->n();
    m = NX * N_;
    nnz_jac = NX * kBlock * N_;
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
      lo[ix(N_) + i] = hi[ix(N_) + i] = xf_(i);
    }
    if (b_.u_limit > 0)
      for (int j = iu(0); j < iT(); ++j) lo[j] = -b_.u_limit, hi[j] = b_.u_limit;
    lo[iT()] = b_.T_min;
    hi[iT()] = b_.T_max;
    std::fill(g_lo, g_lo + m, 0.0);
    std::fill(g_hi, g_hi + m, 0.0);
    return true;
  }

  bool get_starting_point(Index n, bool, Number* z, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(z_.begin(), z_.begin() + n, z);
    return true;
  }

  // Effort: scale * sum_k h / 6 (u_k^2 + 4 u_ck^2 + u_k+1^2).
  bool eval_f(Index, const Number* z, bool, Number& J) override {
    const double h = z[iT()] / N_;
    double s = 0;
    for (int k = 0; k < N_; ++k) s += sq(z[iu(k)]) + 4 * sq(z[ic(k)]) + sq(z[iu(k + 1)]);
    J = scale_ * h / 6.0 * s;
    return true;
  }

  bool eval_grad_f(Index n, const Number* z, bool, Number* g) override {
    std::fill(g, g + n, 0.0);
    const double h = z[iT()] / N_, w = scale_ * h / 6.0;
    double s = 0;
    for (int k = 0; k < N_; ++k) {
      g[iu(k)] += 2 * w * z[iu(k)];
      g[iu(k + 1)] += 2 * w * z[iu(k + 1)];
      g[ic(k)] = 8 * w * z[ic(k)];
      s += sq(z[iu(k)]) + 4 * sq(z[ic(k)]) + sq(z[iu(k + 1)]);
    }
    g[iT()] = scale_ / (6.0 * N_) * s;
    return true;
  }

  bool eval_g(Index, const Number* z, bool, Index, Number* g) override {
    double v[kBlock];
    int col[kBlock];
    for (int k = 0; k < N_; ++k) {
      columns(k, col);
      for (int j = 0; j < kBlock; ++j) v[j] = z[col[j]];
      Eigen::Map<Vec>(g + NX * k) = defect(v);
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* z, bool, Index, Index, Index* row, Index* colidx, Number* val) override {
    int col[kBlock];
    for (int k = 0, e = 0; k < N_; ++k) {
      columns(k, col);
      if (!val) {
        for (int i = 0; i < NX; ++i)
          for (int j = 0; j < kBlock; ++j, ++e) row[e] = NX * k + i, colidx[e] = col[j];
        continue;
      }
      double v[kBlock];
      for (int j = 0; j < kBlock; ++j) v[j] = z[col[j]];
      Eigen::Matrix<double, NX, kBlock> Jk;
      for (int j = 0; j < kBlock; ++j) {
        const double vj = v[j], d = 1e-6 * std::max(1.0, std::abs(vj));
        v[j] = vj + d;
        const Vec gp = defect(v);
        v[j] = vj - d;
        const Vec gm = defect(v);
        v[j] = vj;
        Jk.col(j) = (gp - gm) / (2 * d);
      }
      for (int i = 0; i < NX; ++i)
        for (int j = 0; j < kBlock; ++j) val[e++] = Jk(i, j);
    }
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
  int iterations = 0;

  /// Largest |defect| of a transcription (the constraint violation).
  double max_defect(const Knots<NX>& k) const {
    const std::vector<double> z = pack(k);
    std::vector<double> g(NX * N_);
    const_cast<HermiteSimpsonNlp*>(this)->eval_g(n(), z.data(), true, NX * N_, g.data());
    double m = 0;
    for (double v : g) m = std::max(m, std::abs(v));
    return m;
  }

  Knots<NX> unpack(const double* z) const {
    Knots<NX> k;
    k.T = z[iT()];
    for (int i = 0; i <= N_; ++i) k.x.push_back(Eigen::Map<const Vec>(z + ix(i)));
    for (int i = 0; i <= N_; ++i) k.u.push_back(z[iu(i)]);
    for (int i = 0; i < N_; ++i) k.u_mid.push_back(z[ic(i)]);
    return k;
  }

 private:
  static double sq(double a) { return a * a; }
  static std::vector<double> pack(const Knots<NX>& k) {
    std::vector<double> z;
    for (const Vec& x : k.x) z.insert(z.end(), x.data(), x.data() + NX);
    z.insert(z.end(), k.u.begin(), k.u.end());
    z.insert(z.end(), k.u_mid.begin(), k.u_mid.end());
    z.push_back(k.T);
    return z;
  }

  F f_;
  Vec x0_, xf_;
  Bounds b_;
  std::vector<double> z_;
  int N_;
  double scale_;
};

inline std::string solver_return_name(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return "solved";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "solved to acceptable level";
    case Ipopt::MAXITER_EXCEEDED: return "maximum iterations exceeded";
    case Ipopt::CPUTIME_EXCEEDED: return "maximum time exceeded";
    case Ipopt::LOCAL_INFEASIBILITY: return "converged to a point of local infeasibility";
    case Ipopt::RESTORATION_FAILURE: return "restoration phase failed";
    case Ipopt::STOP_AT_TINY_STEP: return "search direction becomes too small";
    case Ipopt::DIVERGING_ITERATES: return "iterates diverging";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED: return "invalid number in NLP function or derivative";
    default: return "Ipopt error " + std::to_string(static_cast<int>(s));
  }
}

/// Solves the transcription from `guess`; `out` is Ipopt's last iterate.
template <int NX, class F>
SolveReport solve(F f, const Eigen::Matrix<double, NX, 1>& x0, const Eigen::Matrix<double, NX, 1>& xf,
                  const Bounds& b, const Knots<NX>& guess, double input_scale, const SolveOptions& o, Knots<NX>& out) {
  // Effort scaled by the input's size and the horizon, so the objective is O(1).
  const double scale = 1.0 / (input_scale * input_scale * b.T_max);
  Ipopt::SmartPtr<HermiteSimpsonNlp<NX, F>> nlp = new HermiteSimpsonNlp<NX, F>(f, x0, xf, b, guess, scale);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetIntegerValue("max_iter", o.max_iterations);
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", o.constraint_tolerance);
  app->Options()->SetNumericValue("max_cpu_time", o.max_seconds);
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
    r.max_defect = nlp->max_defect(out);
    double J = 0;
    const double h = out.T / out.intervals();
    for (int k = 0; k < out.intervals(); ++k)
      J += h / 6.0 * (out.u[k] * out.u[k] + 4 * out.u_mid[k] * out.u_mid[k] + out.u[k + 1] * out.u[k + 1]);
    r.objective = J;
  }
  return r;
}

}  // namespace swingup::collocation
