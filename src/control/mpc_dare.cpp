#include "slung/control/mpc_dare.hpp"

#include <Eigen/LU>

#include <cmath>

namespace slung::control {

DareResult solveDare(const MatrixXX& A, const MatrixXU& B, const MatrixXX& Q, const MatrixUU& R,
                     int max_iterations, double tol) noexcept {
  DareResult out;
  const Eigen::PartialPivLU<MatrixUU> Rlu(R);
  // Doubling iteration on (A_k, G_k, H_k); H_k → P. G = B R⁻¹ Bᵀ.
  MatrixXX Ak = A;
  MatrixXX Gk = B * Rlu.solve(B.transpose());
  MatrixXX Hk = Q;
  MatrixXX W, WiA, WiG;
  Eigen::PartialPivLU<MatrixXX> lu;
  for (int it = 0; it < max_iterations; ++it) {
    W.setIdentity();
    W.noalias() += Gk * Hk;
    lu.compute(W);
    WiA = lu.solve(Ak);
    WiG = lu.solve(Gk);
    const MatrixXX H1 = Hk + Ak.transpose() * Hk * WiA;
    const MatrixXX G1 = Gk + Ak * WiG * Ak.transpose();
    const MatrixXX A1 = Ak * WiA;
    const double change = (H1 - Hk).cwiseAbs().maxCoeff();
    const double scale = 1.0 + H1.cwiseAbs().maxCoeff();
    Hk = 0.5 * (H1 + H1.transpose());
    Gk = 0.5 * (G1 + G1.transpose());
    Ak = A1;
    out.iterations = it + 1;
    if (!Hk.allFinite()) return out;
    if (change <= tol * scale) break;
  }
  out.P = Hk;
  const MatrixUU S = R + B.transpose() * out.P * B;
  const MatrixUX BtPA = B.transpose() * out.P * A;
  out.K = -Eigen::PartialPivLU<MatrixUU>(S).solve(BtPA);
  const MatrixXX res = Q + A.transpose() * out.P * A + A.transpose() * out.P * B * out.K - out.P;
  out.residual = res.cwiseAbs().maxCoeff();
  out.ok = out.P.allFinite() && out.K.allFinite() &&
           out.residual <= 1e-6 * (1.0 + out.P.cwiseAbs().maxCoeff());
  return out;
}

}  // namespace slung::control
