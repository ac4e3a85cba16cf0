#pragma once
// Private: the interior-point iteration, templated on the state and input sizes so the per-stage
// kernels (12×12 and 12×3 products, 3×3 Cholesky) run on fixed-size Eigen types; NX = NU =
// Eigen::Dynamic is the general fallback. Every buffer is sized in the constructor.
//
// Notation (one stage k, v = [u; x]): a bound row is c(v, s) = ±(v_j) + s − d ≥ 0 written as
// c − t = 0, t ≥ 0, with multiplier lam ≥ 0. The Newton system is reduced by eliminating t, lam
// and the soft slacks s row by row, which adds W = lam/t to the diagonal of the stage Hessian
// (Schur-complemented through s for soft rows); the remaining equality-constrained LQ problem is
// solved by a Riccati recursion (Rao, Wright & Rawlings 1998; Frison & Diehl 2020, sec. 3).
//
// One file per part, as HPIPM splits its solver: ipm_workspace.cpp (the buffers), ipm_load.cpp
// (the data into the core), ipm_start.cpp (cold and warm initial points), ipm_residuals.cpp
// (KKT residuals, infeasibility certificate, objective), ipm_kkt.cpp (factorisation and Newton
// step), ipm_iterate.cpp (the predictor-corrector iteration and the output); ipm_sizes.cpp
// checks the sizes of the data and the solution.
#include "ipm_kernels_avx2.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <Eigen/Core>

#include <chrono>
#include <optional>
#include <vector>

namespace slung::qp::detail {

/// Now [s] on the settings' clock (OcpQpSettings::clock, else the steady clock).
inline double now(const OcpQpSettings& set) noexcept {
  if (set.clock != nullptr) return set.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
/// The kernel sizes compiled: the dynamic-size fallback, the full 12×3 slung model and its
/// independent 5×1 and 2×1 chains (ocp_qp_solver.cpp's makeCore picks one). Each ipm_*.cpp
/// instantiates the members it defines for every size: SLUNG_QP_CORE_SIZES(M) expands to
/// M(NX, NU) once per size.
#define SLUNG_QP_CORE_SIZES(M) M(Eigen::Dynamic, Eigen::Dynamic) M(12, 3) M(5, 1) M(2, 1)
/// The sizes whose pairs of sub-problems are solved side by side in SIMD lanes (CorePair,
/// ipm_pair.cpp): the hover model's x- and y-chains. Their cores take the recursions of
/// ipm_lanes.hpp on double, so that one chain solved alone and in a lane agree bit for bit.
#define SLUNG_QP_PAIR_SIZES(M) M(5, 1)
/// The small cores (the hover model's 5×1 and 2×1 chains): the recursions of ipm_lanes.hpp on
/// double and the residuals written out as loops, all unrolled at these sizes.
template <int NX, int NU>
inline constexpr bool kLaneStage = (NX == 5 && NU == 1) || (NX == 2 && NU == 1);

/// Sizes of qp's data and of sol against dims (the only checks shared by every core).
bool dataSized(const OcpQpDims& dims, const OcpQp& qp);
bool solutionSized(const OcpQpDims& dims, const OcpQpSolution& sol);

/// Outcome of loading the data into a core (before any iteration).
enum class Load { Ok, Invalid, Nan, Infeasible };

class CoreBase {
 public:
  virtual ~CoreBase() = default;
  /// Gathers this core's part of qp (its slice of states and inputs, its bound rows) and
  /// checks it for NaN and empty boxes. qp must be sized (dataSized). Does not touch sol.
  /// matrices false: A, B, Q, S, R are those of the last load that returned Ok or Infeasible,
  /// and are neither gathered nor checked again.
  virtual Load load(const OcpQp& qp, bool matrices) = 0;
  /// Runs the IPM on the loaded data and writes this core's part of sol (its components of x,
  /// u, pi, its bound rows, its block of K0). info.objective excludes OcpQp::constant unless
  /// the core covers the whole problem. Call only after load() returned Load::Ok.
  virtual SolveInfo iterate(const OcpQp& qp, OcpQpSolution& sol, bool warm,
                            const OcpQpSettings& set) = 0;
};

/// The IPM on one slice of the problem: the states xs and inputs us of the full problem (both
/// empty: the whole problem, read in place without copying). A slice must be closed under the
/// coupling of A, B, Q, S, R (an independent sub-problem): its data are gathered into owned
/// buffers by load() and the other components are not read.
template <int NX, int NU>
class CorePair;

template <int NX, int NU>
class Core final : public CoreBase {
  friend class CorePair<NX, NU>;

 public:
  using VX = Eigen::Matrix<double, NX, 1>;
  using VU = Eigen::Matrix<double, NU, 1>;
  using MXX = Eigen::Matrix<double, NX, NX>;
  using MUX = Eigen::Matrix<double, NU, NX>;
  using MXU = Eigen::Matrix<double, NX, NU>;
  using MUU = Eigen::Matrix<double, NU, NU>;

  explicit Core(const OcpQpDims& dims, std::vector<int> xs = {}, std::vector<int> us = {});
  Load load(const OcpQp& qp, bool matrices) override;
  SolveInfo iterate(const OcpQp& qp, OcpQpSolution& sol, bool warm,
                    const OcpQpSettings& set) override;

 private:
  /// Where load() puts the next bound row: this slice's next hard row and next soft row, and
  /// the row's position among the full problem's rows / soft rows of its stage.
  struct RowCursor {
    int row = 0, srow = 0, pos = 0, spos = 0;
    int flat = 0;             // the box entry's position among all of the problem's (row_of_)
    bool infeasible = false;  // an empty hard box was met
  };
  /// Step lengths of one iteration: the one taken, and the one τ_min would give.
  struct StepLength {
    double alpha = 0.0, alpha_min_tau = 0.0;
  };
  /// The state of one run of the iteration between its phases (CorePair interleaves the phases
  /// of two cores).
  struct Run {
    double start = 0.0;
    SolveInfo info;
    SolveStatus status = SolveStatus::MaxIterations;
    bool factorized = false;
    bool adaptive_tau = true;
    double overshoot = 0.0;  // step length the last step took beyond τ_min's
    int it = 0;
  };
  /// What follows a factorisation attempt.
  enum class AfterFactor { Step, Retry, Stop };

  /// f(i) for every row of stage k: its hard rows, then its soft rows (the order of
  /// OcpQpDims::nbAt).
  template <class F>
  void forStageRows(int k, const F& f) const {
    for (int i = off_[k]; i < off_[k + 1]; ++i) f(i);
    for (int i = nhard_ + soff_[k]; i < nhard_ + soff_[k + 1]; ++i) f(i);
  }
  // load (ipm_load.cpp)
  void gatherSlice(const OcpQp& qp, bool matrices);
  bool stageHasNaN(const OcpQp& qp, int k, bool matrices) const;
  Load loadStageRows(const OcpQp& qp, int k, RowCursor& c);
  /// The bounds and soft weights of the rows a good load laid out, where every box holds the
  /// indices it held then: the layout (which entry is which row, their components, the
  /// pointers at_*) is kept and only the values are read. changed: an index differs (nothing
  /// returned is meaningful; the full load must run).
  Load loadRowValues(const OcpQp& qp, bool matrices, bool& changed);
  /// Aᵀ and Sᵀ of every stage (blocked path only) where matrices.
  void transposeMatrices(const OcpQp& qp, bool matrices);
  /// Appends the rows of one box (this slice's components only); false on a bad index or NaN.
  bool addRows(const Eigen::VectorXi& idx, const Eigen::VectorXd& lo, const Eigen::VectorXd& up,
               int count, int n, bool isU, const SoftBox* soft, RowCursor& c);
  // initial points (ipm_start.cpp)
  void initCold(const OcpQp& qp, const OcpQpSettings& set);
  void initWarm(const OcpQp& qp, const OcpQpSolution& sol, const OcpQpSettings& set);
  // residuals (ipm_residuals.cpp)
  /// Residuals of the current iterate; fills the norms and mu.
  void residuals(const OcpQp& qp);
  /// residuals()'s parts: the stages' ru_, rdyn_, rx_ from the data and the iterate, then the
  /// bound rows (their multipliers out of ru_, rx_, their own residuals), the norms and mu.
  void stageResiduals(const OcpQp& qp);
  void rowResiduals();
  bool infeasibilityCertificate(const OcpQp& qp);
  double objectiveValue(const OcpQp& qp) const;
  // KKT factorisation and Newton step (ipm_kkt.cpp)
  bool factorize(const OcpQp& qp, double reg);
  /// Row reduction: W = lam/t (through the soft slacks) into dQ_, dR_ and the per-row scalars.
  void reduceRows(double reg);
  /// Riccati factorisation of the reduced stage Hessians; false if an input Hessian is not ≻ 0.
  bool riccatiFactor(const OcpQp& qp);
  /// One stage of riccatiFactor after the input Hessian's Cholesky factor, on the blocked
  /// kernels (kBlockedStage sizes only).
  void factorStageBlocked(const OcpQp& qp, int k);
  /// Newton step for the complementarity right-hand sides rcl_, rcu_, rcsl_, rcsu_.
  void step(const OcpQp& qp);
  void reducedGradients();
  void riccatiSolve(const OcpQp& qp);
  /// riccatiSolve on the blocked kernels (kBlockedStage sizes only).
  void riccatiSolveBlocked(const OcpQp& qp);
  void boundRowsStep();
  // the iteration (ipm_iterate.cpp), in the phases CorePair interleaves
  void begin(const OcpQp& qp, const OcpQpSolution& sol, bool warm, const OcpQpSettings& set,
             Run& run);
  /// The residuals and the stop test at the top of an iteration; true: stopped (run.status).
  /// staged: the stages' residuals are computed already (CorePair), only the rows' remain.
  bool stopped(const OcpQp& qp, const OcpQpSettings& set, Run& run, bool staged = false);
  /// After factorizeRegularised: Step on success; Retry after stepping back to τ_min (the
  /// iteration starts over); Stop with StepFailure.
  AfterFactor afterFactor(bool ok, Run& run);
  /// The end of an iteration: the step taken; false: stopped (StepFailure).
  bool endIteration(const OcpQpSettings& set, const StepLength& s, Run& run);
  /// The rest of the iteration on this core alone, from run's state; tested: the current
  /// iteration has passed its stop test already.
  void iterateFrom(const OcpQp& qp, const OcpQpSettings& set, Run& run, bool tested);
  /// The output of a run (solution, K0, residuals, objective).
  SolveInfo finish(const OcpQp& qp, OcpQpSolution& sol, const OcpQpSettings& set, Run& run);
  /// predictorCorrector's parts: the affine right-hand side; after its step, the affine length
  /// and (npairs_ > 0) the corrector's right-hand side; after the corrector's step, its length.
  void predictorRhs();
  StepLength affineLength();
  void correctorRhs(double alpha, const OcpQpSettings& set);
  StepLength correctedLength(const OcpQpSettings& set, bool adaptive_tau);
  /// The status the iteration ends with before iteration it, or nullopt to go on.
  std::optional<SolveStatus> stopStatus(const OcpQp& qp, const OcpQpSettings& set, int it,
                                        double start);
  /// factorize(), retried once with a stronger regularisation.
  bool factorizeRegularised(const OcpQp& qp, const OcpQpSettings& set);
  /// Mehrotra predictor-corrector: leaves the step in dx_, du_, ... and returns its length.
  StepLength predictorCorrector(const OcpQp& qp, const OcpQpSettings& set, bool adaptive_tau);
  /// Centring target σ·mu from the affine step of length alpha.
  double centringTarget(double alpha, const OcpQpSettings& set) const;
  double maxStep() const;
  bool stepFinite() const;
  /// Moves the iterate by a times the step in dx_, du_, dpi_, dlam_*, dt_*, ds_*.
  void move(double a);
  void writeSolution(OcpQpSolution& sol) const;

  // Stage data views: the user's column-major MatrixXd storage (whole problem) or the gathered
  // slice (sub-problem).
  Eigen::Map<const MXX> A(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].A.data() : &gA_[k * nx_ * nx_], nx_, nx_};
  }
  Eigen::Map<const MXU> B(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].B.data() : &gB_[k * nx_ * nu_], nx_, nu_};
  }
  Eigen::Map<const MXX> Q(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].Q.data() : &gQ_[k * nx_ * nx_], nx_, nx_};
  }
  Eigen::Map<const MUX> S(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].S.data() : &gS_[k * nu_ * nx_], nu_, nx_};
  }
  Eigen::Map<const MUU> R(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].R.data() : &gR_[k * nu_ * nu_], nu_, nu_};
  }
  Eigen::Map<const VX> bv(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].b.data() : &gb_[k * nx_], nx_};
  }
  Eigen::Map<const VX> qv(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].q.data() : &gq_[k * nx_], nx_};
  }
  Eigen::Map<const VU> rv(const OcpQp& qp, int k) const {
    return {full_ ? qp.stage[k].r.data() : &gr_[k * nu_], nu_};
  }
  Eigen::Map<const VX> x0v(const OcpQp& qp) const {
    return {full_ ? qp.x0.data() : gx0_.data(), nx_};
  }

  OcpQpDims dims_;  // of the full problem
  int N_, nx_, nu_;  // nx_, nu_: of this slice
  bool full_;        // the slice is the whole problem
  Isa isa_;          // the blocked stage kernels' instruction set (kernelIsa() at construction)
  std::vector<int> xs_, us_;      // slice → full index
  std::vector<int> xloc_, uloc_;  // full → slice index, −1 outside the slice
  // Gathered slice data, stage k at k·(block size) (only for a proper slice).
  std::vector<double> gA_, gB_, gQ_, gS_, gR_, gb_, gq_, gr_, gx0_;
  // Where the slice's xs×xs, xs×us, us×xs and us×us blocks sit in the full matrices' storage.
  std::vector<int> atXX_, atXU_, atUX_, atUU_;

  // Bound rows of this slice: the hard rows of every stage first, then the soft rows, so that
  // the per-row loops run over two uniform ranges without a branch per row. Stage k owns hard
  // rows off_[k]..off_[k+1]-1 (its hard u rows, then its hard x rows) and soft rows
  // soff_[k]..soff_[k+1]-1 (soft u, then soft x), the soft row si being row nhard_ + si; their
  // number is bounded by the full problem's (hcap_ hard rows, and the soft ones).
  int nrows_ = 0, nsoft_ = 0, nhard_ = 0, npairs_ = 0, hcap_ = 0;
  std::vector<int> off_, soff_;
  std::vector<int> comp_;   // component index within u (is_u_) or x, in the slice
  std::vector<char> is_u_;
  std::vector<int> sidx_;   // soft index or -1
  std::vector<int> src_;    // row → position among the full problem's rows of its stage
  std::vector<int> ssrc_;   // soft row → position among the full problem's soft rows of its stage
  std::vector<double> lb_, ub_, ml_, mu_;  // bounds and open-side masks (1: bound present)
  std::vector<double> Zl_, Zu_, zl_, zu_;  // per soft row
  // Every box entry of the full problem (stage by stage; bu, bx, su, sx) as the last good load
  // found it: its index, and the row it became (≥ 0: hard row; −2 − s: soft row s; −1: another
  // slice's). rows_known_: they describe the current layout (loadRowValues may take it).
  std::vector<int> idx_seen_, row_of_;
  bool rows_known_ = false;

  // Iterate.
  std::vector<VX> x_, pi_;
  std::vector<VU> u_;
  Eigen::VectorXd lam_l_, lam_u_, t_l_, t_u_;         // [nrows]
  Eigen::VectorXd s_l_, s_u_, lam_sl_, lam_su_;       // [nsoft]
  // Residuals.
  std::vector<VX> rx_, rdyn_;
  std::vector<VU> ru_;
  Eigen::VectorXd rpl_, rpu_, rsl_, rsu_;
  Eigen::VectorXd rcl_, rcu_, rcsl_, rcsu_;  // complementarity right-hand sides of the step
  // Reduction and Riccati.
  Eigen::VectorXd Wl_, Wu_, cl_, cu_, gsl_, gsu_;
  Eigen::VectorXd itl_, itu_;              // [nrows] ml/t_l, mu/t_u (0 where the side is open)
  Eigen::VectorXd isl_, isu_, icl_, icu_;  // [nsoft] 1/s_l, 1/s_u, 1/cl, 1/cu
  Eigen::VectorXd hrow_, grow_;  // per row: d(lam_l − lam_u) = hrow·dv + grow in the reduction
  // Per row, set by load(): where its component sits in the stage vectors of the iterate (u_ or
  // x_), the residual (ru_, rx_), the reduced gradient (gu_, gx_), the step (du_, dx_) and the
  // Hessian's diagonal (dR_, dQ_), so that the row loops run flat over all stages.
  std::vector<double*> at_v_, at_r_, at_g_, at_d_, at_h_;
  std::vector<VX> dQ_, gx_, p_;
  std::vector<VU> dR_, gu_, kff_;
  std::vector<MXX> P_;
  std::vector<MUX> K_;     // the gain per stage (blocked path: K_[0] only, the output's K0)
  std::vector<MXX> Acl_;  // A + BK per stage (general path only)
  std::vector<MXU> KT_;   // Kᵀ per stage (blocked path only)
  std::vector<MXX> At_;   // Aᵀ per stage, copied when the matrices are loaded (blocked path only)
  std::vector<MXU> St_;   // Sᵀ per stage, likewise
  std::vector<MUU> L_;  // Cholesky factor (lower) of the reduced input Hessian, 1/L(i,i) on the diagonal
  MXX PA_;
  MXU PB_;
  MUU Rb_;
  MUX Sb_;
  VX w_;
  VU rb_;
  // Step.
  std::vector<VX> dx_, dpi_;
  std::vector<VU> du_;
  Eigen::VectorXd dlam_l_, dlam_u_, dt_l_, dt_u_, ds_l_, ds_u_, dlam_sl_, dlam_su_;

 public:
  // Norms of the current residuals.
  double res_stat_ = 0, res_eq_ = 0, res_ineq_ = 0, res_comp_ = 0, mu_avg_ = 0;
};

}  // namespace slung::qp::detail
