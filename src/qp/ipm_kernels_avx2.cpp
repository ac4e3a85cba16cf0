// The stage kernels of ipm_kernels_simd.hpp on AVX2 packets with fused multiply-adds. This is
// the one file of the library compiled with -mavx2 -mfma (CMakeLists.txt): it includes nothing
// but the intrinsics and the two kernel headers, which include nothing, so no inline function
// compiled here for AVX2 can be linked into the portable code. Its functions run only where
// avx2Available() (ipm_isa.cpp).
#include "ipm_kernels_avx2.hpp"
#include "ipm_kernels_simd.hpp"

#if defined(SLUNG_QP_AVX2_KERNELS) && defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>

namespace slung::qp::detail::avx2 {
namespace {

/// Four doubles a packet (simd::'s vector policy).
struct Ops {
  using Pk = __m256d;
  static constexpr int size = 4;
  static SLUNG_QP_ALWAYS_INLINE Pk load(const double* p) { return _mm256_loadu_pd(p); }
  static SLUNG_QP_ALWAYS_INLINE void store(double* p, Pk v) { _mm256_storeu_pd(p, v); }
  static SLUNG_QP_ALWAYS_INLINE Pk set1(double s) { return _mm256_set1_pd(s); }
  static SLUNG_QP_ALWAYS_INLINE Pk zero() { return _mm256_setzero_pd(); }
  static SLUNG_QP_ALWAYS_INLINE Pk add(Pk a, Pk b) { return _mm256_add_pd(a, b); }
  static SLUNG_QP_ALWAYS_INLINE Pk mul(Pk a, Pk b) { return _mm256_mul_pd(a, b); }
  /// a·b + c, rounded once
  static SLUNG_QP_ALWAYS_INLINE Pk madd(Pk a, Pk b, Pk c) { return _mm256_fmadd_pd(a, b, c); }
  /// c − a·b, rounded once
  static SLUNG_QP_ALWAYS_INLINE Pk nmadd(Pk a, Pk b, Pk c) { return _mm256_fnmadd_pd(a, b, c); }
  static SLUNG_QP_ALWAYS_INLINE double redux(Pk v) {
    const __m128d s = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
  }
  /// The 4×4 block in t[0 … 3] (one packet a column) transposed in place.
  static SLUNG_QP_ALWAYS_INLINE void transpose(Pk* t) {
    const __m256d a = _mm256_unpacklo_pd(t[0], t[1]), b = _mm256_unpackhi_pd(t[0], t[1]);
    const __m256d c = _mm256_unpacklo_pd(t[2], t[3]), d = _mm256_unpackhi_pd(t[2], t[3]);
    t[0] = _mm256_permute2f128_pd(a, c, 0x20);
    t[1] = _mm256_permute2f128_pd(b, d, 0x20);
    t[2] = _mm256_permute2f128_pd(a, c, 0x31);
    t[3] = _mm256_permute2f128_pd(b, d, 0x31);
  }
};

}  // namespace

template <int M, int K, int N>
void gemm(const double* a, const double* b, double* c) {
  simd::gemm<Ops, M, K, N>(a, b, c);
}
template <int M, int K, int N>
void gemmAdd(const double* a, const double* b, const double* c0, double* c) {
  simd::gemmAdd<Ops, M, K, N>(a, b, c0, c);
}
template <int M, int K, int KG>
void symmLowerUpdate(const double* a, const double* b, const double* g, const double* c0,
                     double* c) {
  simd::symmLowerUpdate<Ops, M, K, KG>(a, b, g, c0, c);
}
template <int K, int M, bool Init>
void gemvT(const double* m, const double* x, const double* y0, double* y) {
  simd::gemvT<Ops, K, M, Init>(m, x, y0, y);
}
template <int M>
void transposeSquare(const double* a, double* at) {
  simd::transposeSquare<Ops, M>(a, at);
}
template <int M, int K, bool Init>
void gemv(const double* m, const double* x, const double* y0, double* y) {
  simd::gemv<Ops, M, K, Init>(m, x, y0, y);
}

// The 12×3 core's sizes (ipm_kkt.cpp, ipm_residuals.cpp, ipm_load.cpp) and those of the tests
// (tests/qp/kernels_test.cpp: a last column block narrower than the others, odd inner sizes).
#define SLUNG_QP_GEMM(M, K, N)                                               \
  template void gemm<M, K, N>(const double*, const double*, double*); \
  template void gemmAdd<M, K, N>(const double*, const double*, const double*, double*);
#define SLUNG_QP_GEMV(M, K)                                                            \
  template void gemv<M, K, false>(const double*, const double*, const double*, double*); \
  template void gemv<M, K, true>(const double*, const double*, const double*, double*);  \
  template void gemvT<M, K, false>(const double*, const double*, const double*, double*); \
  template void gemvT<M, K, true>(const double*, const double*, const double*, double*);
SLUNG_QP_GEMM(12, 12, 3)
SLUNG_QP_GEMM(12, 12, 12)
SLUNG_QP_GEMM(12, 5, 7)
SLUNG_QP_GEMV(12, 12)
SLUNG_QP_GEMV(12, 3)
SLUNG_QP_GEMV(12, 5)
#undef SLUNG_QP_GEMM
#undef SLUNG_QP_GEMV
template void symmLowerUpdate<12, 12, 3>(const double*, const double*, const double*,
                                         const double*, double*);
template void symmLowerUpdate<12, 7, 2>(const double*, const double*, const double*,
                                        const double*, double*);
template void transposeSquare<12>(const double*, double*);

}  // namespace slung::qp::detail::avx2
#endif
