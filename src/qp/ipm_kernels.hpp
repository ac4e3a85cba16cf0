#pragma once
// Private: the small dense kernels of the IPM core (ipm_*.cpp). nu is 1..3 here, where Eigen's
// LLT and triangular views go through its general blocked kernels, so the Cholesky factor and
// its solves are written out. n is the runtime size; for fixed-size types the compile-time size
// is used instead. The factor keeps 1/L(i,i) on its diagonal: the solves multiply instead of
// dividing (a division's latency would sit on the backward recursion's critical path).
// The register-blocked stage kernels are ipm_kernels_simd.hpp's, on the build's packets or, chosen
// at run time (Isa), on AVX2 (ipm_kernels_avx2.hpp).
#include "ipm_kernels_avx2.hpp"
#include "ipm_kernels_simd.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace slung::qp::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// No other pointer of the function reaches the same elements (the row loops' arrays).
#define SLUNG_RESTRICT __restrict

/// True unless one of p[0 … n−1] is ±∞ or NaN. On the bits, so that the loop is a vector
/// integer reduction (a floating-point one could not be reordered): the exponent field is all
/// ones exactly for the non-finite values, and adding 2⁵² to it then carries into the sign bit.
inline bool allFiniteFlat(const double* p, int n) {
  constexpr std::uint64_t kExp = 0x7ff0000000000000ULL, kCarry = 1ULL << 52;
  std::uint64_t bad = 0;
  for (int i = 0; i < n; ++i) {
    std::uint64_t b;
    std::memcpy(&b, p + i, sizeof b);
    bad |= (b & kExp) + kCarry;
  }
  return (bad >> 63) == 0;
}

/// v resized to n elements, each V::Zero(rows) (setup only: allocates).
template <class V>
void sizeAll(std::vector<V>& v, std::size_t n, Eigen::Index rows) {
  v.resize(n);
  for (auto& e : v) e = V::Zero(rows);
}

/// v resized to n elements, each M::Zero(rows, cols) (setup only: allocates).
template <class M>
void sizeAll(std::vector<M>& v, std::size_t n, Eigen::Index rows, Eigen::Index cols) {
  v.resize(n);
  for (auto& e : v) e = M::Zero(rows, cols);
}

/// a·b for the stage kernels. Both sizes fixed: Eigen's coefficient-based product, unrolled and
/// vectorised in registers; for 12×12 operands Eigen would otherwise take its blocked GEMM, whose
/// packing costs more than the arithmetic at this size. Dynamic sizes keep the blocked product.
template <class L, class R>
auto mul(const L& a, const R& b) {
  if constexpr (L::SizeAtCompileTime != Eigen::Dynamic && R::SizeAtCompileTime != Eigen::Dynamic)
    return a.lazyProduct(b);
  else
    return a * b;
}

/// The SIMD packet the blocked kernels use for an M-row column-major operand: the widest of
/// this build whose width divides M (SSE2: 2 doubles; AVX and AVX-512: 4 for M = 12).
template <int M>
struct Packing {
  using Packet = typename Eigen::internal::find_best_packet<double, M>::type;
  static constexpr int size = Eigen::internal::unpacket_traits<Packet>::size;
  /// The kernels apply: M fixed, a whole number of packets per column.
  static constexpr bool fits = M != Eigen::Dynamic && size > 1 && M % size == 0;
};

/// The stages take the register-blocked kernels below for NX fixed, a whole number of packets
/// and at least 8: below that Eigen's unrolled coefficient-based product is as fast.
template <int NX, int NU>
inline constexpr bool kBlockedStage = NX != Eigen::Dynamic && NU != Eigen::Dynamic &&
                                      NX >= 8 && Packing<NX>::fits;

/// The build's own packets (Packing<M>) as simd::'s vector policy: the portable kernels.
template <int M>
struct EigenOps {
  using Pk = typename Packing<M>::Packet;
  static constexpr int size = Packing<M>::size;
  static SLUNG_QP_ALWAYS_INLINE Pk load(const double* p) { return Eigen::internal::ploadu<Pk>(p); }
  static SLUNG_QP_ALWAYS_INLINE void store(double* p, Pk v) { Eigen::internal::pstoreu(p, v); }
  static SLUNG_QP_ALWAYS_INLINE Pk set1(double s) { return Eigen::internal::pset1<Pk>(s); }
  static SLUNG_QP_ALWAYS_INLINE Pk zero() { return Eigen::internal::pset1<Pk>(0.0); }
  static SLUNG_QP_ALWAYS_INLINE Pk add(Pk a, Pk b) { return Eigen::internal::padd(a, b); }
  static SLUNG_QP_ALWAYS_INLINE Pk mul(Pk a, Pk b) { return Eigen::internal::pmul(a, b); }
  /// a·b + c
  static SLUNG_QP_ALWAYS_INLINE Pk madd(Pk a, Pk b, Pk c) { return Eigen::internal::pmadd(a, b, c); }
  /// c − a·b
  static SLUNG_QP_ALWAYS_INLINE Pk nmadd(Pk a, Pk b, Pk c) {
    return Eigen::internal::psub(c, Eigen::internal::pmul(a, b));
  }
  static SLUNG_QP_ALWAYS_INLINE double redux(Pk v) { return Eigen::internal::predux(v); }
  /// The size×size block in t[0 … size−1] (one packet a column) transposed in place.
  static SLUNG_QP_ALWAYS_INLINE void transpose(Pk* t) {
    Eigen::internal::PacketBlock<Pk, size> b;
    for (int c = 0; c < size; ++c) b.packet[c] = t[c];
    Eigen::internal::ptranspose(b);
    for (int c = 0; c < size; ++c) t[c] = b.packet[c];
  }
};

using simd::ColMajor;
using simd::Transposed;

/// The portable kernels: simd::'s on the build's packets (Packing<M>::fits).
template <int M, int K, int N>
inline void gemm(const double* a, const double* b, double* c) {
  simd::gemm<EigenOps<M>, M, K, N>(a, b, c);
}
template <int M, int K, int N>
inline void gemmAdd(const double* a, const double* b, const double* c0, double* c) {
  simd::gemmAdd<EigenOps<M>, M, K, N>(a, b, c0, c);
}
template <int M, int K, int KG>
inline void symmLowerUpdate(const double* a, const double* b, const double* g, const double* c0,
                            double* c) {
  simd::symmLowerUpdate<EigenOps<M>, M, K, KG>(a, b, g, c0, c);
}
template <int K, int M, bool Init>
inline void gemvT(const double* m, const double* x, const double* y0, double* y) {
  simd::gemvT<EigenOps<K>, K, M, Init>(m, x, y0, y);
}
template <int M>
inline void transposeSquare(const double* a, double* at) {
  simd::transposeSquare<EigenOps<M>, M>(a, at);
}
template <int M, int K, bool Init>
inline void gemv(const double* m, const double* x, const double* y0, double* y) {
  simd::gemv<EigenOps<M>, M, K, Init>(m, x, y0, y);
}

/// The same kernels with the instruction set chosen at run time (ipm_kernels_avx2.hpp): the
/// AVX2 kernels where isa says so and they are compiled for these sizes, else the portable ones.
template <int M, int K, int N>
inline void gemm(Isa isa, const double* a, const double* b, double* c) {
  if constexpr (avx2::kCompiled<M>)
    if (isa == Isa::Avx2Fma) return avx2::gemm<M, K, N>(a, b, c);
  gemm<M, K, N>(a, b, c);
}
template <int M, int K, int N>
inline void gemmAdd(Isa isa, const double* a, const double* b, const double* c0, double* c) {
  if constexpr (avx2::kCompiled<M>)
    if (isa == Isa::Avx2Fma) return avx2::gemmAdd<M, K, N>(a, b, c0, c);
  gemmAdd<M, K, N>(a, b, c0, c);
}
template <int M, int K, int KG>
inline void symmLowerUpdate(Isa isa, const double* a, const double* b, const double* g,
                            const double* c0, double* c) {
  if constexpr (avx2::kCompiled<M>)
    if (isa == Isa::Avx2Fma) return avx2::symmLowerUpdate<M, K, KG>(a, b, g, c0, c);
  symmLowerUpdate<M, K, KG>(a, b, g, c0, c);
}
template <int K, int M, bool Init>
inline void gemvT(Isa isa, const double* m, const double* x, const double* y0, double* y) {
  if constexpr (avx2::kCompiled<K>)
    if (isa == Isa::Avx2Fma) return avx2::gemvT<K, M, Init>(m, x, y0, y);
  gemvT<K, M, Init>(m, x, y0, y);
}
template <int M>
inline void transposeSquare(Isa isa, const double* a, double* at) {
  if constexpr (avx2::kCompiled<M>)
    if (isa == Isa::Avx2Fma) return avx2::transposeSquare<M>(a, at);
  transposeSquare<M>(a, at);
}
template <int M, int K, bool Init>
inline void gemv(Isa isa, const double* m, const double* x, const double* y0, double* y) {
  if constexpr (avx2::kCompiled<M>)
    if (isa == Isa::Avx2Fma) return avx2::gemv<M, K, Init>(m, x, y0, y);
  gemv<M, K, Init>(m, x, y0, y);
}

/// Largest α ∈ (0, amax] with v + α·dv ≥ 0 on the first n elements (amax when no component
/// tightens). v + amax·dv < 0 (dv < 0) is the test, so only a component that tightens divides.
/// Four components are tested at a time without a branch each: a group none of which blocks at
/// the current amax (nearly every group: dv's signs are a coin toss a predictor cannot learn)
/// leaves amax as it is, and a group that may block takes the one-by-one test, so the result is
/// that of testing every component in order.
inline double boundaryStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv, int n,
                           double amax) {
  const double* pv = v.data();
  const double* pd = dv.data();
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const bool any = (pv[i] + amax * pd[i] < 0.0) | (pv[i + 1] + amax * pd[i + 1] < 0.0) |
                     (pv[i + 2] + amax * pd[i + 2] < 0.0) | (pv[i + 3] + amax * pd[i + 3] < 0.0);
    if (!any) continue;
    for (int j = i; j < i + 4; ++j)
      if (pd[j] < 0.0 && pv[j] + amax * pd[j] < 0.0) amax = -pv[j] / pd[j];
  }
  for (; i < n; ++i)
    if (pd[i] < 0.0 && pv[i] + amax * pd[i] < 0.0) amax = -pv[i] / pd[i];
  return amax;
}

/// A = L Lᵀ with L lower and 1/L(i,i) stored on its diagonal; false unless A ≻ 0 (NaN too).
template <class M>
bool cholesky(const M& A, M& L, int n) {
  constexpr int kN = M::RowsAtCompileTime;
  if constexpr (kN != Eigen::Dynamic) n = kN;
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int p = 0; p < j; ++p) d -= L(j, p) * L(j, p);
    if (!(d > 0.0)) return false;
    const double inv = 1.0 / std::sqrt(d);
    L(j, j) = inv;
    for (int i = j + 1; i < n; ++i) {
      double v = A(i, j);
      for (int p = 0; p < j; ++p) v -= L(i, p) * L(j, p);
      L(i, j) = v * inv;
    }
  }
  return true;
}

/// x ← L⁻¹x (x: n×m), L from cholesky().
template <class M, class X>
void lowerSolve(const M& L, X& x, int n) {
  constexpr int kN = M::RowsAtCompileTime;
  if constexpr (kN != Eigen::Dynamic) n = kN;
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (int i = 0; i < n; ++i) {
      double v = x(i, c);
      for (int p = 0; p < i; ++p) v -= L(i, p) * x(p, c);
      x(i, c) = v * L(i, i);
    }
}

/// x ← L⁻ᵀx (x: n×m), L from cholesky().
template <class M, class X>
void upperSolve(const M& L, X& x, int n) {
  constexpr int kN = M::RowsAtCompileTime;
  if constexpr (kN != Eigen::Dynamic) n = kN;
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    for (int i = n - 1; i >= 0; --i) {
      double v = x(i, c);
      for (int p = i + 1; p < n; ++p) v -= L(p, i) * x(p, c);
      x(i, c) = v * L(i, i);
    }
}

}  // namespace slung::qp::detail
