#pragma once
// Private: the small dense kernels of the IPM core (ipm_*.cpp). nu is 1..3 here, where Eigen's
// LLT and triangular views go through its general blocked kernels, so the Cholesky factor and
// its solves are written out. n is the runtime size; for fixed-size types the compile-time size
// is used instead. The factor keeps 1/L(i,i) on its diagonal: the solves multiply instead of
// dividing (a division's latency would sit on the backward recursion's critical path).
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace slung::qp::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// No other pointer of the function reaches the same elements (the row loops' arrays).
#define SLUNG_RESTRICT __restrict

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
  static constexpr int per_col = fits ? M / size : 1;
  /// Result columns per register block: about 12 accumulators, which leaves the operand and
  /// broadcast registers of SSE2's and AVX2's 16.
  static constexpr int cols = per_col >= 12 ? 1 : 12 / per_col;
};

/// The stages take the register-blocked kernels below for NX fixed, a whole number of packets
/// and at least 8: below that Eigen's unrolled coefficient-based product is as fast.
template <int NX, int NU>
inline constexpr bool kBlockedStage = NX != Eigen::Dynamic && NU != Eigen::Dynamic &&
                                      NX >= 8 && Packing<NX>::fits;

/// One register block of a column-major product: columns j0 … j0+JB−1 of
/// c = [c0] + a1·b1 − a2·b2, packet rows P0 … of M (a lower-triangle caller skips the packets
/// above the block's diagonal). a1: M×K1 and a2: M×K2 contiguous column-major; b1(r, j), b2(r, j)
/// return the right operands' elements. The JB·(M/size) accumulators stay in registers over the
/// inner dimension: each packet of a is loaded once per block, each element of b broadcast once.
template <int M, int K1, int K2, int JB, int P0, bool Init, class B1, class B2>
EIGEN_ALWAYS_INLINE void productBlock(const double* a1, const B1& b1, const double* a2,
                                      const B2& b2, const double* c0, double* c, int j0) {
  namespace ei = Eigen::internal;
  using Pk = typename Packing<M>::Packet;
  constexpr int S = Packing<M>::size, PC = M / S;
  Pk acc[PC][JB];
  for (int jj = 0; jj < JB; ++jj)
    for (int p = P0; p < PC; ++p)
      acc[p][jj] = Init ? ei::ploadu<Pk>(c0 + (j0 + jj) * M + p * S) : ei::pset1<Pk>(0.0);
  for (int r = 0; r < K2; ++r)
    for (int jj = 0; jj < JB; ++jj) {
      const Pk bb = ei::pset1<Pk>(b2(r, j0 + jj));
      for (int p = P0; p < PC; ++p)
        acc[p][jj] = ei::psub(acc[p][jj], ei::pmul(ei::ploadu<Pk>(a2 + r * M + p * S), bb));
    }
  for (int r = 0; r < K1; ++r)
    for (int jj = 0; jj < JB; ++jj) {
      const Pk bb = ei::pset1<Pk>(b1(r, j0 + jj));
      for (int p = P0; p < PC; ++p)
        acc[p][jj] = ei::pmadd(ei::ploadu<Pk>(a1 + r * M + p * S), bb, acc[p][jj]);
    }
  for (int jj = 0; jj < JB; ++jj)
    for (int p = P0; p < PC; ++p) ei::pstoreu(c + (j0 + jj) * M + p * S, acc[p][jj]);
}

/// The blocks of columns J0 … N−1 (unrolled at compile time, so every index is a constant
/// and the accumulators are registers).
template <int M, int K1, int K2, int N, bool Lower, bool Init, int J0 = 0, class B1, class B2>
EIGEN_ALWAYS_INLINE void productCols(const double* a1, const B1& b1, const double* a2,
                                     const B2& b2, const double* c0, double* c) {
  if constexpr (J0 < N) {
    constexpr int JB = J0 + Packing<M>::cols <= N ? Packing<M>::cols : N - J0;
    constexpr int P0 = Lower ? J0 / Packing<M>::size : 0;
    productBlock<M, K1, K2, JB, P0, Init>(a1, b1, a2, b2, c0, c, J0);
    productCols<M, K1, K2, N, Lower, Init, J0 + JB>(a1, b1, a2, b2, c0, c);
  }
}

/// y = [y0 +] mᵀ·x for a fixed-size contiguous column-major K×M m (Packing<K>::fits): output i
/// is column i's dot product with x, accumulated along the column in two chains; `size` of them
/// are reduced together by one packet transpose (the last M % size one by one) instead of a
/// horizontal sum each.
template <int K, int M, bool Init>
inline void gemvT(const double* m, const double* x, const double* y0, double* y) {
  namespace ei = Eigen::internal;
  using Pk = typename Packing<K>::Packet;
  constexpr int S = Packing<K>::size, PK = K / S, MS = M - M % S;
  Pk xs[PK];
  for (int p = 0; p < PK; ++p) xs[p] = ei::ploadu<Pk>(x + p * S);
  const auto dot = [&](int i) {
    Pk even = ei::pmul(ei::ploadu<Pk>(m + i * K), xs[0]);
    Pk odd = ei::pset1<Pk>(0.0);
    for (int p = 1; p < PK; ++p) {
      const Pk t = ei::ploadu<Pk>(m + i * K + p * S);
      if (p % 2 == 0) even = ei::pmadd(t, xs[p], even);
      else odd = ei::pmadd(t, xs[p], odd);
    }
    return ei::padd(even, odd);
  };
  for (int i = 0; i < MS; i += S) {
    ei::PacketBlock<Pk, S> t;
    for (int c = 0; c < S; ++c) t.packet[c] = dot(i + c);
    ei::ptranspose(t);
    Pk v = t.packet[0];
    for (int c = 1; c < S; ++c) v = ei::padd(v, t.packet[c]);
    if constexpr (Init) v = ei::padd(ei::ploadu<Pk>(y0 + i), v);
    ei::pstoreu(y + i, v);
  }
  for (int i = MS; i < M; ++i) {
    const double v = ei::predux(dot(i));
    y[i] = Init ? y0[i] + v : v;
  }
}

/// at = aᵀ for a fixed-size contiguous column-major M×M a (Packing<M>::fits), by packet-square
/// blocks transposed in registers rather than element by element.
template <int M>
inline void transposeSquare(const double* a, double* at) {
  namespace ei = Eigen::internal;
  using Pk = typename Packing<M>::Packet;
  constexpr int S = Packing<M>::size;
  for (int bj = 0; bj < M; bj += S)
    for (int bi = 0; bi < M; bi += S) {
      ei::PacketBlock<Pk, S> blk;
      for (int c = 0; c < S; ++c) blk.packet[c] = ei::ploadu<Pk>(a + (bj + c) * M + bi);
      ei::ptranspose(blk);
      for (int c = 0; c < S; ++c) ei::pstoreu(at + (bi + c) * M + bj, blk.packet[c]);
    }
}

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

/// c = a·b; a: M×K, b: K×N, c: M×N, all fixed-size contiguous column-major (Packing<M>::fits).
template <int M, int K, int N>
inline void gemm(const double* a, const double* b, double* c) {
  productCols<M, K, 0, N, false, false>(a, ColMajor{b, K}, nullptr, ColMajor{nullptr, 0}, nullptr, c);
}
/// c = c0 + a·b (c0 may be c).
template <int M, int K, int N>
inline void gemmAdd(const double* a, const double* b, const double* c0, double* c) {
  productCols<M, K, 0, N, false, true>(a, ColMajor{b, K}, nullptr, ColMajor{nullptr, 0}, c0, c);
}
/// The lower triangle (and the packets above it up to the block's diagonal) of the symmetric
/// c = c0 + a·b − g·gᵀ; a: M×K, b: K×M, g: M×KG. The strict upper triangle is left to the caller.
template <int M, int K, int KG>
inline void symmLowerUpdate(const double* a, const double* b, const double* g, const double* c0,
                            double* c) {
  productCols<M, K, KG, M, true, true>(a, ColMajor{b, K}, g, Transposed{g, M}, c0, c);
}
/// y = [y0 +] m·x for a fixed-size contiguous column-major M×K m (Packing<M>::fits). Each x(r)
/// is broadcast once; the even and the odd r accumulate apart and y0 is added last, which
/// halves the dependent additions from x and y0 to y: the Riccati recursions run through
/// these products.
template <int M, int K, bool Init>
inline void gemv(const double* m, const double* x, const double* y0, double* y) {
  namespace ei = Eigen::internal;
  using Pk = typename Packing<M>::Packet;
  constexpr int S = Packing<M>::size, PC = M / S;
  Pk even[PC], odd[PC];  // constant indices only, so that they stay registers
  for (int p = 0; p < PC; ++p) even[p] = odd[p] = ei::pset1<Pk>(0.0);
  for (int r = 0; r + 1 < K; r += 2) {
    const Pk x0 = ei::pset1<Pk>(x[r]), x1 = ei::pset1<Pk>(x[r + 1]);
    for (int p = 0; p < PC; ++p) {
      even[p] = ei::pmadd(ei::ploadu<Pk>(m + r * M + p * S), x0, even[p]);
      odd[p] = ei::pmadd(ei::ploadu<Pk>(m + (r + 1) * M + p * S), x1, odd[p]);
    }
  }
  if constexpr (K % 2 != 0) {
    const Pk xl = ei::pset1<Pk>(x[K - 1]);
    for (int p = 0; p < PC; ++p)
      even[p] = ei::pmadd(ei::ploadu<Pk>(m + (K - 1) * M + p * S), xl, even[p]);
  }
  for (int p = 0; p < PC; ++p) {
    Pk v = ei::padd(even[p], odd[p]);
    if constexpr (Init) v = ei::padd(ei::ploadu<Pk>(y0 + p * S), v);
    ei::pstoreu(y + p * S, v);
  }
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
