#pragma once
// An ensemble transcription for robust nominals (beyond the paper; docs/collocation.md,
// 'Robust nominals: an ensemble transcription'). The nominal's multiple shooting
// (multiple_shooting.hpp) plus M perturbed plants that fly it under a fixed linear
// feedback, sharing its feedforward: on sample j, member i applies
//   u_i,j = u_j - K_j (x_i(t_j) - x(t_j)),
// the held nominal torque u_j minus the gain times its state error at the sample's
// start, held over the sample: exactly what the TVLQR of the closed loop commands on a
// plant with that error. The members' states at the segment starts are variables, and
// their own defects are constraints, so a member that the feedback loses does not make
// the program singular: multiple shooting keeps each segment short. The objective adds
// the members' weighted squared deviations from the nominal at the segment starts (the
// last, at t_s, weighted `terminal_weight` times), so the solver moves the nominal to
// where the feedback keeps plants near it. The feedback is fixed during a solve; the
// caller redesigns it on the new nominal and solves again (control/robust_nominal.hpp).
//
// Variables: the nominal's [x_0 .. x_K, v_0 .. v_K, T, (s)], then member i's segment
// starts y_i,0 .. y_i,K (y_i,0 = the nominal's start). Constraints: the nominal's, then
// y_i,k+1 - Psi_i,k(y_i,k, x_k, v_k, v_k+1, T) = 0, Psi the RK4 map of the member and
// the nominal together over the segment's samples. Saturation is not modelled: the
// members' torques are checked by the Monte Carlo that judges the nominal.
#include "swingup/optimisation/multiple_shooting.hpp"

namespace swingup::collocation {

template <int NX>
struct EnsembleSetup {
  using Gain = Eigen::Matrix<double, 1, NX>;
  std::vector<Gain> gains;  ///< K_j for each of the N samples
  Eigen::Matrix<double, NX, 1> deviation_weights = Eigen::Matrix<double, NX, 1>::Ones();  ///< W (diagonal)
  double weight = 1.0;           ///< of the mean weighted squared deviation
  double terminal_weight = 10.0; ///< the deviation at t_s counts as this many segment starts
  Hessian hessian = Hessian::LimitedMemory;  ///< of the whole Lagrangian (provides_hessian)
};

template <int NX, class F>
class EnsembleShootingNlp : public Ipopt::TNLP {
 public:
  using Base = ShootingNlp<NX, F>;
  using Vec = typename Base::Vec;
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;
  static constexpr int PM = 2 * NX + 3;  // a member segment's parameters: y_i,k, x_k, v_k, v_k+1, T
  using Row = Eigen::Matrix<double, 1, PM>;
  using Sens = Eigen::Matrix<double, NX, PM>;

  EnsembleShootingNlp(F nominal, std::vector<F> members, const Vec& x0, const Vec& xf, const ShootingSetup& s,
                      EnsembleSetup<NX> e, const Samples<NX>& guess)
      : base_(nominal, x0, xf, nominal_setup(s, e.hessian), guess), f_(nominal), members_(std::move(members)), x0_(x0), xf_(xf), s_(s),
        e_(std::move(e)), K_(base_.segments()), N_(base_.samples()), nb_(base_.n()), mb_(base_.m()) {
    if (static_cast<int>(e_.gains.size()) != N_) throw std::invalid_argument("ensemble: one gain per sample is required");
  }

  /// The nominal's transcription carries its own exact Hessian when the ensemble's is exact.
  static ShootingSetup nominal_setup(ShootingSetup s, Hessian h) {
    s.hessian = h;
    return s;
  }
  /// Hessian::Exact: the nominal's exact Hessian (multiple_shooting.hpp), the deviations'
  /// (constant) and each member segment's block, differenced from its analytic Jacobian;
  /// LimitedMemory: Ipopt's L-BFGS over all variables.
  bool provides_hessian() const { return e_.hessian != Hessian::LimitedMemory; }

  Samples<NX> solution;
  WarmStart warm;
  std::vector<Vec> member_terminal;  ///< y_i,K - the target, per member, at the last iterate
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  int iterations = 0;
  std::function<void(int, double)> progress;  ///< SolveOptions::progress, set by solve_transcription
  double max_defect() const { return max_defect_; }

  int M() const { return static_cast<int>(members_.size()); }
  int iy(int i, int k) const { return nb_ + NX * ((K_ + 1) * i + k); }
  int row(int i, int k) const { return mb_ + NX * (K_ * i + k); }

  bool get_nlp_info(Index& n, Index& m, Index& nnz, Index& nnz_h, IndexStyleEnum& style) override {
    base_.get_nlp_info(n, m, nnz_base_, nnz_h, style);
    n = nb_ + M() * NX * (K_ + 1);
    m = mb_ + M() * NX * K_;
    nnz = nnz_base_ + M() * K_ * NX * (NX + 1 + PM - NX);  // y_i,k, the diagonal of y_i,k+1, x_k, v, v, T
    nnz_h_base_ = nnz_h;
    nnz_h = provides_hessian() ? nnz_h_base_ + M() * K_ * (3 * NX + kTriangle) : 0;
    return true;
  }

  bool get_bounds_info(Index n, Number* lo, Number* hi, Index m, Number* g_lo, Number* g_hi) override {
    base_.get_bounds_info(nb_, lo, hi, mb_, g_lo, g_hi);
    std::fill(lo + nb_, lo + n, -2e19);
    std::fill(hi + nb_, hi + n, 2e19);
    for (int i = 0; i < M(); ++i)
      for (int a = 0; a < NX; ++a) lo[iy(i, 0) + a] = hi[iy(i, 0) + a] = x0_(a);
    std::fill(g_lo + mb_, g_lo + m, 0.0);
    std::fill(g_hi + mb_, g_hi + m, 0.0);
    return true;
  }

  /// The nominal's guess; each member starts on the nominal's segment starts (its
  /// defects are then one segment's drift under the plant error).
  bool get_starting_point(Index, bool init_x, Number* z, bool a, Number* b, Number* c, Index d, bool e, Number* f) override {
    base_.get_starting_point(nb_, init_x, z, a, b, c, d, e, f);
    for (int i = 0; i < M(); ++i)
      for (int k = 0; k <= K_; ++k) std::copy(z + base_.ix(k), z + base_.ix(k) + NX, z + iy(i, k));
    return true;
  }

  bool eval_f(Index, const Number* z, bool fresh, Number& J) override {
    base_.eval_f(nb_, z, fresh, J);
    for (int i = 0; i < M(); ++i)
      for (int k = 1; k <= K_; ++k) {
        const Vec d = deviation(z, i, k);
        J += node_weight(k) * d.dot(e_.deviation_weights.cwiseProduct(d));
      }
    return true;
  }

  bool eval_grad_f(Index n, const Number* z, bool fresh, Number* g) override {
    std::fill(g, g + n, 0.0);
    base_.eval_grad_f(nb_, z, fresh, g);
    for (int i = 0; i < M(); ++i)
      for (int k = 1; k <= K_; ++k) {
        const Vec d = 2 * node_weight(k) * e_.deviation_weights.cwiseProduct(deviation(z, i, k));
        for (int a = 0; a < NX; ++a) g[iy(i, k) + a] += d(a), g[base_.ix(k) + a] -= d(a);
      }
    return true;
  }

  bool eval_g(Index, const Number* z, bool fresh, Index, Number* g) override {
    base_.eval_g(nb_, z, fresh, mb_, g);
#pragma omp parallel
    {
      std::vector<Vec> xs;  // one work space per thread: the nominal's flight, shared by the members
#pragma omp for schedule(static)
      for (int k = 0; k < K_; ++k) {
        nominal_states(k, z, xs);
        for (int i = 0; i < M(); ++i)
          Eigen::Map<Vec>(g + row(i, k)) = Eigen::Map<const Vec>(z + iy(i, k + 1)) - member_end(i, k, z, xs);
      }
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* z, bool fresh, Index, Index, Index* r, Index* c, Number* val) override {
    if (!val) {
      base_.eval_jac_g(nb_, z, fresh, mb_, nnz_base_, r, c, nullptr);
      structure(r + nnz_base_, c + nnz_base_);
      return true;
    }
    base_.eval_jac_g(nb_, z, fresh, mb_, nnz_base_, nullptr, nullptr, val);
    Number* v = val + nnz_base_;
    constexpr int per_row = NX + 1 + PM - NX;
#pragma omp parallel
    {
      std::vector<Vec> xs;  // one work space per thread
      std::vector<Sens> Ss;
#pragma omp for schedule(static)
    for (int k = 0; k < K_; ++k) {
      nominal_samples(k, z, xs, Ss);
      for (int i = 0; i < M(); ++i) {
        const Sens S = member_sensitivity(i, k, z, xs, Ss);
        Number* out = v + static_cast<long>(K_ * i + k) * NX * per_row;
        for (int a = 0; a < NX; ++a) {  // the order of structure(): y_i,k, y_i,k+1 (a), x_k, v_k, v_k+1, T
          for (int b = 0; b < NX; ++b) *out++ = -S(a, b);
          *out++ = 1.0;
          for (int b = NX; b < PM; ++b) *out++ = -S(a, b);
        }
      }
    }
    }
    return true;
  }

  /// The Lagrangian's Hessian (lower triangle; Ipopt sums entries that share a place):
  /// the nominal's, then per member and node the deviation's sigma * 2 w_k W on
  /// (y, y), (x, x) and -(y, x), then each member segment's block.
  bool eval_h(Index, const Number* z, bool fresh, Number sigma, Index, const Number* lambda, bool lambda_fresh, Index,
              Index* r, Index* c, Number* val) override {
    if (!val) {
      if (!r || !c) return false;
      base_.eval_h(nb_, z, fresh, sigma, mb_, lambda, lambda_fresh, nnz_h_base_, r, c, nullptr);
      hessian_structure(r + nnz_h_base_, c + nnz_h_base_);
      return true;
    }
    base_.eval_h(nb_, z, fresh, sigma, mb_, lambda, lambda_fresh, nnz_h_base_, nullptr, nullptr, val);
    Number* v = val + nnz_h_base_;
    for (int i = 0; i < M(); ++i)
      for (int k = 1; k <= K_; ++k)
        for (int a = 0; a < NX; ++a) {
          const double w = sigma * 2 * node_weight(k) * e_.deviation_weights(a);
          *v++ = w, *v++ = w, *v++ = -w;
        }
    member_blocks(z, lambda, v);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn st, Index, const Number* z, const Number* zl, const Number* zu, Index,
                         const Number* g, const Number* lam, Number obj, const Ipopt::IpoptData* d,
                         Ipopt::IpoptCalculatedQuantities* q) override {
    base_.finalize_solution(st, nb_, z, zl, zu, mb_, g, lam, obj, d, q);
    status = st;
    solution = base_.solution;
    warm = base_.warm;  // the nominal's own part (its variables and rows come first)
    max_defect_ = base_.max_defect();
    member_terminal.clear();
    for (int i = 0; i < M(); ++i) member_terminal.push_back(Eigen::Map<const Vec>(z + iy(i, K_)) - xf_);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number inf_pr, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    if (progress) progress(iter, inf_pr);
    return true;
  }

  /// Member i's state at the end of segment k, flown from y_i,k under the feedback
  /// about the nominal's flight `xs` (its states at the segment's sample starts).
  Vec member_end(int i, int k, const Number* z, const std::vector<Vec>& xs) const {
    Vec y = Eigen::Map<const Vec>(z + iy(i, k));
    const double h = z[base_.iT()] / (N_ * s_.steps);
    for (int j = 0; j < base_.length(k); ++j)
      rk4::integrate<NX>(members_[i], y, held(z, k, j) - e_.gains[base_.first(k) + j].dot(y - xs[j]), h, s_.steps);
    return y;
  }

 private:
  double held(const Number* z, int k, int j) const {
    const double c = base_.weight(k, j);
    return (1 - c) * z[base_.iv(k)] + c * z[base_.iv(k + 1)];
  }
  Row input_row(int k, int j) const {
    Row du = Row::Zero();
    du(2 * NX) = 1 - base_.weight(k, j), du(2 * NX + 1) = base_.weight(k, j);
    return du;
  }
  Row step_row() const {
    Row dh = Row::Zero();
    dh(PM - 1) = 1.0 / (N_ * s_.steps);
    return dh;
  }
  double node_weight(int k) const { return e_.weight / (M() * K_) * (k == K_ ? e_.terminal_weight : 1.0); }
  Vec deviation(const Number* z, int i, int k) const {
    return Eigen::Map<const Vec>(z + iy(i, k)) - Eigen::Map<const Vec>(z + base_.ix(k));
  }

  /// The nominal's state at each sample start of segment k, flown from x_k.
  void nominal_states(int k, const Number* z, std::vector<Vec>& xs) const {
    xs.clear();
    Vec x = Eigen::Map<const Vec>(z + base_.ix(k));
    const double h = z[base_.iT()] / (N_ * s_.steps);
    for (int j = 0; j < base_.length(k); ++j) {
      xs.push_back(x);
      rk4::integrate<NX>(f_, x, held(z, k, j), h, s_.steps);
    }
  }

  /// The nominal's state and its sensitivity (to the member segment's parameters) at
  /// each sample start of segment k: shared by every member.
  void nominal_samples(int k, const Number* z, std::vector<Vec>& xs, std::vector<Sens>& Ss) const {
    xs.clear(), Ss.clear();
    Vec x = Eigen::Map<const Vec>(z + base_.ix(k));
    Sens S = Sens::Zero();
    S.template middleCols<NX>(NX).setIdentity();
    const double h = z[base_.iT()] / (N_ * s_.steps);
    for (int j = 0; j < base_.length(k); ++j) {
      xs.push_back(x), Ss.push_back(S);
      for (int st = 0; st < s_.steps; ++st) rk4::step_with_sensitivity<NX, PM>(f_, x, held(z, k, j), h, input_row(k, j), step_row(), S);
    }
  }

  /// d Psi_i,k / d [y_i,k, x_k, v_k, v_k+1, T].
  Sens member_sensitivity(int i, int k, const Number* z, const std::vector<Vec>& xs, const std::vector<Sens>& Ss) const {
    Vec y = Eigen::Map<const Vec>(z + iy(i, k));
    Sens S = Sens::Zero();
    S.template leftCols<NX>().setIdentity();
    const double h = z[base_.iT()] / (N_ * s_.steps);
    for (int j = 0; j < base_.length(k); ++j) {
      const auto& K = e_.gains[base_.first(k) + j];
      const double ui = held(z, k, j) - K.dot(y - xs[j]);
      const Row dui = input_row(k, j) - K * (S - Ss[j]);
      for (int st = 0; st < s_.steps; ++st) rk4::step_with_sensitivity<NX, PM>(members_[i], y, ui, h, dui, step_row(), S);
    }
    return S;
  }

  // The exact Hessian (Hessian::Exact).
  static constexpr int kTriangle = PM * (PM + 1) / 2;
  /// Global index of member i's segment-k parameter a: y_i,k, x_k, v_k, v_k+1, T.
  int member_global(int i, int k, int a) const {
    return a < NX ? iy(i, k) + a : a < 2 * NX ? base_.ix(k) + a - NX : a == 2 * NX ? base_.iv(k) : a == 2 * NX + 1 ? base_.iv(k + 1) : base_.iT();
  }
  void hessian_structure(Index* r, Index* c) const {
    for (int i = 0; i < M(); ++i)
      for (int k = 1; k <= K_; ++k)
        for (int a = 0; a < NX; ++a) {
          const int y = iy(i, k) + a, x = base_.ix(k) + a;
          *r++ = y, *c++ = y, *r++ = x, *c++ = x, *r++ = y, *c++ = x;
        }
    for (int i = 0; i < M(); ++i)
      for (int k = 0; k < K_; ++k)
        for (int a = 0; a < PM; ++a)
          for (int b = 0; b <= a; ++b) {
            const int ga = member_global(i, k, a), gb = member_global(i, k, b);
            *r++ = std::max(ga, gb), *c++ = std::min(ga, gb);
          }
  }
  /// Each member segment's block, -sum_a mu_i,k,a d^2 Psi_i,k,a / dp^2: forward
  /// differences of its analytic gradient -S' mu over the parameters (T's column is zero
  /// when T is fixed), symmetrised, into `v` in hessian_structure's order.
  void member_blocks(const Number* z, const Number* lambda, Number* v) const {
    const int n = nb_ + M() * NX * (K_ + 1);
    const bool T_free = s_.bounds.T_min < s_.bounds.T_max;
#pragma omp parallel
    {
      std::vector<Vec> xs, xp;  // per thread: the nominal's flight, unperturbed and perturbed
      std::vector<Sens> Ss, Sp;
      std::vector<Eigen::Matrix<double, PM, PM>> B(M());
      std::vector<Eigen::Matrix<double, PM, 1>> g0(M());
      std::vector<double> zw(z, z + n);
#pragma omp for schedule(static)
      for (int k = 0; k < K_; ++k) {
        nominal_samples(k, z, xs, Ss);
        auto gradient = [&](int i, const Number* zz, const std::vector<Vec>& x, const std::vector<Sens>& S) {
          return Eigen::Matrix<double, PM, 1>(-member_sensitivity(i, k, zz, x, S).transpose() *
                                              Eigen::Map<const Vec>(lambda + row(i, k)));
        };
        for (int i = 0; i < M(); ++i) g0[i] = gradient(i, z, xs, Ss);
        for (int a = 0; a < PM; ++a) {
          if (a == PM - 1 && !T_free) {
            for (int i = 0; i < M(); ++i) B[i].col(a).setZero();
            continue;
          }
          if (a < NX) {  // a member's own start: that member only
            for (int i = 0; i < M(); ++i) {
              const int g = member_global(i, k, a);
              const double e = 1e-6 * std::max(1.0, std::abs(z[g]));  // about sqrt(machine epsilon)
              zw[g] = z[g] + e;
              B[i].col(a) = (gradient(i, zw.data(), xs, Ss) - g0[i]) / e;
              zw[g] = z[g];
            }
          } else {  // the nominal's: its flight again, then every member
            const int g = member_global(0, k, a);
            const double e = 1e-6 * std::max(1.0, std::abs(z[g]));
            zw[g] = z[g] + e;
            nominal_samples(k, zw.data(), xp, Sp);
            for (int i = 0; i < M(); ++i) B[i].col(a) = (gradient(i, zw.data(), xp, Sp) - g0[i]) / e;
            zw[g] = z[g];
          }
        }
        for (int i = 0; i < M(); ++i) {
          Number* out = v + static_cast<long>(K_ * i + k) * kTriangle;
          for (int a = 0; a < PM; ++a)
            for (int b = 0; b <= a; ++b) *out++ = 0.5 * (B[i](a, b) + B[i](b, a));
        }
      }
    }
  }

  void structure(Index* r, Index* c) const {
    int e = 0;
    for (int i = 0; i < M(); ++i)
      for (int k = 0; k < K_; ++k)
        for (int a = 0; a < NX; ++a) {
          const int rr = row(i, k) + a;
          for (int b = 0; b < NX; ++b) r[e] = rr, c[e++] = iy(i, k) + b;
          r[e] = rr, c[e++] = iy(i, k + 1) + a;
          for (int b = 0; b < NX; ++b) r[e] = rr, c[e++] = base_.ix(k) + b;
          r[e] = rr, c[e++] = base_.iv(k);
          r[e] = rr, c[e++] = base_.iv(k + 1);
          r[e] = rr, c[e++] = base_.iT();
        }
  }

  Base base_;
  F f_;
  std::vector<F> members_;
  Vec x0_, xf_;
  ShootingSetup s_;
  EnsembleSetup<NX> e_;
  int K_, N_, nb_, mb_;
  Index nnz_base_ = 0, nnz_h_base_ = 0;
  double max_defect_ = NAN;
};

/// Solves the ensemble transcription from the nominal `guess` (T fixed or free as the
/// setup's bounds say); `member_terminal` receives each member's error at t_s.
template <int NX, class F>
SolveReport solve_ensemble_shooting(F nominal, std::vector<F> members, const Eigen::Matrix<double, NX, 1>& x0,
                                    const Eigen::Matrix<double, NX, 1>& xf, const ShootingSetup& setup,
                                    EnsembleSetup<NX> ensemble, const Samples<NX>& guess, const SolveOptions& o,
                                    Samples<NX>& out, std::vector<Eigen::Matrix<double, NX, 1>>& member_terminal) {
  Ipopt::SmartPtr<EnsembleShootingNlp<NX, F>> nlp =
      new EnsembleShootingNlp<NX, F>(nominal, std::move(members), x0, xf, setup, std::move(ensemble), guess);
  const SolveReport r = solve_transcription(nlp, o, out);
  member_terminal = nlp->member_terminal;
  return r;
}

}  // namespace swingup::collocation
