#pragma once
// Linear-quadratic optimal control problem with box bounds (OCP-QP): dimensions, data, solution.
//
//   minimise   Σ_{k=0}^{N} ½[x_k; u_k]ᵀ[Q_k S_kᵀ; S_k R_k][x_k; u_k] + q_kᵀx_k + r_kᵀu_k
//            + Σ_k Σ_soft rows (½ Zl·sl² + zl·sl + ½ Zu·su² + zu·su)  + constant
//   subject to x_0 = x0 (given, not a variable),
//              x_{k+1} = A_k x_k + B_k u_k + b_k                      k = 0..N-1
//              lower ≤ u_k[i] ≤ upper,  lower ≤ x_k[i] ≤ upper          hard box rows
//              lower − sl ≤ v_k[i] ≤ upper + su,  sl, su ≥ 0           soft box rows (v = u or x)
// Stage N carries the terminal cost (Q_N, q_N) and has no input (nu is 0 there: R_N, S_N, r_N
// are empty). Stage 0 cannot bound x (x_0 is fixed). A bound of ±∞ leaves that side open.
//
// Layout in the spirit of HPIPM (Frison & Diehl 2020): the dimensions fix every size; the data
// and the solution are plain structs sized from them; the solver (ocp_qp_solver.hpp) owns a
// workspace sized from the dimensions, so solving allocates nothing.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace slung::qp {

/// Sizes of an OCP-QP. nx and nu are the same at every stage; the bound counts are per stage.
struct OcpQpDims {
  int N = 0;   ///< horizon: states x_0..x_N, inputs u_0..u_{N-1}; ≥ 1
  int nx = 0;  ///< state dimension; ≥ 1
  int nu = 0;  ///< input dimension; ≥ 1
  std::vector<int> nbu;  ///< [N+1] hard-bounded input components per stage (nbu[N] = 0)
  std::vector<int> nbx;  ///< [N+1] hard-bounded state components per stage (nbx[0] = 0)
  std::vector<int> nsu;  ///< [N+1] soft-bounded input components per stage (nsu[N] = 0)
  std::vector<int> nsx;  ///< [N+1] soft-bounded state components per stage (nsx[0] = 0)

  /// The same counts at every stage where they apply: nbu, nsu on stages 0..N-1 and nbx, nsx
  /// on stages 1..N (the thesis's MPC: input limits at every step, state limits on x_1..x_N).
  static OcpQpDims uniform(int N, int nx, int nu, int nbu = 0, int nbx = 0, int nsu = 0,
                           int nsx = 0);

  int nuAt(int k) const { return k < N ? nu : 0; }  ///< input dimension at stage k
  /// Bound rows at stage k, in the solver's order: hard u, hard x, soft u, soft x.
  int nbAt(int k) const { return nbu[k] + nbx[k] + nsu[k] + nsx[k]; }
  int nsAt(int k) const { return nsu[k] + nsx[k]; }  ///< soft rows at stage k
};

/// Hard box rows lower[j] ≤ v[idx[j]] ≤ upper[j] on one stage vector v (u_k or x_k).
struct HardBox {
  Eigen::VectorXi idx;    ///< bounded components (0-based, strictly increasing not required)
  Eigen::VectorXd lower;  ///< may be −∞ (side open)
  Eigen::VectorXd upper;  ///< may be +∞ (side open)
};

/// Soft box rows lower[j] − sl[j] ≤ v[idx[j]] ≤ upper[j] + su[j], sl, su ≥ 0, with the slack cost
/// ½ Zl·sl² + zl·sl + ½ Zu·su² + zu·su. An exact penalty needs zl, zu larger than the bound's
/// multiplier; Zl, Zu > 0 keep the problem strictly convex in the slacks.
struct SoftBox {
  Eigen::VectorXi idx;
  Eigen::VectorXd lower, upper;  ///< may be ±∞ (side open)
  Eigen::VectorXd Zl, Zu;        ///< quadratic slack weights, ≥ 0
  Eigen::VectorXd zl, zu;        ///< linear slack weights, ≥ 0
};

/// Data of one stage k. Sizes follow the dimensions (nu is 0 at stage N).
struct OcpQpStage {
  Eigen::MatrixXd A;  ///< [nx×nx] dynamics to stage k+1 (k < N; empty at N)
  Eigen::MatrixXd B;  ///< [nx×nu]
  Eigen::VectorXd b;  ///< [nx] affine term
  Eigen::MatrixXd Q;  ///< [nx×nx] symmetric positive semidefinite
  Eigen::MatrixXd S;  ///< [nu×nx] cross term (cost ½·2·uᵀS x)
  Eigen::MatrixXd R;  ///< [nu×nu] symmetric positive definite
  Eigen::VectorXd q;  ///< [nx]
  Eigen::VectorXd r;  ///< [nu]
  HardBox bu;         ///< [nbu[k]] hard input rows
  HardBox bx;         ///< [nbx[k]] hard state rows
  SoftBox su;         ///< [nsu[k]] soft input rows
  SoftBox sx;         ///< [nsx[k]] soft state rows
};

/// A complete OCP-QP. The constructor sizes everything from the dimensions: zero matrices and
/// vectors, bounds ±∞, bound indices 0..n-1, slack weights 0.
struct OcpQp {
  OcpQp() = default;
  explicit OcpQp(const OcpQpDims& dims);

  OcpQpDims dims;
  Eigen::VectorXd x0;              ///< [nx] initial state (fixed)
  std::vector<OcpQpStage> stage;   ///< [N+1]
  double constant = 0.0;           ///< added to the reported objective (e.g. ½ x_refᵀQ x_ref terms)

  /// Sets the same A, B, b on stages 0..N-1 and Q, S, R, q, r on 0..N-1 (stage N: QN, qN).
  void setTimeInvariant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::VectorXd& b, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R, const Eigen::MatrixXd& QN);
};

/// Primal-dual solution (and warm-start point). Per-stage vectors; bound rows are ordered
/// [hard u, hard x, soft u, soft x] as in OcpQpDims::nbAt.
struct OcpQpSolution {
  OcpQpSolution() = default;
  explicit OcpQpSolution(const OcpQpDims& dims);

  std::vector<Eigen::VectorXd> x;   ///< [N+1][nx], x[0] = x0
  std::vector<Eigen::VectorXd> u;   ///< [N][nu]
  std::vector<Eigen::VectorXd> pi;  ///< [N][nx] multipliers of x_{k+1} = A x_k + B u_k + b_k
  std::vector<Eigen::VectorXd> sl, su;          ///< [N+1][ns_k] soft slacks (soft u rows, then soft x)
  std::vector<Eigen::VectorXd> lam_lb, lam_ub;  ///< [N+1][nb_k] multipliers of lower/upper rows, ≥ 0
  std::vector<Eigen::VectorXd> lam_ls, lam_us;  ///< [N+1][ns_k] multipliers of sl ≥ 0, su ≥ 0
  std::vector<Eigen::VectorXd> t_lb, t_ub;      ///< [N+1][nb_k] constraint slacks (distance to bound)
  std::vector<Eigen::VectorXd> t_ls, t_us;      ///< [N+1][ns_k] slacks of sl ≥ 0, su ≥ 0 (= sl, su)
  /// First-stage Riccati feedback of the last Newton step: Δu_0 = K0·Δx_0 + k0. At an
  /// unconstrained optimum u_0(x0) = K0·x0 + const: the MPC's local state feedback gain.
  Eigen::MatrixXd K0;  ///< [nu×nx]
  double objective = 0.0;  ///< objective at (x, u, sl, su) including OcpQp::constant
};

/// Shifts a solution one stage for receding horizon: stage k takes stage k+1's values, the last
/// stage keeps its own (x_N repeated through u_{N-1}). Use it as the next solve's warm start.
void shiftSolution(OcpQpSolution& sol);

/// What is wrong with the input, if anything (separate from the solver's outcome).
enum class InputError {
  None,
  InvalidDims,         ///< N, nx, nu < 1, count vectors of the wrong length, negative counts
  SizeMismatch,        ///< a matrix/vector does not have the size the dimensions give
  IndexOutOfRange,     ///< a bound index outside 0..n-1
  NotFinite,           ///< NaN or ±∞ in matrices, vectors or weights (bounds may be ±∞, never NaN)
  NotSymmetric,        ///< Q or R not symmetric
  QNotPsd,             ///< the stage Hessian [Q Sᵀ; S R] not positive semidefinite
  RNotPd,              ///< R not positive definite
  NegativeWeight,      ///< a soft-bound weight Zl, Zu, zl, zu below 0
};

/// Name of an input error, e.g. "q_not_psd".
const char* toString(InputError e);

/// Result of a check: the error and a message naming the field, the value and the allowed range.
struct InputCheck {
  InputError error = InputError::None;
  std::string message;  ///< e.g. "stage 3: R not positive definite (smallest eigenvalue -1e-3, needs > 0)"
  bool ok() const { return error == InputError::None; }
};

/// Checks dimensions alone.
InputCheck checkDims(const OcpQpDims& dims);
/// Checks data against its dimensions: sizes, indices, finiteness, symmetry, convexity. Allocates
/// (eigenvalue checks): call it at setup or after changing data, not in the control loop.
InputCheck checkData(const OcpQp& qp);

/// Objective of (x, u, sl, su) for the problem qp, including qp.constant.
double objective(const OcpQp& qp, const OcpQpSolution& sol);

/// KKT residuals (max-norms) of a primal-dual point: stationarity, dynamics, bound rows,
/// complementarity (max of lam·t).
struct KktResiduals {
  double stat = 0.0, eq = 0.0, ineq = 0.0, comp = 0.0;
};
/// Computes the KKT residuals of sol for qp (allocates; for tests and diagnostics).
KktResiduals kktResiduals(const OcpQp& qp, const OcpQpSolution& sol);

}  // namespace slung::qp
