#pragma once
// Forward-mode dual number with a fixed number of directional derivatives: exact Jacobians of
// templated model code without heap allocation (private to slung_model).
#include <Eigen/Core>

#include <cmath>

namespace slung::model::detail {

template <int N>
struct Dual {
  using Grad = Eigen::Matrix<double, N, 1>;
  double v = 0.0;
  Grad d = Grad::Zero();

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants promote implicitly, like double
  Dual(double value, const Grad& grad) : v(value), d(grad) {}
  /// The i-th independent variable with value `value`.
  static Dual variable(double value, int i) {
    Dual x(value);
    x.d(i) = 1.0;
    return x;
  }
  Dual& operator+=(const Dual& b) { v += b.v; d += b.d; return *this; }
  Dual& operator-=(const Dual& b) { v -= b.v; d -= b.d; return *this; }
};

template <int N> Dual<N> operator-(const Dual<N>& a) { return {-a.v, -a.d}; }
template <int N> Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) { return {a.v + b.v, a.d + b.d}; }
template <int N> Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) { return {a.v - b.v, a.d - b.d}; }
template <int N> Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  return {a.v * b.v, a.d * b.v + b.d * a.v};
}
template <int N> Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  const double inv = 1.0 / b.v;
  return {a.v * inv, (a.d - b.d * (a.v * inv)) * inv};
}
template <int N> Dual<N> operator+(const Dual<N>& a, double b) { return {a.v + b, a.d}; }
template <int N> Dual<N> operator+(double a, const Dual<N>& b) { return {a + b.v, b.d}; }
template <int N> Dual<N> operator-(const Dual<N>& a, double b) { return {a.v - b, a.d}; }
template <int N> Dual<N> operator-(double a, const Dual<N>& b) { return {a - b.v, -b.d}; }
template <int N> Dual<N> operator*(const Dual<N>& a, double b) { return {a.v * b, a.d * b}; }
template <int N> Dual<N> operator*(double a, const Dual<N>& b) { return {a * b.v, b.d * a}; }
template <int N> Dual<N> operator/(const Dual<N>& a, double b) { return {a.v / b, a.d / b}; }
template <int N> Dual<N> operator/(double a, const Dual<N>& b) {
  const double inv = 1.0 / b.v;
  return {a * inv, b.d * (-a * inv * inv)};
}
template <int N> Dual<N> sin(const Dual<N>& a) { return {std::sin(a.v), a.d * std::cos(a.v)}; }
template <int N> Dual<N> cos(const Dual<N>& a) { return {std::cos(a.v), a.d * -std::sin(a.v)}; }

inline double value(double a) { return a; }
template <int N> double value(const Dual<N>& a) { return a.v; }

}  // namespace slung::model::detail
