#pragma once
// Private: the register-blocked column-major stage kernels, written once on a vector policy V
// (the packet type, its width and its load, store, broadcast, add, multiply, multiply-add,
// horizontal sum and square transpose). ipm_kernels.hpp instantiates them on the build's own
// packets through Eigen; ipm_kernels_avx2.cpp on AVX2 with fused multiply-adds, compiled for
// that instruction set alone. This header includes nothing, so that the AVX2 file compiles no
// inline code the rest of the library could link to.

#if defined(__GNUC__)
#define SLUNG_QP_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SLUNG_QP_ALWAYS_INLINE inline
#endif

namespace slung::qp::detail::simd {

/// Register blocking of an M-row column-major operand on V's packets.
template <class V, int M>
struct Blocking {
  static constexpr int size = V::size;
  /// The kernels apply: a whole number of packets per column.
  static constexpr bool fits = M > 0 && size > 1 && M % size == 0;
  static constexpr int per_col = fits ? M / size : 1;
  /// Result columns per register block: about 12 accumulators, which leaves the operand and
  /// broadcast registers of SSE2's and AVX2's 16.
  static constexpr int cols = per_col >= 12 ? 1 : 12 / per_col;
};

/// Column-major view of a contiguous K×N operand as b(r, j).
struct ColMajor {
  const double* p;
  int ld;
  double operator()(int r, int j) const { return p[r + j * ld]; }
};
/// The transpose of a contiguous column-major N×K operand as b(r, j) = m(j, r).
struct Transposed {
  const double* p;
  int ld;
  double operator()(int r, int j) const { return p[j + r * ld]; }
};

/// One register block of a column-major product: columns j0 … j0+JB−1 of
/// c = [c0] + a1·b1 − a2·b2, packet rows P0 … of M (a lower-triangle caller skips the packets
/// above the block's diagonal). a1: M×K1 and a2: M×K2 contiguous column-major; b1(r, j), b2(r, j)
/// return the right operands' elements. The JB·(M/size) accumulators stay in registers over the
/// inner dimension: each packet of a is loaded once per block, each element of b broadcast once.
template <class V, int M, int K1, int K2, int JB, int P0, bool Init, class B1, class B2>
SLUNG_QP_ALWAYS_INLINE void productBlock(const double* a1, const B1& b1, const double* a2,
                                         const B2& b2, const double* c0, double* c, int j0) {
  using Pk = typename V::Pk;
  constexpr int S = V::size, PC = M / S;
  Pk acc[PC][JB];
  for (int jj = 0; jj < JB; ++jj)
    for (int p = P0; p < PC; ++p)
      acc[p][jj] = Init ? V::load(c0 + (j0 + jj) * M + p * S) : V::zero();
  for (int r = 0; r < K2; ++r)
    for (int jj = 0; jj < JB; ++jj) {
      const Pk bb = V::set1(b2(r, j0 + jj));
      for (int p = P0; p < PC; ++p)
        acc[p][jj] = V::nmadd(V::load(a2 + r * M + p * S), bb, acc[p][jj]);
    }
  for (int r = 0; r < K1; ++r)
    for (int jj = 0; jj < JB; ++jj) {
      const Pk bb = V::set1(b1(r, j0 + jj));
      for (int p = P0; p < PC; ++p)
        acc[p][jj] = V::madd(V::load(a1 + r * M + p * S), bb, acc[p][jj]);
    }
  for (int jj = 0; jj < JB; ++jj)
    for (int p = P0; p < PC; ++p) V::store(c + (j0 + jj) * M + p * S, acc[p][jj]);
}

/// The blocks of columns J0 … N−1 (unrolled at compile time, so every index is a constant
/// and the accumulators are registers).
template <class V, int M, int K1, int K2, int N, bool Lower, bool Init, int J0 = 0, class B1,
          class B2>
SLUNG_QP_ALWAYS_INLINE void productCols(const double* a1, const B1& b1, const double* a2,
                                        const B2& b2, const double* c0, double* c) {
  if constexpr (J0 < N) {
    constexpr int JB = J0 + Blocking<V, M>::cols <= N ? Blocking<V, M>::cols : N - J0;
    constexpr int P0 = Lower ? J0 / V::size : 0;
    productBlock<V, M, K1, K2, JB, P0, Init>(a1, b1, a2, b2, c0, c, J0);
    productCols<V, M, K1, K2, N, Lower, Init, J0 + JB>(a1, b1, a2, b2, c0, c);
  }
}

/// c = a·b; a: M×K, b: K×N, c: M×N, all contiguous column-major (Blocking<V, M>::fits).
template <class V, int M, int K, int N>
SLUNG_QP_ALWAYS_INLINE void gemm(const double* a, const double* b, double* c) {
  productCols<V, M, K, 0, N, false, false>(a, ColMajor{b, K}, nullptr, ColMajor{nullptr, 0},
                                           nullptr, c);
}
/// c = c0 + a·b (c0 may be c).
template <class V, int M, int K, int N>
SLUNG_QP_ALWAYS_INLINE void gemmAdd(const double* a, const double* b, const double* c0, double* c) {
  productCols<V, M, K, 0, N, false, true>(a, ColMajor{b, K}, nullptr, ColMajor{nullptr, 0}, c0, c);
}
/// The lower triangle (and the packets above it up to the block's diagonal) of the symmetric
/// c = c0 + a·b − g·gᵀ; a: M×K, b: K×M, g: M×KG. The strict upper triangle is left to the caller.
template <class V, int M, int K, int KG>
SLUNG_QP_ALWAYS_INLINE void symmLowerUpdate(const double* a, const double* b, const double* g,
                                            const double* c0, double* c) {
  productCols<V, M, K, KG, M, true, true>(a, ColMajor{b, K}, g, Transposed{g, M}, c0, c);
}

/// y = [y0 +] mᵀ·x for a contiguous column-major K×M m (Blocking<V, K>::fits): output i is
/// column i's dot product with x, accumulated along the column in two chains; `size` of them are
/// reduced together by one packet transpose (the last M % size one by one) instead of a
/// horizontal sum each.
template <class V, int K, int M, bool Init>
SLUNG_QP_ALWAYS_INLINE void gemvT(const double* m, const double* x, const double* y0, double* y) {
  using Pk = typename V::Pk;
  constexpr int S = V::size, PK = K / S, MS = M - M % S;
  Pk xs[PK];
  for (int p = 0; p < PK; ++p) xs[p] = V::load(x + p * S);
  const auto dot = [&](int i) {
    Pk even = V::mul(V::load(m + i * K), xs[0]);
    Pk odd = V::zero();
    for (int p = 1; p < PK; ++p) {
      const Pk t = V::load(m + i * K + p * S);
      if (p % 2 == 0)
        even = V::madd(t, xs[p], even);
      else
        odd = V::madd(t, xs[p], odd);
    }
    return V::add(even, odd);
  };
  for (int i = 0; i < MS; i += S) {
    Pk t[S];
    for (int c = 0; c < S; ++c) t[c] = dot(i + c);
    V::transpose(t);
    Pk v = t[0];
    for (int c = 1; c < S; ++c) v = V::add(v, t[c]);
    if constexpr (Init) v = V::add(V::load(y0 + i), v);
    V::store(y + i, v);
  }
  for (int i = MS; i < M; ++i) {
    const double v = V::redux(dot(i));
    y[i] = Init ? y0[i] + v : v;
  }
}

/// at = aᵀ for a contiguous column-major M×M a (Blocking<V, M>::fits), by packet-square blocks
/// transposed in registers rather than element by element.
template <class V, int M>
SLUNG_QP_ALWAYS_INLINE void transposeSquare(const double* a, double* at) {
  using Pk = typename V::Pk;
  constexpr int S = V::size;
  for (int bj = 0; bj < M; bj += S)
    for (int bi = 0; bi < M; bi += S) {
      Pk blk[S];
      for (int c = 0; c < S; ++c) blk[c] = V::load(a + (bj + c) * M + bi);
      V::transpose(blk);
      for (int c = 0; c < S; ++c) V::store(at + (bi + c) * M + bj, blk[c]);
    }
}

/// y = [y0 +] m·x for a contiguous column-major M×K m (Blocking<V, M>::fits). Each x(r) is
/// broadcast once; the even and the odd r accumulate apart and y0 is added last, which halves
/// the dependent additions from x and y0 to y: the Riccati recursions run through these products.
template <class V, int M, int K, bool Init>
SLUNG_QP_ALWAYS_INLINE void gemv(const double* m, const double* x, const double* y0, double* y) {
  using Pk = typename V::Pk;
  constexpr int S = V::size, PC = M / S;
  Pk even[PC], odd[PC];  // constant indices only, so that they stay registers
  for (int p = 0; p < PC; ++p) even[p] = odd[p] = V::zero();
  for (int r = 0; r + 1 < K; r += 2) {
    const Pk x0 = V::set1(x[r]), x1 = V::set1(x[r + 1]);
    for (int p = 0; p < PC; ++p) {
      even[p] = V::madd(V::load(m + r * M + p * S), x0, even[p]);
      odd[p] = V::madd(V::load(m + (r + 1) * M + p * S), x1, odd[p]);
    }
  }
  if constexpr (K % 2 != 0) {
    const Pk xl = V::set1(x[K - 1]);
    for (int p = 0; p < PC; ++p) even[p] = V::madd(V::load(m + (K - 1) * M + p * S), xl, even[p]);
  }
  for (int p = 0; p < PC; ++p) {
    Pk v = V::add(even[p], odd[p]);
    if constexpr (Init) v = V::add(V::load(y0 + p * S), v);
    V::store(y + p * S, v);
  }
}

}  // namespace slung::qp::detail::simd
