// Two equal-size sub-problems in lockstep: each core's own phases of the iteration, the
// Riccati recursions of both in SIMD lanes.
#include "ipm_pair.hpp"

#include <algorithm>

namespace slung::qp::detail {

namespace {

/// dst[i] = (a[i], b[i]) for n elements.
void interleave(const double* a, const double* b, int n, Lane2* dst) {
  for (int i = 0; i < n; ++i) dst[i] = Lane2(a[i], b[i]);
}

/// Lane l of src into dst[l] (where write[l]) for n elements.
void split(const Lane2* src, int n, const bool write[2], double* a, double* b) {
  if (write[0] && write[1]) {
    for (int i = 0; i < n; ++i) {
      alignas(16) double t[2];
#ifdef SLUNG_QP_LANE_PACKET
      Eigen::internal::pstore(t, src[i].v);
#else
      t[0] = src[i].v[0];
      t[1] = src[i].v[1];
#endif
      a[i] = t[0];
      b[i] = t[1];
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    if (write[0]) a[i] = src[i].lane(0);
    if (write[1]) b[i] = src[i].lane(1);
  }
}

}  // namespace

template <int NX, int NU>
CorePair<NX, NU>::CorePair(CoreT& a, CoreT& b) : c_{&a, &b}, N_(a.N_) {
  const auto n1 = static_cast<std::size_t>(N_ + 1), n = static_cast<std::size_t>(N_);
  const auto xx = static_cast<std::size_t>(NX * NX), xu = static_cast<std::size_t>(NX * NU),
             uu = static_cast<std::size_t>(NU * NU);
  const Lane2 zero(0.0);
  A_.assign(n * xx, zero);
  B_.assign(n * xu, zero);
  Q_.assign(n1 * xx, zero);
  S_.assign(n * xu, zero);
  R_.assign(n * uu, zero);
  dQ_.assign(n1 * NX, zero);
  dR_.assign(n * NU, zero);
  P_.assign(n1 * xx, zero);
  L_.assign(n * uu, zero);
  K_.assign(n * xu, zero);
  Acl_.assign(n * xx, zero);
  gx_.assign(n1 * NX, zero);
  gu_.assign(n * NU, zero);
  rdyn_.assign(n * NX, zero);
  p_.assign(n1 * NX, zero);
  kff_.assign(n * NU, zero);
  du_.assign(n * NU, zero);
  dx_.assign(n1 * NX, zero);
  dpi_.assign(n * NX, zero);
  b_.assign(n * NX, zero);
  q_.assign(n1 * NX, zero);
  r_.assign(n * NU, zero);
  x_.assign(n1 * NX, zero);
  u_.assign(n * NU, zero);
  pi_.assign(n * NX, zero);
  ru_.assign(n * NU, zero);
  rx_.assign(n1 * NX, zero);
}

template <int NX, int NU>
void CorePair<NX, NU>::loadVectors() {
  const CoreT& a = *c_[0];
  const CoreT& b = *c_[1];
  interleave(a.gb_.data(), b.gb_.data(), N_ * NX, b_.data());
  interleave(a.gq_.data(), b.gq_.data(), (N_ + 1) * NX, q_.data());
  interleave(a.gr_.data(), b.gr_.data(), N_ * NU, r_.data());
}

template <int NX, int NU>
void CorePair<NX, NU>::stageResiduals() {
  CoreT& a = *c_[0];
  CoreT& b = *c_[1];
  for (int k = 0; k <= N_; ++k) interleave(a.x_[k].data(), b.x_[k].data(), NX, &x_[k * NX]);
  for (int k = 0; k < N_; ++k) {
    interleave(a.u_[k].data(), b.u_[k].data(), NU, &u_[k * NU]);
    interleave(a.pi_[k].data(), b.pi_[k].data(), NX, &pi_[k * NX]);
  }
  for (int k = 0; k <= N_; ++k) {
    const bool dyn = k < N_;
    stageResidualsLanes<Lane2, NX, NU>(
        dyn ? &A_[k * NX * NX] : nullptr, dyn ? &B_[k * NX * NU] : nullptr, &Q_[k * NX * NX],
        dyn ? &S_[k * NU * NX] : nullptr, dyn ? &R_[k * NU * NU] : nullptr,
        dyn ? &b_[k * NX] : nullptr, &q_[k * NX], dyn ? &r_[k * NU] : nullptr, &x_[k * NX],
        dyn ? &u_[k * NU] : nullptr, dyn ? &x_[(k + 1) * NX] : nullptr,
        dyn ? &pi_[k * NX] : nullptr, k > 0 ? &pi_[(k - 1) * NX] : nullptr,
        dyn ? &ru_[k * NU] : nullptr, dyn ? &rdyn_[k * NX] : nullptr, &rx_[k * NX]);
  }
  // rdyn_ is the solve's right-hand side too: split here, interleaved again by solve().
  const bool both[2] = {true, true};
  for (int k = 0; k < N_; ++k) {
    split(&ru_[k * NU], NU, both, a.ru_[k].data(), b.ru_[k].data());
    split(&rdyn_[k * NX], NX, both, a.rdyn_[k].data(), b.rdyn_[k].data());
  }
  // Stage 0 has no rx (x_0 is given): the cores' own are left as they are.
  for (int k = 1; k <= N_; ++k) split(&rx_[k * NX], NX, both, a.rx_[k].data(), b.rx_[k].data());
}

template <int NX, int NU>
void CorePair<NX, NU>::loadMatrices() {
  const CoreT& a = *c_[0];
  const CoreT& b = *c_[1];
  interleave(a.gA_.data(), b.gA_.data(), N_ * NX * NX, A_.data());
  interleave(a.gB_.data(), b.gB_.data(), N_ * NX * NU, B_.data());
  interleave(a.gQ_.data(), b.gQ_.data(), (N_ + 1) * NX * NX, Q_.data());
  interleave(a.gS_.data(), b.gS_.data(), N_ * NU * NX, S_.data());
  interleave(a.gR_.data(), b.gR_.data(), N_ * NU * NU, R_.data());
}

template <int NX, int NU>
void CorePair<NX, NU>::factor(bool ok[2]) {
  const CoreT& a = *c_[0];
  const CoreT& b = *c_[1];
  for (int k = 0; k <= N_; ++k) interleave(a.dQ_[k].data(), b.dQ_[k].data(), NX, &dQ_[k * NX]);
  for (int k = 0; k < N_; ++k) interleave(a.dR_[k].data(), b.dR_[k].data(), NU, &dR_[k * NU]);
  struct View {
    CorePair& q;
    const Lane2* A(int k) const { return &q.A_[k * NX * NX]; }
    const Lane2* B(int k) const { return &q.B_[k * NX * NU]; }
    const Lane2* Q(int k) const { return &q.Q_[k * NX * NX]; }
    const Lane2* S(int k) const { return &q.S_[k * NU * NX]; }
    const Lane2* R(int k) const { return &q.R_[k * NU * NU]; }
    const Lane2* dQ(int k) const { return &q.dQ_[k * NX]; }
    const Lane2* dR(int k) const { return &q.dR_[k * NU]; }
    Lane2* P(int k) const { return &q.P_[k * NX * NX]; }
    Lane2* L(int k) const { return &q.L_[k * NU * NU]; }
    Lane2* K(int k) const { return &q.K_[k * NU * NX]; }
    Lane2* Acl(int k) const { return &q.Acl_[k * NX * NX]; }
  } view{*this};
  const Lane2 mask = riccatiFactorLanes<Lane2, NX, NU>(view, N_);
  for (int l = 0; l < 2; ++l) ok[l] = laneTrue(mask, l);
  // A failed factorisation leaves the last good gain, as the one-core recursion does.
  split(K_.data(), NU * NX, ok, c_[0]->K_[0].data(), c_[1]->K_[0].data());
}

template <int NX, int NU>
void CorePair<NX, NU>::solve(const bool write[2]) {
  const CoreT& a = *c_[0];
  const CoreT& b = *c_[1];
  // gx_ of stage 0 is never read (x_0 is given).
  for (int k = 1; k <= N_; ++k) interleave(a.gx_[k].data(), b.gx_[k].data(), NX, &gx_[k * NX]);
  for (int k = 0; k < N_; ++k) {
    interleave(a.gu_[k].data(), b.gu_[k].data(), NU, &gu_[k * NU]);
    interleave(a.rdyn_[k].data(), b.rdyn_[k].data(), NX, &rdyn_[k * NX]);
  }
  struct View {
    CorePair& q;
    const Lane2* B(int k) const { return &q.B_[k * NX * NU]; }
    const Lane2* P(int k) const { return &q.P_[k * NX * NX]; }
    const Lane2* L(int k) const { return &q.L_[k * NU * NU]; }
    const Lane2* K(int k) const { return &q.K_[k * NU * NX]; }
    const Lane2* Acl(int k) const { return &q.Acl_[k * NX * NX]; }
    const Lane2* gx(int k) const { return &q.gx_[k * NX]; }
    const Lane2* gu(int k) const { return &q.gu_[k * NU]; }
    const Lane2* rdyn(int k) const { return &q.rdyn_[k * NX]; }
    Lane2* p(int k) const { return &q.p_[k * NX]; }
    Lane2* kff(int k) const { return &q.kff_[k * NU]; }
    Lane2* du(int k) const { return &q.du_[k * NU]; }
    Lane2* dx(int k) const { return &q.dx_[k * NX]; }
    Lane2* dpi(int k) const { return &q.dpi_[k * NX]; }
  } view{*this};
  riccatiSolveLanes<Lane2, NX, NU>(view, N_);
  CoreT& ca = *c_[0];
  CoreT& cb = *c_[1];
  for (int k = 0; k <= N_; ++k) split(&dx_[k * NX], NX, write, ca.dx_[k].data(), cb.dx_[k].data());
  for (int k = 0; k < N_; ++k) {
    split(&du_[k * NU], NU, write, ca.du_[k].data(), cb.du_[k].data());
    split(&dpi_[k * NX], NX, write, ca.dpi_[k].data(), cb.dpi_[k].data());
  }
}

template <int NX, int NU>
void CorePair<NX, NU>::iterate(const OcpQp& qp, OcpQpSolution& sol, bool warm,
                               const OcpQpSettings& set, SolveInfo info[2]) {
  using AF = typename CoreT::AfterFactor;
  typename CoreT::Run run[2];
  bool active[2] = {true, true};
  for (int l = 0; l < 2; ++l) c_[l]->begin(qp, sol, warm, set, run[l]);
  loadVectors();
  // Both in lockstep while neither has stopped: every phase of one iteration as
  // Core::iterateFrom runs it, per core, around the recursions of both at once.
  // tested[l]: lane l has passed this iteration's stop test (its residuals are current).
  bool tested[2] = {false, false};
  while (true) {
    stageResiduals();
    for (int l = 0; l < 2; ++l) {
      active[l] = !c_[l]->stopped(qp, set, run[l], true);
      tested[l] = active[l];
      if (!active[l]) break;
    }
    if (!active[0] || !active[1]) break;
    // factorizeRegularised: the stronger regularisation only for a core whose factor failed
    // (the other's lane repeats its own factorisation, bit for bit).
    bool ok[2];
    for (int l = 0; l < 2; ++l) c_[l]->reduceRows(set.reg);
    factor(ok);
    if (!ok[0] || !ok[1]) {
      bool ok2[2];
      for (int l = 0; l < 2; ++l)
        if (!ok[l]) c_[l]->reduceRows(std::max(1e-8, 1e3 * set.reg));
      factor(ok2);
      for (int l = 0; l < 2; ++l) ok[l] = ok[l] || ok2[l];
    }
    bool stepping[2];
    for (int l = 0; l < 2; ++l) {
      const AF a = c_[l]->afterFactor(ok[l], run[l]);
      stepping[l] = a == AF::Step;
      if (a == AF::Stop) active[l] = false;  // a Retry lane starts its next iteration over
    }
    if (stepping[0] || stepping[1]) {
      // predictorCorrector: both lanes' affine steps at once, then both corrector steps.
      typename CoreT::StepLength len[2];
      bool correct[2] = {false, false};
      for (int l = 0; l < 2; ++l)
        if (stepping[l]) {
          c_[l]->predictorRhs();
          c_[l]->reducedGradients();
        }
      solve(stepping);
      for (int l = 0; l < 2; ++l)
        if (stepping[l]) {
          c_[l]->boundRowsStep();
          len[l] = c_[l]->affineLength();
          correct[l] = c_[l]->npairs_ > 0;
          if (correct[l]) {
            c_[l]->correctorRhs(len[l].alpha, set);
            c_[l]->reducedGradients();
          }
        }
      if (correct[0] || correct[1]) {
        solve(correct);
        for (int l = 0; l < 2; ++l)
          if (correct[l]) {
            c_[l]->boundRowsStep();
            len[l] = c_[l]->correctedLength(set, run[l].adaptive_tau);
          }
      }
      for (int l = 0; l < 2; ++l)
        if (stepping[l] && !c_[l]->endIteration(set, len[l], run[l])) active[l] = false;
    }
    tested[0] = tested[1] = false;
    if (!active[0] || !active[1]) break;
  }
  // A stopped core is done; the other (if any) goes on alone, from where it is.
  for (int l = 0; l < 2; ++l)
    if (active[l]) c_[l]->iterateFrom(qp, set, run[l], tested[l]);
  for (int l = 0; l < 2; ++l) info[l] = c_[l]->finish(qp, sol, set, run[l]);
}

std::unique_ptr<PairBase> makePair(CoreBase& a, CoreBase& b) {
#define SLUNG_TRY_PAIR(NX, NU)                                                  \
  if (auto* ca = dynamic_cast<Core<NX, NU>*>(&a)) {                             \
    if (auto* cb = dynamic_cast<Core<NX, NU>*>(&b))                            \
      return std::make_unique<CorePair<NX, NU>>(*ca, *cb);                       \
    return nullptr;                                                             \
  }
  SLUNG_QP_PAIR_SIZES(SLUNG_TRY_PAIR)
#undef SLUNG_TRY_PAIR
  return nullptr;
}

#define SLUNG_INSTANTIATE(NX, NU) template class CorePair<NX, NU>;
SLUNG_QP_PAIR_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
