#pragma once
// Private: the Riccati factorisation and Newton-step recursions of the small fixed-size cores,
// written once on a scalar type T that is either double (one sub-problem) or Lane2 (two
// sub-problems of the same size side by side in the two lanes of a SIMD register; CorePair).
// Every lane of a Lane2 runs exactly the operations, in exactly the order, of the double
// version: IEEE addition, multiplication, division and square root are the same in a packet as
// in a scalar register, so a lane's result equals the one-sub-problem result bit for bit
// wherever the compiler contracts neither or both into fused multiply-adds (always in the
// portable SSE2 build, which has none).
//
// The recursions (docs/qp.md): per stage, with the next stage's P,
//   R̄ + BᵀPB = LLᵀ, Ls = L⁻¹(S + BᵀPA), K = −L⁻ᵀLs, A + BK,
//   P ← Q̄ + Aᵀ(PA) − LsᵀLs (lower triangle, mirrored);
// and for the Newton step
//   w = P·rdyn + p', kff = −(LLᵀ)⁻¹(gu + Bᵀw), p = gx + Kᵀgu + (A + BK)ᵀw (backward),
//   du = kff + K dx, dx' = rdyn + B kff + (A + BK) dx, dpi = p' + P dx' (forward).
// All matrices column-major; L keeps 1/L(i,i) on its diagonal (as ipm_kernels.hpp's cholesky).
#include <Eigen/Core>

#include <cmath>
#include <type_traits>

namespace slung::qp::detail {

#if defined(EIGEN_VECTORIZE_SSE2) || (defined(EIGEN_VECTORIZE_NEON) && EIGEN_ARCH_ARM64)
#define SLUNG_QP_LANE_PACKET 1
#endif

/// Two doubles in the lanes of one SIMD register (Eigen's Packet2d: SSE2, AArch64 NEON), or
/// two plain doubles where the build has no such packet.
struct Lane2 {
#ifdef SLUNG_QP_LANE_PACKET
  Eigen::internal::Packet2d v;
  Lane2() = default;
  explicit Lane2(Eigen::internal::Packet2d p) : v(p) {}
  explicit Lane2(double s) : v(Eigen::internal::pset1<Eigen::internal::Packet2d>(s)) {}
  Lane2(double a, double b) {
    alignas(16) const double t[2] = {a, b};
    v = Eigen::internal::pload<Eigen::internal::Packet2d>(t);
  }
  double lane(int i) const {
    alignas(16) double t[2];
    Eigen::internal::pstore(t, v);
    return t[i];
  }
#else
  double v[2];
  Lane2() = default;
  explicit Lane2(double s) : v{s, s} {}
  Lane2(double a, double b) : v{a, b} {}
  double lane(int i) const { return v[i]; }
#endif
};

#ifdef SLUNG_QP_LANE_PACKET
inline Lane2 operator+(Lane2 a, Lane2 b) { return Lane2(Eigen::internal::padd(a.v, b.v)); }
inline Lane2 operator-(Lane2 a, Lane2 b) { return Lane2(Eigen::internal::psub(a.v, b.v)); }
inline Lane2 operator*(Lane2 a, Lane2 b) { return Lane2(Eigen::internal::pmul(a.v, b.v)); }
inline Lane2 operator/(Lane2 a, Lane2 b) { return Lane2(Eigen::internal::pdiv(a.v, b.v)); }
inline Lane2 operator-(Lane2 a) { return Lane2(Eigen::internal::pnegate(a.v)); }
inline Lane2 laneSqrt(Lane2 a) { return Lane2(Eigen::internal::psqrt(a.v)); }
/// Lanes where 0 < d (false for NaN), kept in ok (all bits set: true).
inline void keepPositive(Lane2& ok, Lane2 d) {
  namespace ei = Eigen::internal;
  ok.v = ei::pand(ok.v, ei::pcmp_lt(ei::pset1<ei::Packet2d>(0.0), d.v));
}
inline bool laneTrue(const Lane2& mask, int i) { return !(mask.lane(i) == 0.0); }
inline Lane2 allLanesTrue() {
  namespace ei = Eigen::internal;
  const ei::Packet2d z = ei::pset1<ei::Packet2d>(0.0);
  return Lane2(ei::pcmp_eq(z, z));
}
#else
inline Lane2 operator+(Lane2 a, Lane2 b) { return {a.v[0] + b.v[0], a.v[1] + b.v[1]}; }
inline Lane2 operator-(Lane2 a, Lane2 b) { return {a.v[0] - b.v[0], a.v[1] - b.v[1]}; }
inline Lane2 operator*(Lane2 a, Lane2 b) { return {a.v[0] * b.v[0], a.v[1] * b.v[1]}; }
inline Lane2 operator/(Lane2 a, Lane2 b) { return {a.v[0] / b.v[0], a.v[1] / b.v[1]}; }
inline Lane2 operator-(Lane2 a) { return {-a.v[0], -a.v[1]}; }
inline Lane2 laneSqrt(Lane2 a) { return {std::sqrt(a.v[0]), std::sqrt(a.v[1])}; }
inline void keepPositive(Lane2& ok, Lane2 d) {
  for (int i = 0; i < 2; ++i) ok.v[i] = ok.v[i] != 0.0 && d.v[i] > 0.0 ? 1.0 : 0.0;
}
inline bool laneTrue(const Lane2& mask, int i) { return mask.v[i] != 0.0; }
inline Lane2 allLanesTrue() { return {1.0, 1.0}; }
#endif
inline Lane2& operator+=(Lane2& a, Lane2 b) { return a = a + b; }
inline Lane2& operator-=(Lane2& a, Lane2 b) { return a = a - b; }

/// T (double or Lane2) from p[0] (and p[1]).
template <class T>
T loadLanes(const double* p);

#ifdef SLUNG_QP_LANE_PACKET
template <>
inline Lane2 loadLanes<Lane2>(const double* p) {
  return Lane2(Eigen::internal::ploadu<Eigen::internal::Packet2d>(p));
}
inline void storeLanes(double* p, Lane2 a) { Eigen::internal::pstoreu(p, a.v); }
/// a where c ≥ d, else b, lane by lane (b where either is NaN).
inline Lane2 selectGe(Lane2 c, Lane2 d, Lane2 a, Lane2 b) {
  namespace ei = Eigen::internal;
  const ei::Packet2d m = ei::pcmp_le(d.v, c.v);
  return Lane2(ei::por(ei::pand(m, a.v), ei::pandnot(b.v, m)));
}
#else
template <>
inline Lane2 loadLanes<Lane2>(const double* p) {
  return {p[0], p[1]};
}
inline void storeLanes(double* p, Lane2 a) {
  p[0] = a.v[0];
  p[1] = a.v[1];
}
inline Lane2 selectGe(Lane2 c, Lane2 d, Lane2 a, Lane2 b) {
  return {c.v[0] >= d.v[0] ? a.v[0] : b.v[0], c.v[1] >= d.v[1] ? a.v[1] : b.v[1]};
}
#endif

// The scalar counterparts: the same names for T = double.
template <>
inline double loadLanes<double>(const double* p) {
  return *p;
}
inline void storeLanes(double* p, double a) { *p = a; }
inline double selectGe(double c, double d, double a, double b) { return c >= d ? a : b; }

/// T from *p[0] (and *p[1]).
template <class T>
inline T gatherLanes(double* const* p) {
  if constexpr (std::is_same_v<T, double>) return *p[0];
  else return Lane2(*p[0], *p[1]);
}

/// f(T{}, i) for i = 0 … n−1: two consecutive elements at a time with T = Lane2 (i, i + 1 in
/// its lanes), the last one of an odd n with T = double. For loops over independent elements
/// (the bound rows), f loads and stores through loadLanes<T> / storeLanes at i; each element runs
/// the same operations whichever it takes.
template <class F>
EIGEN_ALWAYS_INLINE void forLanePairs(int n, const F& f) {
  int i = 0;
  for (; i + 2 <= n; i += 2) f(Lane2{}, i);
  if (i < n) f(0.0, i);
}
inline double laneSqrt(double a) { return std::sqrt(a); }
/// ok = 0 < d (false for NaN). The one-lane factorisation stops at its first failure; two lanes
/// go on (each lane's failure is its own) and are told apart at the end.
inline void keepPositive(bool& ok, double d) { ok = d > 0.0; }

/// What the factorisation reports: one flag (double) or one mask lane per sub-problem (Lane2).
template <class T> struct LaneMask { using type = bool; };
template <> struct LaneMask<Lane2> { using type = Lane2; };

/// One stage's factorisation (the recursions above): Pn = P_{k+1}; writes L, K, Acl and, unless
/// P is nullptr (stage 0), P_k. ok: the input Hessian's Cholesky factor exists (per lane).
template <class T, int NX, int NU>
inline void factorStage(const T* A, const T* B, const T* Q, const T* S, const T* R,
                        const T* dQ, const T* dR, const T* Pn, T* L, T* K, T* Acl, T* P,
                        typename LaneMask<T>::type& ok) {
  const T one(1.0);
  T PB[NX * NU];  // P·B
  for (int j = 0; j < NU; ++j)
    for (int i = 0; i < NX; ++i) {
      T v = Pn[i] * B[j * NX];
      for (int r = 1; r < NX; ++r) v += Pn[i + r * NX] * B[r + j * NX];
      PB[i + j * NX] = v;
    }
  // R̄ + BᵀPB and its Cholesky factor (lower triangle).
  T Rb[NU * NU];
  for (int j = 0; j < NU; ++j)
    for (int i = j; i < NU; ++i) {
      T v = R[i + j * NU];
      if (i == j) v += dR[i];
      for (int r = 0; r < NX; ++r) v += B[r + i * NX] * PB[r + j * NX];
      Rb[i + j * NU] = v;
    }
  for (int j = 0; j < NU; ++j) {
    T d = Rb[j + j * NU];
    for (int p = 0; p < j; ++p) d -= L[j + p * NU] * L[j + p * NU];
    keepPositive(ok, d);
    if constexpr (std::is_same_v<T, double>) {
      if (!ok) return;
    }
    const T inv = one / laneSqrt(d);
    L[j + j * NU] = inv;
    for (int i = j + 1; i < NU; ++i) {
      T v = Rb[i + j * NU];
      for (int p = 0; p < j; ++p) v -= L[i + p * NU] * L[j + p * NU];
      L[i + j * NU] = v * inv;
    }
  }
  // PA = P·A; Ls = L⁻¹(S + (PB)ᵀA) (NU×NX).
  T PA[NX * NX];
  for (int j = 0; j < NX; ++j)
    for (int i = 0; i < NX; ++i) {
      T v = Pn[i] * A[j * NX];
      for (int r = 1; r < NX; ++r) v += Pn[i + r * NX] * A[r + j * NX];
      PA[i + j * NX] = v;
    }
  T Ls[NU * NX];
  for (int j = 0; j < NX; ++j) {
    for (int i = 0; i < NU; ++i) {
      T v = S[i + j * NU];
      for (int r = 0; r < NX; ++r) v += PB[r + i * NX] * A[r + j * NX];
      for (int p = 0; p < i; ++p) v -= L[i + p * NU] * Ls[p + j * NU];
      Ls[i + j * NU] = v * L[i + i * NU];
    }
    // K = −L⁻ᵀLs, column by column.
    for (int i = NU - 1; i >= 0; --i) {
      T v = -Ls[i + j * NU];
      for (int p = i + 1; p < NU; ++p) v -= L[p + i * NU] * K[p + j * NU];
      K[i + j * NU] = v * L[i + i * NU];
    }
  }
  // A + BK.
  for (int j = 0; j < NX; ++j)
    for (int i = 0; i < NX; ++i) {
      T v = A[i + j * NX];
      for (int r = 0; r < NU; ++r) v += B[i + r * NX] * K[r + j * NU];
      Acl[i + j * NX] = v;
    }
  if (P == nullptr) return;
  // P = Q̄ + Aᵀ(PA) − LsᵀLs on the lower triangle, mirrored.
  for (int j = 0; j < NX; ++j) {
    for (int i = j; i < NX; ++i) {
      T v = Q[i + j * NX];
      for (int r = 0; r < NX; ++r) v += A[r + i * NX] * PA[r + j * NX];
      for (int r = 0; r < NU; ++r) v -= Ls[r + i * NU] * Ls[r + j * NU];
      P[i + j * NX] = v;
      P[j + i * NX] = v;
    }
    P[j + j * NX] += dQ[j];
  }
}

/// The whole backward factorisation over stages N−1 … 0 of the data in d (CorePair's lane
/// buffers, or one core's own; see Core::riccatiFactor). d provides A(k), B(k), Q(k), S(k),
/// R(k), dQ(k), dR(k) and the outputs P(k), L(k), K(k), Acl(k) as pointers to T.
template <class T, int NX, int NU, class D>
inline typename LaneMask<T>::type riccatiFactorLanes(D& d, int N) {
  typename LaneMask<T>::type ok;
  if constexpr (std::is_same_v<T, double>) ok = true;
  else ok = allLanesTrue();
  {
    const T* Q = d.Q(N);
    const T* dQ = d.dQ(N);
    T* P = d.P(N);
    for (int j = 0; j < NX; ++j)
      for (int i = 0; i < NX; ++i) P[i + j * NX] = i == j ? Q[i + j * NX] + dQ[i] : Q[i + j * NX];
  }
  for (int k = N - 1; k >= 0; --k) {
    factorStage<T, NX, NU>(d.A(k), d.B(k), d.Q(k), d.S(k), d.R(k), d.dQ(k), d.dR(k), d.P(k + 1),
                           d.L(k), d.K(k), d.Acl(k), k > 0 ? d.P(k) : nullptr, ok);
    if constexpr (std::is_same_v<T, double>) {
      if (!ok) return false;
    }
  }
  return ok;
}

/// One stage's residuals before the bound rows' multipliers are subtracted: ru = r + R u + S x
/// + Bᵀπ and rdyn = A x + B u + b − x' (stage k < N: A … r, u, xn, pi, ru, rdyn non-null), and
/// rx = Q x + q − π_{k−1} (+ Sᵀu + Aᵀπ where k < N) (k > 0: pip non-null). The compile-time
/// sizes unroll every product.
template <class T, int NX, int NU>
inline void stageResidualsLanes(const T* A, const T* B, const T* Q, const T* S, const T* R,
                                const T* b, const T* q, const T* r, const T* x, const T* u,
                                const T* xn, const T* pi, const T* pip, T* ru, T* rdyn, T* rx) {
  if (A != nullptr) {
    for (int i = 0; i < NU; ++i) {
      T v = r[i];
      for (int j = 0; j < NU; ++j) v += R[i + j * NU] * u[j];
      for (int j = 0; j < NX; ++j) v += S[i + j * NU] * x[j];
      T w = B[i * NX] * pi[0];
      for (int j = 1; j < NX; ++j) w += B[j + i * NX] * pi[j];
      ru[i] = v + w;
    }
    T v[NX];
    for (int i = 0; i < NX; ++i) v[i] = A[i] * x[0];
    for (int j = 1; j < NX; ++j)
      for (int i = 0; i < NX; ++i) v[i] += A[i + j * NX] * x[j];
    for (int j = 0; j < NU; ++j)
      for (int i = 0; i < NX; ++i) v[i] += B[i + j * NX] * u[j];
    for (int i = 0; i < NX; ++i) rdyn[i] = v[i] + (b[i] - xn[i]);
  }
  if (pip != nullptr) {
    T v[NX];
    for (int i = 0; i < NX; ++i) v[i] = Q[i] * x[0];
    for (int j = 1; j < NX; ++j)
      for (int i = 0; i < NX; ++i) v[i] += Q[i + j * NX] * x[j];
    if (A != nullptr) {
      for (int i = 0; i < NX; ++i) {
        T w = A[i * NX] * pi[0];
        for (int j = 1; j < NX; ++j) w += A[j + i * NX] * pi[j];
        for (int j = 0; j < NU; ++j) w += S[j + i * NU] * u[j];
        v[i] += w;
      }
    }
    for (int i = 0; i < NX; ++i) rx[i] = v[i] + (q[i] - pip[i]);
  }
}

/// The Newton step's recursions on a factorisation by riccatiFactorLanes: d additionally
/// provides gx(k), gu(k), rdyn(k) and the outputs p(k), kff(k), du(k), dx(k), dpi(k).
template <class T, int NX, int NU, class D>
inline void riccatiSolveLanes(D& d, int N) {
  {
    const T* gx = d.gx(N);
    T* p = d.p(N);
    for (int i = 0; i < NX; ++i) p[i] = gx[i];
  }
  for (int k = N - 1; k >= 0; --k) {
    const T* P = d.P(k + 1);
    const T* rdyn = d.rdyn(k);
    const T* pn = d.p(k + 1);
    const T* B = d.B(k);
    const T* L = d.L(k);
    const T* gu = d.gu(k);
    T w[NX];
    for (int i = 0; i < NX; ++i) {
      T v = P[i] * rdyn[0];
      for (int r = 1; r < NX; ++r) v += P[i + r * NX] * rdyn[r];
      w[i] = v + pn[i];
    }
    T* kff = d.kff(k);
    // kff = −L⁻ᵀL⁻¹(gu + Bᵀw).
    for (int i = 0; i < NU; ++i) {
      T v = gu[i];
      for (int r = 0; r < NX; ++r) v += B[r + i * NX] * w[r];
      v = -v;
      for (int q = 0; q < i; ++q) v -= L[i + q * NU] * kff[q];
      kff[i] = v * L[i + i * NU];
    }
    for (int i = NU - 1; i >= 0; --i) {
      T v = kff[i];
      for (int q = i + 1; q < NU; ++q) v -= L[q + i * NU] * kff[q];
      kff[i] = v * L[i + i * NU];
    }
    if (k > 0) {
      const T* K = d.K(k);
      const T* Acl = d.Acl(k);
      const T* gx = d.gx(k);
      T* p = d.p(k);
      for (int i = 0; i < NX; ++i) {
        T v = gx[i];
        for (int r = 0; r < NU; ++r) v += K[r + i * NU] * gu[r];
        for (int r = 0; r < NX; ++r) v += Acl[r + i * NX] * w[r];
        p[i] = v;
      }
    }
  }
  T* dx0 = d.dx(0);
  for (int i = 0; i < NX; ++i) dx0[i] = T(0.0);
  for (int k = 0; k < N; ++k) {
    const T* K = d.K(k);
    const T* kff = d.kff(k);
    const T* dx = d.dx(k);
    const T* B = d.B(k);
    const T* Acl = d.Acl(k);
    const T* rdyn = d.rdyn(k);
    const T* P = d.P(k + 1);
    const T* pn = d.p(k + 1);
    T* du = d.du(k);
    T* dxn = d.dx(k + 1);
    T* dpi = d.dpi(k);
    for (int i = 0; i < NU; ++i) {
      T v = kff[i];
      for (int r = 0; r < NX; ++r) v += K[i + r * NU] * dx[r];
      du[i] = v;
    }
    for (int i = 0; i < NX; ++i) {
      T v = rdyn[i];
      for (int r = 0; r < NU; ++r) v += B[i + r * NX] * kff[r];
      for (int r = 0; r < NX; ++r) v += Acl[i + r * NX] * dx[r];
      dxn[i] = v;
    }
    for (int i = 0; i < NX; ++i) {
      T v = pn[i];
      for (int r = 0; r < NX; ++r) v += P[i + r * NX] * dxn[r];
      dpi[i] = v;
    }
  }
}

}  // namespace slung::qp::detail
