#pragma once
// Discrete-time affine models x⁺ = A_d·x + B_d·u + c_d of a ContinuousLinear model for a step T,
// with u held constant over the step.
//
//  - Euler (thesis 2.35, its on-line method): A_d = I + T·A, B_d = T·B, c_d = T·c.
//  - Exact zero-order hold: exp(T·[A B c; 0 0 0; 0 0 0]) = [A_d B_d c_d; 0 I 0; 0 0 1]
//    (matrix_exponential.hpp: Padé scaling and squaring evaluated on the blocks).
// Measured on the 1 m cable at T = 50 ms against RK4 of the nonlinear model (docs/model.md):
// ZOH is the more accurate and the default. Euler makes the undamped swing grow (|1 + iωT| > 1).
#include "slung/model/linearization.hpp"
#include "slung/model/matrix_exponential.hpp"
#include "slung/model/state.hpp"

#include <Eigen/Core>

#include <cmath>
#include <string_view>

namespace slung::model {

enum class Discretization {
  Euler,          ///< forward Euler, first order in T
  ZeroOrderHold,  ///< exact for piecewise-constant u
};
/// The better of the two on the measured prediction errors (docs/model.md).
inline constexpr Discretization kDefaultDiscretization = Discretization::ZeroOrderHold;

/// "euler" / "zoh".
std::string_view toString(Discretization d) noexcept;

/// x⁺ = A·x + B·u + c over a step dt [s].
template <int NX, int NU>
struct DiscreteLinear {
  Eigen::Matrix<double, NX, NX> A = Eigen::Matrix<double, NX, NX>::Identity();
  Eigen::Matrix<double, NX, NU> B = Eigen::Matrix<double, NX, NU>::Zero();
  Eigen::Matrix<double, NX, 1> c = Eigen::Matrix<double, NX, 1>::Zero();
  double dt = 0.0;  ///< [s]
};
using DiscreteModel = DiscreteLinear<ix::N, iu::N>;
using DiscreteModelYaw = DiscreteLinear<ix::N_YAW, iu::N_YAW>;

/// Discretises one continuous model for any step. Holds [B c] and the matrix exponential's
/// workspace, so discretize() for a new T every tick allocates nothing.
template <int NX, int NU>
class Discretizer {
 public:
  Discretizer() = default;
  explicit Discretizer(const ContinuousLinear<NX, NU>& model,
                       Discretization method = kDefaultDiscretization) noexcept
      : method_(method) {
    setModel(model);
  }

  /// Replaces the continuous model (e.g. after a re-linearisation); allocation-free.
  void setModel(const ContinuousLinear<NX, NU>& model) noexcept {
    model_ = model;
    g_.template leftCols<NU>() = model.B;
    g_.col(NU) = model.c;
  }
  void setMethod(Discretization method) noexcept { method_ = method; }
  Discretization method() const noexcept { return method_; }
  const ContinuousLinear<NX, NU>& model() const noexcept { return model_; }

  /// Fills `out` for step dt [s]. Returns false (out unchanged) unless dt is finite and > 0
  /// and the model is finite.
  bool discretize(double dt, DiscreteLinear<NX, NU>& out) noexcept {
    if (!(std::isfinite(dt) && dt > 0.0)) return false;
    if (method_ == Discretization::Euler) {
      out.A = model_.A * dt;
      out.A.diagonal().array() += 1.0;
      out.B = model_.B * dt;
      out.c = model_.c * dt;
    } else {
      fs_ = model_.A * dt;
      gs_ = g_ * dt;
      if (!expm_.compute(fs_, gs_, phi_, gamma_)) return false;
      out.A = phi_;
      out.B = gamma_.template leftCols<NU>();
      out.c = gamma_.col(NU);
    }
    out.dt = dt;
    return true;
  }

 private:
  using MatF = Eigen::Matrix<double, NX, NX>;
  using MatG = Eigen::Matrix<double, NX, NU + 1>;
  Discretization method_ = kDefaultDiscretization;
  ContinuousLinear<NX, NU> model_;
  MatG g_ = MatG::Zero();  // [B c]
  MatF fs_, phi_;
  MatG gs_, gamma_;
  AugmentedExponential<NX, NU + 1> expm_;
};

using ModelDiscretizer = Discretizer<ix::N, iu::N>;
using ModelDiscretizerYaw = Discretizer<ix::N_YAW, iu::N_YAW>;

/// One-shot conveniences (allocation-free: fixed-size values).
template <int NX, int NU>
DiscreteLinear<NX, NU> discretize(const ContinuousLinear<NX, NU>& model, double dt,
                                  Discretization method = kDefaultDiscretization) noexcept {
  Discretizer<NX, NU> d(model, method);
  DiscreteLinear<NX, NU> out;
  d.discretize(dt, out);
  return out;
}

}  // namespace slung::model
