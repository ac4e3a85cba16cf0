#pragma once
// Private: two independent sub-problems of the same fixed size (the hover model's x- and
// y-chains) solved side by side. Each keeps its own core (Core<NX, NU>): its own bound rows,
// step lengths, barrier, convergence test, status and iteration count, all computed by the
// core's own code. Only the Riccati factorisation and the Newton step's recursions, where the
// time goes, run once for both, in the two lanes of SIMD registers (ipm_lanes.hpp) on the
// cores' data interleaved element by element. A core that has stopped is frozen; the other
// goes on alone on its own (identical) recursions. The stage products of the residuals run in
// the lanes as well; the bound rows' part stays each core's.
#include "ipm_core.hpp"
#include "ipm_lanes.hpp"

#include <memory>
#include <vector>

namespace slung::qp::detail {

class PairBase {
 public:
  virtual ~PairBase() = default;
  /// Copies both cores' matrices A, B, Q, S, R into the lane buffers; after every load of
  /// both that read their matrices.
  virtual void loadMatrices() = 0;
  /// Runs both (loaded) cores, as two calls of CoreBase::iterate would (the same point, status
  /// and iterations for each), writing each one's part of sol. info[l]: lane l's outcome.
  virtual void iterate(const OcpQp& qp, OcpQpSolution& sol, bool warm, const OcpQpSettings& set,
                       SolveInfo info[2]) = 0;
};

/// A pair of a and b when both are cores of a SLUNG_QP_PAIR_SIZES size (the same one), else
/// nullptr. Allocates the lane buffers (setup).
std::unique_ptr<PairBase> makePair(CoreBase& a, CoreBase& b);

template <int NX, int NU>
class CorePair final : public PairBase {
 public:
  CorePair(Core<NX, NU>& a, Core<NX, NU>& b);
  void loadMatrices() override;
  void iterate(const OcpQp& qp, OcpQpSolution& sol, bool warm, const OcpQpSettings& set,
               SolveInfo info[2]) override;

 private:
  using CoreT = Core<NX, NU>;
  /// Both cores' factorisation on their current row reduction (dQ_, dR_); ok[l]: lane l's
  /// input Hessians are ≻ 0. Each core's K_[0] receives its gain.
  void factor(bool ok[2]);
  /// The Newton step's recursions for both cores' right-hand sides (gx_, gu_, rdyn_); the
  /// step du_, dx_, dpi_ is written back to the cores with write[l].
  void solve(const bool write[2]);
  /// Both cores' vectors b, q, r into the lane buffers (once per solve: load() gathered them).
  void loadVectors();
  /// Both cores' stage residuals (Core::stageResiduals) from their iterates, in lanes, written
  /// to each core's ru_, rdyn_, rx_.
  void stageResiduals();

  CoreT* c_[2];
  int N_;
  // Lane buffers, stage k at k·(block size), column-major blocks as in ipm_lanes.hpp.
  std::vector<Lane2> A_, B_, Q_, S_, R_;
  std::vector<Lane2> dQ_, dR_, P_, L_, K_, Acl_;
  std::vector<Lane2> gx_, gu_, rdyn_, p_, kff_, du_, dx_, dpi_;
  std::vector<Lane2> b_, q_, r_, x_, u_, pi_, ru_, rx_;
};

}  // namespace slung::qp::detail
