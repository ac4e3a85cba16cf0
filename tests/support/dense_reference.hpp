#pragma once
// Dense reference solver for OCP-QPs: stacks every variable (u_k, x_k, soft slacks) into one
// vector and runs a plain primal-dual path-following method on the full dense KKT matrix
// (Eigen LU). Cubic in N·(nx + nu): for tests and small problems only — it exists to check the
// structure-exploiting OcpQpSolver against an implementation that shares none of its Riccati
// or row-elimination code. Allocates freely. Part of the tests' support library
// (slung_test_support), not of slung::qp.
#include "slung/qp/ocp_qp.hpp"

namespace slung::qp::test {

struct DenseReferenceResult {
  bool converged = false;
  int iterations = 0;
  double objective = 0.0;  ///< incl. OcpQp::constant
};

/// Solves qp until the stationarity, dynamics and bound residuals (max-norm) are ≤ tol and every
/// lam·t ≤ 1e-4·tol, and writes x, u, pi, slacks and multipliers into sol (resized to
/// qp.dims); sol.K0 is left zero.
DenseReferenceResult solveDenseReference(const OcpQp& qp, OcpQpSolution& sol,
                                         double tol = 1e-8, int max_iterations = 200);

/// Condensed unconstrained solution (thesis 4.4.2 and 4.4.4): eliminates the states,
/// u = −H⁻¹(F x0 + f) with H = B̂ᵀQ̄B̂ + R̄; returns the stacked inputs [N·nu]. Ignores bounds.
Eigen::VectorXd condensedUnconstrainedInputs(const OcpQp& qp);

}  // namespace slung::qp::test
