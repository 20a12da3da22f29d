#include "swingup/trajectory.hpp"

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

ReferenceSample ActiveTrajectory::operator()(double t) const {
  ReferenceSample r{q1s, 0.0, 0.0};
  // Gaussian bumps g = A t^2 E with E = exp(-(t - c)^2 / (2 s^2)).
  for (int i = 0; i < p.n_gauss; ++i) {
    const double inv_s2 = 1.0 / (p.s[i] * p.s[i]);
    const double u = t - p.t[i];
    const double E = std::exp(-0.5 * u * u * inv_s2);
    const double dE = -u * inv_s2 * E;                   // E'
    const double ddE = (u * u * inv_s2 - 1.0) * inv_s2 * E;  // E''
    r.q += p.A[i] * t * t * E;
    r.dq += p.A[i] * (2.0 * t * E + t * t * dE);
    r.ddq += p.A[i] * (2.0 * E + 4.0 * t * dE + t * t * ddE);
  }
  // Smooth step h = N / D with N = u (k t + 1) - 1, D = u + 1, u = exp(-k t):
  //   h'  = k u (u - 1 - k t) / D^2
  //   h'' = k [P' / D^2 + 2 k u P / D^3],  P = u (u - 1 - k t),  P' = k u (k t - 2 u).
  const double k = p.k, u = std::exp(-k * t), D = u + 1.0;
  const double delta = q1s - q1f;
  const double P = u * (u - 1.0 - k * t);
  const double dP = k * u * (k * t - 2.0 * u);
  r.q += (u * (k * t + 1.0) - 1.0) / D * delta;
  r.dq += k * P / (D * D) * delta;
  r.ddq += k * (dP / (D * D) + 2.0 * k * u * P / (D * D * D)) * delta;
  return r;
}

}  // namespace swingup
