#include "swingup/numerics/vector_math.hpp"

#include <cmath>

#if defined(SWINGUP_HAVE_LIBMVEC)
#include <immintrin.h>
// libmvec's AVX2 entry points, named by the x86-64 vector function ABI (the names GCC
// emits for `#pragma omp simd` loops over sin, cos and exp); glibc exports them.
extern "C" __m256d _ZGVdN4v_sin(__m256d);
extern "C" __m256d _ZGVdN4v_cos(__m256d);
extern "C" __m256d _ZGVdN4v_exp(__m256d);
extern "C" __m256d _ZGVdN4v_tanh(__m256d);
extern "C" __m256d _ZGVdN4v_log(__m256d);
#endif

namespace swingup {
namespace {

#if defined(SWINGUP_HAVE_LIBMVEC)
__attribute__((target("avx2"))) SinCos3 sincos3_avx2(double q0, double q1, double q2) {
  const __m256d v = _mm256_setr_pd(q0, q1, q2, 0.0);
  alignas(32) double sv[4], cv[4];
  _mm256_store_pd(sv, _ZGVdN4v_sin(v));
  _mm256_store_pd(cv, _ZGVdN4v_cos(v));
  return {{sv[0], sv[1], sv[2]}, {cv[0], cv[1], cv[2]}};
}

__attribute__((target("avx2"))) Exp4 exp4_avx2(double x0, double x1, double x2, double x3) {
  Exp4 r;
  _mm256_storeu_pd(r.e, _ZGVdN4v_exp(_mm256_setr_pd(x0, x1, x2, x3)));
  return r;
}

__attribute__((target("avx2"))) Four tanh4_avx2(double x0, double x1, double x2, double x3) {
  Four r;
  _mm256_storeu_pd(r.v, _ZGVdN4v_tanh(_mm256_setr_pd(x0, x1, x2, x3)));
  return r;
}

__attribute__((target("avx2"))) LogCos4 log_cos4_avx2(double u0, double u1, double u2, double u3, double w0, double w1,
                                                      double w2, double w3) {
  LogCos4 r;
  _mm256_storeu_pd(r.log.v, _ZGVdN4v_log(_mm256_setr_pd(u0, u1, u2, u3)));
  _mm256_storeu_pd(r.cos.v, _ZGVdN4v_cos(_mm256_setr_pd(w0, w1, w2, w3)));
  return r;
}

// Four values a call; a short last group is padded with zeros (a lane's result does not
// depend on its neighbours: the kernels are lane-wise, their special-case path too).
__attribute__((target("avx2"))) void sin_cos_avx2(const double* x, int n, double* s, double* c) {
  for (int i = 0; i < n; i += 4) {
    alignas(32) double in[4] = {0, 0, 0, 0}, so[4], co[4];
    for (int k = 0; k < 4 && i + k < n; ++k) in[k] = x[i + k];
    const __m256d v = _mm256_load_pd(in);
    _mm256_store_pd(so, _ZGVdN4v_sin(v));
    _mm256_store_pd(co, _ZGVdN4v_cos(v));
    for (int k = 0; k < 4 && i + k < n; ++k) s[i + k] = so[k], c[i + k] = co[k];
  }
}

bool cpu_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
#endif

// A function-local static, so every caller (static initialisers too) sees the same path.
bool vectorised() {
#if defined(SWINGUP_HAVE_LIBMVEC)
  static const bool v = cpu_has_avx2();
  return v;
#else
  return false;
#endif
}

}  // namespace

SinCos3 sincos3(double q0, double q1, double q2) {
#if defined(SWINGUP_HAVE_LIBMVEC)
  if (vectorised()) return sincos3_avx2(q0, q1, q2);
#endif
  return {{std::sin(q0), std::sin(q1), std::sin(q2)}, {std::cos(q0), std::cos(q1), std::cos(q2)}};
}

Exp4 exp4(double x0, double x1, double x2, double x3) {
#if defined(SWINGUP_HAVE_LIBMVEC)
  if (vectorised()) return exp4_avx2(x0, x1, x2, x3);
#endif
  return {{std::exp(x0), std::exp(x1), std::exp(x2), std::exp(x3)}};
}

Four tanh4(double x0, double x1, double x2, double x3) {
#if defined(SWINGUP_HAVE_LIBMVEC)
  if (vectorised()) return tanh4_avx2(x0, x1, x2, x3);
#endif
  return {{std::tanh(x0), std::tanh(x1), std::tanh(x2), std::tanh(x3)}};
}

LogCos4 log_cos4(double u0, double u1, double u2, double u3, double w0, double w1, double w2, double w3) {
#if defined(SWINGUP_HAVE_LIBMVEC)
  if (vectorised()) return log_cos4_avx2(u0, u1, u2, u3, w0, w1, w2, w3);
#endif
  return {{{std::log(u0), std::log(u1), std::log(u2), std::log(u3)}}, {{std::cos(w0), std::cos(w1), std::cos(w2), std::cos(w3)}}};
}

void sin_cos_lanes(const double* x, int n, double* s, double* c) {
#if defined(SWINGUP_HAVE_LIBMVEC)
  if (vectorised()) return sin_cos_avx2(x, n, s, c);
#endif
  for (int i = 0; i < n; ++i) s[i] = std::sin(x[i]), c[i] = std::cos(x[i]);
}

bool vector_math_is_vectorised() { return vectorised(); }

}  // namespace swingup
