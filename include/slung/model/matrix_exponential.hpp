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

}  // namespace slung::model
