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

/// Largest α ∈ (0, amax] with v + α·dv ≥ 0 on the first n elements (amax when no component
/// tightens). v + amax·dv < 0 (dv < 0) is the test, so only a component that tightens divides.
inline double boundaryStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv, int n,
                           double amax) {
  for (int i = 0; i < n; ++i)
    if (dv[i] < 0.0 && v[i] + amax * dv[i] < 0.0) amax = -v[i] / dv[i];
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
