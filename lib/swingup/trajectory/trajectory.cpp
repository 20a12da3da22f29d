#include "swingup/trajectory/trajectory.hpp"
#include "swingup/numerics/vector_math.hpp"

#include <cmath>

namespace swingup {

void pack(const TrajectoryParams& p, double* out) {
  const int n = p.n_gauss;
  out[0] = p.ts;
  for (int i = 0; i < n; ++i) {
    out[1 + i] = p.A[i];
    out[1 + n + i] = p.t[i];
    out[1 + 2 * n + i] = p.s[i];
  }
  out[1 + 3 * n] = p.k;
}

TrajectoryParams unpack(const double* v, int n_gauss) {
  TrajectoryParams p;
  p.n_gauss = n_gauss;
  p.ts = v[0];
  for (int i = 0; i < n_gauss; ++i) {
    p.A[i] = v[1 + i];
    p.t[i] = v[1 + n_gauss + i];
    p.s[i] = v[1 + 2 * n_gauss + i];
  }
  p.k = v[1 + 3 * n_gauss];
  return p;
}

std::string param_name(int i, int n_gauss) {
  if (i == 0) return "ts";
  if (i == 3 * n_gauss + 1) return "k";
  const int group = (i - 1) / n_gauss, idx = (i - 1) % n_gauss + 1;
  static const char* prefix[] = {"A", "t", "s"};
  return prefix[group] + std::to_string(idx);
}

void add_terminal_correction(const TerminalCorrection& c, double ts, double t, ReferenceSample& r) {
  // Chebyshev sum S(x) and its x-derivatives by the three-term recurrences
  //   T_{j+1} = 2x T_j - T_{j-1},  T'_{j+1} = 2 T_j + 2x T'_j - T'_{j-1},
  //   T''_{j+1} = 4 T'_j + 2x T''_j - T''_{j-1}.
  const double x = 2.0 * t / ts - 1.0;
  double T0 = 1.0, T1 = x, d0 = 0.0, d1 = 1.0, e0 = 0.0, e1 = 0.0;
  double S = c.c[0], dS = 0.0, ddS = 0.0;
  if (c.terms > 1) {
    S += c.c[1] * x;
    dS += c.c[1];
  }
  for (int j = 2; j < c.terms; ++j) {
    const double T = 2.0 * x * T1 - T0, d = 2.0 * T1 + 2.0 * x * d1 - d0, e = 4.0 * d1 + 2.0 * x * e1 - e0;
    S += c.c[j] * T;
    dS += c.c[j] * d;
    ddS += c.c[j] * e;
    T0 = T1, T1 = T, d0 = d1, d1 = d, e0 = e1, e1 = e;
  }
  // Time derivatives: dx/dt = 2 / ts; envelope w = tau^m with tau = t / ts.
  const double inv = 1.0 / ts, tau = t * inv;
  const int m = c.power;
  double tm2 = 1.0;  // tau^(m-2), by multiplication (m is a small integer)
  for (int i = 2; i < m; ++i) tm2 *= tau;
  const double w = tm2 * tau * tau, dw = m * tm2 * tau * inv, ddw = m * (m - 1) * tm2 * inv * inv;
  dS *= 2.0 * inv;
  ddS *= 4.0 * inv * inv;
  r.q += w * S;
  r.dq += dw * S + w * dS;
  r.ddq += ddw * S + 2.0 * dw * dS + w * ddS;
}

ReferenceSample ActiveTrajectory::operator()(double t) const {
  ReferenceSample r{q1s, 0.0, 0.0};
  // This is the prediction's right-hand side (eq. 10, the optimiser's inner loop): one
  // division per term, the rest products.
  // Gaussian bumps g = A t^2 E with E = exp(-(t - c)^2 / (2 s^2)); E' = a E, E'' = b E.
  // The exponents first, then all exponentials in one or two exp4 calls (vector_math.hpp):
  // lanes 0..n-1 the bumps, lane n the smooth step's -k t.
  const int n = p.n_gauss;
  double x[kMaxGaussians + 2] = {}, inv_s2[kMaxGaussians];
  for (int i = 0; i < n; ++i) {
    inv_s2[i] = 1.0 / (p.s[i] * p.s[i]);
    const double d = t - p.t[i];
    x[i] = -0.5 * d * d * inv_s2[i];
  }
  x[n] = -p.k * t;
  double E[kMaxGaussians + 2];
  for (int j = 0; j <= n; j += 4) {
    const Exp4 e = exp4(x[j], x[j + 1], x[j + 2], x[j + 3]);
    for (int l = 0; l < 4; ++l) E[j + l] = e.e[l];
  }
  const double t2 = t * t;
  for (int i = 0; i < n; ++i) {
    const double AE = p.A[i] * E[i];
    const double d = t - p.t[i];
    const double a = -d * inv_s2[i], b = (d * d * inv_s2[i] - 1.0) * inv_s2[i];
    r.q += AE * t2;
    r.dq += AE * (2.0 * t + t2 * a);
    r.ddq += AE * (2.0 + 4.0 * t * a + t2 * b);
  }
  // Smooth step h = N / D with N = u (k t + 1) - 1, D = u + 1, u = exp(-k t):
  //   h'  = k u (u - 1 - k t) / D^2
  //   h'' = k [P' / D^2 + 2 k u P / D^3],  P = u (u - 1 - k t),  P' = k u (k t - 2 u).
  const double k = p.k, u = E[n], inv_D = 1.0 / (u + 1.0), inv_D2 = inv_D * inv_D;
  const double delta = q1s - q1f;
  const double P = u * (u - 1.0 - k * t);
  const double dP = k * u * (k * t - 2.0 * u);
  r.q += (u * (k * t + 1.0) - 1.0) * inv_D * delta;
  r.dq += k * P * inv_D2 * delta;
  r.ddq += k * inv_D2 * (dP + 2.0 * k * u * P * inv_D) * delta;
  if (p.correction.terms > 0) add_terminal_correction(p.correction, p.ts, t, r);
  return r;
}

}  // namespace swingup
