#pragma once
// Discrete algebraic Riccati equation P = Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA and the LQR gain,
// for the MPC's terminal cost (the infinite-horizon cost-to-go) and its hover fallback.
// Structure-preserving doubling algorithm (Chu, Fan, Lin & Wang 2004): quadratic convergence,
// fixed-size matrices, so it allocates nothing and may run inside a control tick when the
// weights change. Needs (A, B) stabilisable and (Q, A) detectable.
#include "slung/model/state.hpp"

#include <Eigen/Core>

namespace slung::control {

using MatrixXX = Eigen::Matrix<double, model::ix::N, model::ix::N>;
using MatrixXU = Eigen::Matrix<double, model::ix::N, model::iu::N>;
using MatrixUX = Eigen::Matrix<double, model::iu::N, model::ix::N>;
using MatrixUU = Eigen::Matrix<double, model::iu::N, model::iu::N>;

struct DareResult {
  MatrixXX P = MatrixXX::Zero();  ///< cost-to-go ½xᵀPx, symmetric
  MatrixUX K = MatrixUX::Zero();  ///< LQR feedback u = K·x, K = −(R + BᵀPB)⁻¹BᵀPA
  int iterations = 0;
  double residual = 0.0;  ///< max-norm of the Riccati equation's residual at P
  bool ok = false;        ///< converged to a finite P
};

/// Solves the DARE for (A, B, Q, R), R positive definite. noexcept, allocation-free.
DareResult solveDare(const MatrixXX& A, const MatrixXU& B, const MatrixXX& Q, const MatrixUU& R,
                     int max_iterations = 60, double tol = 1e-10) noexcept;

}  // namespace slung::control
