#pragma once
// The hot paths' transcendental functions, several arguments per call: the model's three
// sines and cosines (eq. 10's right-hand side needs those of q1, q2 and q3 and nothing
// else transcendental), eq. (6)'s exponentials (one per Gaussian term and one for the
// smooth step), the joints' Coulomb friction (tanh) and the measurement noise's
// Box-Muller draws (log and cos).
//
// On x86-64 CPUs with AVX2 they are glibc's vector math library (libmvec's 4-lane AVX2
// kernels: about 12 ns for the three sincos against 33 ns for three scalar calls, 5.5 ns
// for up to four exp against 11 ns for three; BM_Sincos3, BM_Exp4, BM_Tanh4 and
// BM_LogCos4 in bench/bench_main.cpp); elsewhere, or where the build found no libmvec, the
// std:: functions. Both are within a few ulp of the exact values (tests/test_model.cpp
// checks 4 ulp), but they are not bitwise equal: results are reproducible between machines
// that take the same path (docs/performance.md, 'The right-hand side').
//
// The arguments come by value, in registers: a vector built from memory that scalar
// stores have just written stalls store forwarding (20 ns here, more than the kernels).
namespace swingup {

struct SinCos3 {
  double s[3];  ///< sin(q_i)
  double c[3];  ///< cos(q_i)
};
SinCos3 sincos3(double q0, double q1, double q2);

struct Exp4 {
  double e[4];  ///< exp(x_i)
};
Exp4 exp4(double x0, double x1, double x2, double x3);

/// Four values of one function, each lane-wise (a value does not depend on its neighbours).
struct Four {
  double v[4];
};
/// tanh(x_i): the joints' Coulomb friction (three joints a call, or one joint of four
/// trials in lanes).
Four tanh4(double x0, double x1, double x2, double x3);
/// log(u_i) and cos(w_i): Box-Muller's two transcendental functions for up to four normal
/// draws at once (CounterRng::normals).
struct LogCos4 {
  Four log, cos;
};
LogCos4 log_cos4(double u0, double u1, double u2, double u3, double w0, double w1, double w2, double w3);

/// sin(x_i) and cos(x_i) for n values, each as sincos3 computes it (the same kernel, or
/// std::sin and std::cos where it does not run): the trials-in-lanes model (lanes.hpp)
/// agrees bitwise with the scalar one.
void sin_cos_lanes(const double* x, int n, double* s, double* c);

/// True when these run on libmvec's AVX2 kernels (fixed at start-up by the CPU).
bool vector_math_is_vectorised();

}  // namespace swingup
