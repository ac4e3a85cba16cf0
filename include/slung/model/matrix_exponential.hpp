#pragma once
// Matrix exponential of a fixed-size matrix by scaling and squaring with a diagonal Padé
// approximant of degree 3, 5, 7, 9 or 13 chosen from the 1-norm (N. J. Higham, "The scaling and
// squaring method for the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005,
// Algorithm 2.3). Written here because Eigen's unsupported MatrixFunctions allocates.
//
// The object owns its workspace: compute() allocates nothing and is noexcept. Usable for any
// fixed N (ZOH discretisation, Van Loan's method for process noise, ...).
#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace slung::model {

template <int N>
class MatrixExponential {
 public:
  using Mat = Eigen::Matrix<double, N, N>;

  /// out = exp(a). Returns false (out filled with NaN) when `a` is not finite.
  bool compute(const Mat& a, Mat& out) noexcept {
    const double norm = a.cwiseAbs().colwise().sum().maxCoeff();
    if (!std::isfinite(norm)) {
      out.setConstant(std::numeric_limits<double>::quiet_NaN());
      return false;
    }
    // θ_m: largest 1-norm for which Padé degree m is accurate to double precision (Higham, Table 2.3).
    constexpr double theta3 = 1.495585217958292e-2, theta5 = 2.539398330063230e-1,
                     theta7 = 9.504178996162932e-1, theta9 = 2.097847961257068e0,
                     theta13 = 5.371920351148152e0;
    int squarings = 0;
    if (norm <= theta3) {
      pade3(a);
    } else if (norm <= theta5) {
      pade5(a);
    } else if (norm <= theta7) {
      pade7(a);
    } else if (norm <= theta9) {
      pade9(a);
    } else {
      squarings = std::max(0, static_cast<int>(std::ceil(std::log2(norm / theta13))));
      a_ = a * std::ldexp(1.0, -squarings);
      pade13(a_);
    }
    // r_m = (V − U)⁻¹ (V + U)
    p_ = v_ + u_;
    q_ = v_ - u_;
    lu_.compute(q_);
    out = lu_.solve(p_);
    for (int i = 0; i < squarings; ++i) {
      t_.noalias() = out * out;
      out = t_;
    }
    return out.allFinite();
  }

 private:
  void powers(const Mat& a) {
    a2_.noalias() = a * a;
    a4_.noalias() = a2_ * a2_;
    a6_.noalias() = a4_ * a2_;
  }
  void pade3(const Mat& a) {
    constexpr double b[] = {120.0, 60.0, 12.0, 1.0};
    a2_.noalias() = a * a;
    t_ = b[3] * a2_;
    t_.diagonal().array() += b[1];
    u_.noalias() = a * t_;
    v_ = b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void pade5(const Mat& a) {
    constexpr double b[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
    a2_.noalias() = a * a;
    a4_.noalias() = a2_ * a2_;
    t_ = b[5] * a4_ + b[3] * a2_;
    t_.diagonal().array() += b[1];
    u_.noalias() = a * t_;
    v_ = b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void pade7(const Mat& a) {
    constexpr double b[] = {17297280.0, 8648640.0, 1995840.0, 277200.0,
                            25200.0,    1512.0,    56.0,      1.0};
    powers(a);
    t_ = b[7] * a6_ + b[5] * a4_ + b[3] * a2_;
    t_.diagonal().array() += b[1];
    u_.noalias() = a * t_;
    v_ = b[6] * a6_ + b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void pade9(const Mat& a) {
    constexpr double b[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                            2162160.0,     110880.0,     3960.0,       90.0,        1.0};
    powers(a);
    a8_.noalias() = a4_ * a4_;
    t_ = b[9] * a8_ + b[7] * a6_ + b[5] * a4_ + b[3] * a2_;
    t_.diagonal().array() += b[1];
    u_.noalias() = a * t_;
    v_ = b[8] * a8_ + b[6] * a6_ + b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void pade13(const Mat& a) {
    constexpr double b[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                            1187353796428800.0,  129060195264000.0,   10559470521600.0,
                            670442572800.0,      33522128640.0,       1323241920.0,
                            40840800.0,          960960.0,            16380.0,
                            182.0,               1.0};
    powers(a);
    t_ = b[13] * a6_ + b[11] * a4_ + b[9] * a2_;
    a8_.noalias() = a6_ * t_;  // reused as scratch
    a8_ += b[7] * a6_ + b[5] * a4_ + b[3] * a2_;
    a8_.diagonal().array() += b[1];
    u_.noalias() = a * a8_;
    t_ = b[12] * a6_ + b[10] * a4_ + b[8] * a2_;
    v_.noalias() = a6_ * t_;
    v_ += b[6] * a6_ + b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }

  Mat a_, a2_, a4_, a6_, a8_, t_, u_, v_, p_, q_;
  Eigen::PartialPivLU<Mat> lu_{Mat::Identity()};
};

/// exp([F G; 0 0]) = [Φ Γ; 0 I] for F (NX×NX) and G (NX×NG) without forming the augmented
/// matrix: the same algorithm as MatrixExponential on the augmented matrix (same 1-norm, degree
/// and scaling), evaluated on its blocks. Powers are [F^k, F^(k−1)·G; 0, 0], the Padé
/// denominator is block upper triangular, and squaring maps (Φ, Γ) to (Φ², Φ·Γ + Γ), so the
/// cost is that of NX×NX products instead of (NX+NG)×(NX+NG). Used for ZOH with G = [B c].
/// Owns its workspace: compute() allocates nothing and is noexcept.
template <int NX, int NG>
class AugmentedExponential {
 public:
  using MatF = Eigen::Matrix<double, NX, NX>;
  using MatG = Eigen::Matrix<double, NX, NG>;

  /// Φ, Γ of exp([F G; 0 0]). Returns false (outputs NaN) when F or G is not finite.
  bool compute(const MatF& f, const MatG& g, MatF& phi, MatG& gamma) noexcept {
    const double norm = std::max(f.cwiseAbs().colwise().sum().maxCoeff(),
                                 g.cwiseAbs().colwise().sum().maxCoeff());
    if (!std::isfinite(norm)) {
      phi.setConstant(std::numeric_limits<double>::quiet_NaN());
      gamma.setConstant(std::numeric_limits<double>::quiet_NaN());
      return false;
    }
    constexpr double theta3 = 1.495585217958292e-2, theta5 = 2.539398330063230e-1,
                     theta7 = 9.504178996162932e-1, theta9 = 2.097847961257068e0,
                     theta13 = 5.371920351148152e0;
    int squarings = 0;
    f_ = f;
    g_ = g;
    if (norm > theta13) {
      squarings = std::max(0, static_cast<int>(std::ceil(std::log2(norm / theta13))));
      const double k = std::ldexp(1.0, -squarings);
      f_ *= k;
      g_ *= k;
    }
    if (norm <= theta3) {
      constexpr double b[] = {120.0, 60.0, 12.0, 1.0};
      pade(b, 3);
    } else if (norm <= theta5) {
      constexpr double b[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
      pade(b, 5);
    } else if (norm <= theta7) {
      constexpr double b[] = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0};
      pade(b, 7);
    } else if (norm <= theta9) {
      constexpr double b[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                              2162160.0,     110880.0,     3960.0,       90.0,        1.0};
      pade(b, 9);
    } else {
      pade13();
    }
    // (V − U)⁻¹(V + U) with V − U = [P, Q; 0, b₀·I], V + U = [P', Q'; 0, b₀·I]:
    // Φ = P⁻¹P', Γ = P⁻¹(Q' − Q) = P⁻¹·2·U_G.
    px_ = vx_ - ux_;
    lu_.compute(px_);
    qx_ = vx_ + ux_;
    phi = lu_.solve(qx_);
    uy_ *= 2.0;
    gamma = lu_.solve(uy_);
    for (int i = 0; i < squarings; ++i) {
      ty_.noalias() = phi * gamma;
      gamma += ty_;
      tx_.noalias() = phi * phi;
      phi = tx_;
    }
    return phi.allFinite() && gamma.allFinite();
  }

 private:
  // Powers M^k = [x_k, y_k; 0, 0] of M = [F G; 0 0] for k = 2, 4, 6 (and 8 for m = 9).
  void powers(int m) {
    x2_.noalias() = f_ * f_;
    y2_.noalias() = f_ * g_;
    x4_.noalias() = x2_ * x2_;
    y4_.noalias() = x2_ * y2_;
    if (m >= 7) {
      x6_.noalias() = x4_ * x2_;
      y6_.noalias() = x4_ * y2_;
    }
    if (m == 9) {
      x8_.noalias() = x4_ * x4_;
      y8_.noalias() = x4_ * y4_;
    }
  }
  // U = M·T with T = Σ_{odd k} b_k M^(k−1) (identity part b₁); V = Σ_{even k} b_k M^k.
  void finishU(double b1) {
    tx_.diagonal().array() += b1;
    ux_.noalias() = f_ * tx_;
    uy_.noalias() = f_ * ty_;
    uy_ += b1 * g_;  // M·(b₁·I) contributes b₁·G to the top-right block
  }
  void pade(const double* b, int m) {
    if (m == 3) {
      x2_.noalias() = f_ * f_;
      y2_.noalias() = f_ * g_;
      tx_ = b[3] * x2_;
      ty_ = b[3] * y2_;
      finishU(b[1]);
      vx_ = b[2] * x2_;
      vy_ = b[2] * y2_;
    } else {
      powers(m);
      tx_ = b[5] * x4_ + b[3] * x2_;
      ty_ = b[5] * y4_ + b[3] * y2_;
      vx_ = b[4] * x4_ + b[2] * x2_;
      vy_ = b[4] * y4_ + b[2] * y2_;
      if (m >= 7) {
        tx_ += b[7] * x6_;
        ty_ += b[7] * y6_;
        vx_ += b[6] * x6_;
        vy_ += b[6] * y6_;
      }
      if (m == 9) {
        tx_ += b[9] * x8_;
        ty_ += b[9] * y8_;
        vx_ += b[8] * x8_;
        vy_ += b[8] * y8_;
      }
      finishU(b[1]);
    }
    vx_.diagonal().array() += b[0];
  }
  void pade13() {
    constexpr double b[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                            1187353796428800.0,  129060195264000.0,   10559470521600.0,
                            670442572800.0,      33522128640.0,       1323241920.0,
                            40840800.0,          960960.0,            16380.0,
                            182.0,               1.0};
    powers(7);
    // T = M6·(b13·M6 + b11·M4 + b9·M2) + b7·M6 + b5·M4 + b3·M2 + b1·I; M6·W = [x6·Wx, x6·Wy].
    wx_ = b[13] * x6_ + b[11] * x4_ + b[9] * x2_;
    wy_ = b[13] * y6_ + b[11] * y4_ + b[9] * y2_;
    tx_.noalias() = x6_ * wx_;
    ty_.noalias() = x6_ * wy_;
    tx_ += b[7] * x6_ + b[5] * x4_ + b[3] * x2_;
    ty_ += b[7] * y6_ + b[5] * y4_ + b[3] * y2_;
    finishU(b[1]);
    wx_ = b[12] * x6_ + b[10] * x4_ + b[8] * x2_;
    wy_ = b[12] * y6_ + b[10] * y4_ + b[8] * y2_;
    vx_.noalias() = x6_ * wx_;
    vy_.noalias() = x6_ * wy_;
    vx_ += b[6] * x6_ + b[4] * x4_ + b[2] * x2_;
    vy_ += b[6] * y6_ + b[4] * y4_ + b[2] * y2_;
    vx_.diagonal().array() += b[0];
  }

  MatF f_, x2_, x4_, x6_, x8_, tx_, wx_, ux_, vx_, px_, qx_;
  MatG g_, y2_, y4_, y6_, y8_, ty_, wy_, uy_, vy_;
  Eigen::PartialPivLU<MatF> lu_{MatF::Identity()};
};

}  // namespace slung::model
