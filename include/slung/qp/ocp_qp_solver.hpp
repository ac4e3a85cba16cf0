#pragma once
// Primal-dual interior-point solver for the OCP-QP of ocp_qp.hpp: Mehrotra predictor-corrector,
// the Newton step by a Riccati recursion (cost linear in N, cubic in nx + nu). The box bounds add
// only a diagonal to the stage Hessians; soft-bound slacks are eliminated row by row.
// References: Frison & Diehl, "HPIPM: a high-performance quadratic programming framework for
// model predictive control" (2020); Rao, Wright & Rawlings, "Application of interior-point
// methods to model predictive control" (1998); Mehrotra (1992).
//
// Independent sub-problems: when the states and inputs split into groups that no entry of any
// A_k, B_k, Q_k, S_k, R_k links (e.g. the slung hover model in the heading frame: an x-chain
// of 5 states and θ_d, a y-chain of 5 states and φ_d, a z-chain of 2 states and F), the
// OCP-QP is a sum of independent OCP-QPs (box rows act on one component each), and each is
// solved by its own IPM on fixed-size kernels; see OcpQpSettings::decompose.
//
// Use: construct once from the dimensions (allocates the workspace), call prepare(qp) once the
// data are filled (sizes the sub-problem workspaces), then call solve() every tick; solve()
// allocates nothing, never throws and never writes NaN into the solution.
#include "slung/common/validation.hpp"
#include "slung/qp/ocp_qp.hpp"

#include <limits>
#include <memory>

namespace slung::qp {

/// Outcome of a solve.
enum class SolveStatus {
  Solved,         ///< all KKT residuals below the tolerances
  MaxIterations,  ///< iteration limit reached; solution holds the last (finite) iterate
  TimeLimit,      ///< wall-time limit reached; solution holds the last (finite) iterate
  StepFailure,    ///< step length collapsed or the Riccati factorisation broke down
  NanInData,      ///< NaN in the problem data (or x0); solution left at its previous values
  Infeasible,     ///< hard bounds inconsistent (lower > upper, or no trajectory meets them)
  InvalidInput,   ///< data sizes do not match the solver's dimensions (see checkData)
};

/// Name of a status, e.g. "max_iterations".
const char* toString(SolveStatus s);

/// Solver settings (validate() gives the allowed ranges). Every default is what the benchmarks
/// and the MPC use unless they say otherwise.
struct OcpQpSettings {
  int max_iterations = 50;  ///< iteration limit per solve (per attempt), ≥ 1; default 50
  double tol_stat = 1e-8;   ///< stationarity residual tolerance (max-norm), > 0; default 1e-8
  double tol_eq = 1e-8;     ///< dynamics residual tolerance (max-norm), > 0; default 1e-8
  double tol_ineq = 1e-8;   ///< bound residual tolerance (max-norm), > 0; default 1e-8
  double tol_comp = 1e-8;   ///< mean complementarity lam·t (the barrier mu), > 0; default 1e-8
  /// Initial barrier of a cold start: slacks and multipliers start at t·lam = mu0 (≈ HPIPM's
  /// mu0); > 0, finite; default 1e3 (docs/qp.md gives the iteration counts it leads to).
  double mu0 = 1e3;
  /// Warm start: multipliers and slacks closer than this to 0 are pushed to it; > 0, finite;
  /// default 1e-9, a tenth of the default tol_comp: a floor above tol_comp pushes a point that
  /// already meets the stop test back out of it (smaller keeps more of the previous point,
  /// larger gives the IPM more room; docs/qp.md).
  double warm_start_min = 1e-9;
  /// Smallest fraction of the way to the boundary of t, lam > 0 a step takes; in (0, 1);
  /// default 0.995. The fraction used is max(this, 1 − mu) (IPOPT's rule), so the last
  /// iterations are not held to a 1/(1 − this) reduction each. Should the larger fraction break the
  /// next factorisation, the solve steps back to this one and keeps it.
  double fraction_to_boundary = 0.995;
  double min_step = 1e-10;  ///< step length below this → StepFailure; in (0, 1); default 1e-10
  double reg = 1e-12;       ///< added to the reduced input Hessians' diagonal, ≥ 0; default 1e-12
  /// Wall-time limit per solve [s], > 0 (inf: none); default inf. The solve stops after the
  /// iteration that crosses it.
  double time_limit = std::numeric_limits<double>::infinity();
  /// The clock time_limit and SolveInfo::solve_time are read on: seconds from any origin,
  /// never decreasing. nullptr: std::chrono::steady_clock. A test injects its own, so that
  /// whether the limit is reached depends on the clock it wrote, not on the machine's load.
  double (*clock)() noexcept = nullptr;
  /// Split the problem into its independent sub-problems (connected components of the union
  /// sparsity of A_k, B_k, Q_k, S_k, R_k over all stages) and solve each on its own; default
  /// true. Every solve checks that the data still have no coupling entry across the split and
  /// otherwise solves the coupled problem. false: always the coupled problem.
  bool decompose = true;
  /// With decompose: two sub-problems of the same fixed size (the hover model's x- and
  /// y-chains, 5 states and 1 input each) are solved side by side, their Riccati recursions in
  /// the two lanes of SIMD registers (docs/qp.md); default true. Each keeps its own step
  /// lengths, barrier, convergence test, status and iteration count: the answer is the one of
  /// solving them one after the other (false), bit for bit in the portable build.
  bool simd_pairs = true;
  /// Repeat a warm-started solve (solveWarm) that ends in StepFailure or MaxIterations once from
  /// a cold start (mu0), in the same workspace (no allocation), within what is left of
  /// time_limit; default true. SolveInfo::cold_restart reports it. With decompose, only the
  /// sub-problems that failed restart. The worst case is then 2·max_iterations iterations.
  bool cold_restart = true;
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const OcpQpSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const OcpQpSettings& requireValid(const OcpQpSettings& s);

/// What a solve did.
struct SolveInfo {
  SolveStatus status = SolveStatus::MaxIterations;
  int iterations = 0;
  KktResiduals residuals;  ///< at the returned point
  double objective = 0.0;  ///< objective at the returned point (incl. OcpQp::constant)
  double solve_time = 0.0; ///< wall time of the solve [s]
  /// Independent sub-problems solved (1: the coupled problem). With several, status is the
  /// worst of theirs, iterations the largest count and residuals the largest of each kind.
  int components = 1;
  /// Pairs of those solved side by side in SIMD lanes (OcpQpSettings::simd_pairs).
  int simd_pairs = 0;
  /// The warm start failed and the solve was repeated from a cold start (see
  /// OcpQpSettings::cold_restart); iterations then counts both attempts, status is the cold one's.
  bool cold_restart = false;
};

/// What the caller vouches for about a solve's data against this solver's last solve. A
/// controller that rebuilds only the vectors each tick says so and spares the solver reading
/// and checking every stage matrix (and, with decompose, re-checking the split) again.
enum class DataChange {
  Any,  ///< anything may differ: every matrix is read and checked (the default)
  /// A, B, Q, S, R of every stage hold the values of the last solve that loaded its data
  /// (any status but InvalidInput and NanInData); x0, the vectors b, q, r, the constant, every
  /// bound and soft weight may differ. Where the solver has no such solve to rely on (the
  /// first, one after prepare() or after bad data), it reads everything, as with Any.
  VectorsOnly,
};

class OcpQpSolver {
 public:
  /// Sizes the workspace for these dimensions. Throws std::invalid_argument with the message of
  /// checkDims, or ValidationError for invalid settings (check them first to avoid it).
  explicit OcpQpSolver(const OcpQpDims& dims, const OcpQpSettings& settings = {});
  ~OcpQpSolver();
  OcpQpSolver(OcpQpSolver&&) noexcept;
  OcpQpSolver& operator=(OcpQpSolver&&) noexcept;
  OcpQpSolver(const OcpQpSolver&) = delete;
  OcpQpSolver& operator=(const OcpQpSolver&) = delete;

  const OcpQpDims& dims() const;
  const OcpQpSettings& settings() const;
  /// Replaces the settings (not allocating when they are valid); returns validate(settings),
  /// the settings unchanged if it is not empty.
  FieldErrors setSettings(const OcpQpSettings& settings);

  /// Finds the independent sub-problems of qp (see OcpQpSettings::decompose) and sizes their
  /// workspaces; allocates. Call it at setup with representative data (the sparsity the later
  /// solves will have). Without it, the first solve with decompose = true does it (and that
  /// solve allocates). Returns the number of sub-problems (1: coupled, or data of wrong size).
  int prepare(const OcpQp& qp);

  /// Solves qp from a cold start (mu0). sol must be sized for dims() (OcpQpSolution(dims)).
  /// Cheap checks only (sizes, NaN); call checkData() once when the data change shape.
  /// change: see DataChange. A VectorsOnly promise that does not hold is not detected: the
  /// answer then belongs to a mix of the old and the new matrices.
  SolveInfo solve(const OcpQp& qp, OcpQpSolution& sol, DataChange change = DataChange::Any);
  /// Solves qp starting from the primal-dual point in sol (e.g. the previous, shifted solution).
  SolveInfo solveWarm(const OcpQp& qp, OcpQpSolution& sol,
                      DataChange change = DataChange::Any);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slung::qp
