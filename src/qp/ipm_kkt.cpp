// The KKT system of one IPM iteration: the bound rows reduced into the stage Hessians, their
// Riccati factorisation, and the Newton step for a complementarity right-hand side.
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"
#include "ipm_lanes.hpp"

namespace slung::qp::detail {

template <int NX, int NU>
bool Core<NX, NU>::factorize(const OcpQp& qp, double reg) {
  reduceRows(reg);
  return riccatiFactor(qp);
}

template <int NX, int NU>
void Core<NX, NU>::reduceRows(double reg) {
  // The row arrays as restrict pointers, here and in the other per-row loops: the stores to one
  // would otherwise make the compiler reload every other array's address and keep each row's
  // loads behind the previous row's stores.
  const double* SLUNG_RESTRICT ml = ml_.data();
  const double* SLUNG_RESTRICT mu = mu_.data();
  const double* SLUNG_RESTRICT tl = t_l_.data();
  const double* SLUNG_RESTRICT tu = t_u_.data();
  const double* SLUNG_RESTRICT laml = lam_l_.data();
  const double* SLUNG_RESTRICT lamu = lam_u_.data();
  const double* SLUNG_RESTRICT sl = s_l_.data();
  const double* SLUNG_RESTRICT su = s_u_.data();
  const double* SLUNG_RESTRICT lamsl = lam_sl_.data();
  const double* SLUNG_RESTRICT lamsu = lam_su_.data();
  const double* SLUNG_RESTRICT Zl = Zl_.data();
  const double* SLUNG_RESTRICT Zu = Zu_.data();
  double* SLUNG_RESTRICT itlp = itl_.data();
  double* SLUNG_RESTRICT itup = itu_.data();
  double* SLUNG_RESTRICT Wl = Wl_.data();
  double* SLUNG_RESTRICT Wu = Wu_.data();
  double* SLUNG_RESTRICT isl = isl_.data();
  double* SLUNG_RESTRICT isu = isu_.data();
  double* SLUNG_RESTRICT cl = cl_.data();
  double* SLUNG_RESTRICT cu = cu_.data();
  double* SLUNG_RESTRICT icl = icl_.data();
  double* SLUNG_RESTRICT icu = icu_.data();
  double* SLUNG_RESTRICT hrow = hrow_.data();
  const int* comp = comp_.data();
  const char* isU = is_u_.data();
  const int* sidx = sidx_.data();
  for (int k = 0; k <= N_; ++k) {
    double* dq = dQ_[k].data();
    double* dr = k < N_ ? dR_[k].data() : nullptr;
    dQ_[k].setZero();
    if (k < N_) dR_[k].setConstant(reg);
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      // Reciprocals once per factorisation: step() (twice per iteration) only multiplies.
      const double itl = ml[i] / tl[i], itu = mu[i] / tu[i];
      itlp[i] = itl;
      itup[i] = itu;
      const double wl = laml[i] * itl, wu = lamu[i] * itu;
      Wl[i] = wl;
      Wu[i] = wu;
      double h = wl + wu;
      const int si = sidx[i];
      if (si >= 0) {
        // Eliminate the slacks: [W, ±W; ±W, Z + W + lam_s/s] → W − W²/c = W·(Z + lam_s/s)/c,
        // c = Z + W + lam_s/s; the product form avoids cancellation when W ≫ Z (active row).
        const double il = 1.0 / sl[si], iu = 1.0 / su[si];
        isl[si] = il;
        isu[si] = iu;
        const double el = Zl[si] + lamsl[si] * il, eu = Zu[si] + lamsu[si] * iu;
        const double c1 = el + wl, c2 = eu + wu;
        cl[si] = c1;
        cu[si] = c2;
        const double ic1 = 1.0 / c1, ic2 = 1.0 / c2;
        icl[si] = ic1;
        icu[si] = ic2;
        h = wl * el * ic1 + wu * eu * ic2;
      }
      hrow[i] = h;
      (isU[i] ? dr : dq)[comp[i]] += h;
    }
  }
}

template <int NX, int NU>
bool Core<NX, NU>::riccatiFactor(const OcpQp& qp) {
  if constexpr (kLaneStage<NX, NU>) {
    // The recursions a lane of CorePair runs, on this core's own buffers.
    struct View {
      Core& c;
      const OcpQp& qp;
      const double* A(int k) const { return c.A(qp, k).data(); }
      const double* B(int k) const { return c.B(qp, k).data(); }
      const double* Q(int k) const { return c.Q(qp, k).data(); }
      const double* S(int k) const { return c.S(qp, k).data(); }
      const double* R(int k) const { return c.R(qp, k).data(); }
      const double* dQ(int k) const { return c.dQ_[k].data(); }
      const double* dR(int k) const { return c.dR_[k].data(); }
      double* P(int k) const { return c.P_[k].data(); }
      double* L(int k) const { return c.L_[k].data(); }
      double* K(int k) const { return c.K_[k].data(); }
      double* Acl(int k) const { return c.Acl_[k].data(); }
    } view{*this, qp};
    return riccatiFactorLanes<double, NX, NU>(view, N_);
  }
  // Backward recursion on the reduced Hessians.
  P_[N_] = Q(qp, N_);
  P_[N_].diagonal() += dQ_[N_];
  for (int k = N_ - 1; k >= 0; --k) {
    const auto Ak = A(qp, k);
    const auto Bk = B(qp, k);
    if constexpr (kBlockedStage<NX, NU>) gemm<NX, NX, NU>(P_[k + 1].data(), Bk.data(), PB_.data());
    else PB_.noalias() = mul(P_[k + 1], Bk);
    Rb_ = R(qp, k);
    Rb_.diagonal() += dR_[k];
    if constexpr (kBlockedStage<NX, NU>) {
      for (int j = 0; j < NU; ++j)
        gemvT<NX, NU, true>(Bk.data(), PB_.col(j).data(), Rb_.col(j).data(), Rb_.col(j).data());
    } else {
      Rb_.noalias() += mul(Bk.transpose(), PB_);
    }
    if (!cholesky(Rb_, L_[k], nu_)) return false;
    if constexpr (kBlockedStage<NX, NU>) {
      factorStageBlocked(qp, k);
    } else {
      PA_.noalias() = mul(P_[k + 1], Ak);
      Sb_ = S(qp, k);
      Sb_.noalias() += mul(PB_.transpose(), Ak);  // Bᵀ P A (P symmetric)
      // Square-root form: Ls = L⁻¹S̄, P = Q̄ − LsᵀLs (symmetric by construction), K = −L⁻ᵀLs.
      lowerSolve(L_[k], Sb_, nu_);
      K_[k] = -Sb_;
      upperSolve(L_[k], K_[k], nu_);
      // Closed-loop A + BK: step()'s recursions then carry one matrix-vector product per stage
      // on their critical path instead of two dependent ones.
      Acl_[k] = Ak;
      Acl_[k].noalias() += mul(Bk, K_[k]);
      if (k > 0) {
        // P = Q̄ + Aᵀ(PA) − LsᵀLs on the lower triangle, mirrored: P is symmetric, so the upper
        // half would repeat the same dot products.
        const auto Qk = Q(qp, k);
        // Compile-time bounds where the sizes are fixed: the loops unroll.
        const int n = NX != Eigen::Dynamic ? NX : nx_, m = NU != Eigen::Dynamic ? NU : nu_;
        for (int j = 0; j < n; ++j) {
          for (int i = j; i < n; ++i) {
            double v = Qk(i, j);
            for (int r = 0; r < n; ++r) v += Ak(r, i) * PA_(r, j);
            for (int r = 0; r < m; ++r) v -= Sb_(r, i) * Sb_(r, j);
            P_[k](i, j) = v;
            P_[k](j, i) = v;
          }
          P_[k](j, j) += dQ_[k][j];
        }
      }
    }
  }
  return true;
}

template <int NX, int NU>
void Core<NX, NU>::factorStageBlocked(const OcpQp& qp, int k) {
  if constexpr (kBlockedStage<NX, NU>) {
    // The same recursion as the general path, with every product column-major × column-major
    // (the register-blocked kernels' form): Aᵀ is copied once per stage (and kept for the
    // solve's Aᵀw) so that S̄ᵀ = Sᵀ + Aᵀ(PB) and Aᵀ(PA) need no dot products, and Ls, K are kept
    // transposed (NX-long columns). No
    // A + BK: riccatiSolve's blocked path uses A, B and Kᵀ, as many products per stage, and
    // the factorisation saves the NX²·NU product.
    const auto Ak = A(qp, k);
    const auto& Lk = L_[k];
    gemm<NX, NX, NX>(P_[k + 1].data(), Ak.data(), PA_.data());
    MXX& At = At_[k];
    transposeSquare<NX>(Ak.data(), At.data());
    MXU LsT = S(qp, k).transpose();
    gemmAdd<NX, NX, NU>(At.data(), PB_.data(), LsT.data(), LsT.data());
    // Lsᵀ = S̄ᵀL⁻ᵀ and Kᵀ = −LsᵀL⁻¹ (Ls = L⁻¹S̄, K = −L⁻ᵀLs), column by column.
    for (int j = 0; j < NU; ++j) {
      for (int p = 0; p < j; ++p) LsT.col(j) -= Lk(j, p) * LsT.col(p);
      LsT.col(j) *= Lk(j, j);
    }
    MXU& KT = KT_[k];
    for (int j = NU - 1; j >= 0; --j) {
      KT.col(j) = -LsT.col(j);
      for (int p = j + 1; p < NU; ++p) KT.col(j) -= Lk(p, j) * KT.col(p);
      KT.col(j) *= Lk(j, j);
    }
    if (k == 0) K_[0] = KT.transpose();  // the output's K0; the solve reads Kᵀ
    if (k > 0) {
      // P = Q̄ + Aᵀ(PA) − LsᵀLs: the lower triangle by the kernel, mirrored.
      MXX& Pk = P_[k];
      symmLowerUpdate<NX, NX, NU>(At.data(), PA_.data(), LsT.data(), Q(qp, k).data(), Pk.data());
      for (int j = 0; j < NX; ++j) {
        Pk(j, j) += dQ_[k][j];
        for (int i = j + 1; i < NX; ++i) Pk(j, i) = Pk(i, j);
      }
    }
  }
}

template <int NX, int NU>
void Core<NX, NU>::step(const OcpQp& qp) {
  reducedGradients();
  riccatiSolve(qp);
  boundRowsStep();
}

template <int NX, int NU>
void Core<NX, NU>::reducedGradients() {
  // g = r_d + Cᵀ T⁻¹(r_c + Λ r_p), with the slacks eliminated.
  const double* SLUNG_RESTRICT rcl = rcl_.data();
  const double* SLUNG_RESTRICT rcu = rcu_.data();
  const double* SLUNG_RESTRICT laml = lam_l_.data();
  const double* SLUNG_RESTRICT lamu = lam_u_.data();
  const double* SLUNG_RESTRICT rpl = rpl_.data();
  const double* SLUNG_RESTRICT rpu = rpu_.data();
  const double* SLUNG_RESTRICT itl = itl_.data();
  const double* SLUNG_RESTRICT itu = itu_.data();
  const double* SLUNG_RESTRICT rsl = rsl_.data();
  const double* SLUNG_RESTRICT rsu = rsu_.data();
  const double* SLUNG_RESTRICT rcsl = rcsl_.data();
  const double* SLUNG_RESTRICT rcsu = rcsu_.data();
  const double* SLUNG_RESTRICT isl = isl_.data();
  const double* SLUNG_RESTRICT isu = isu_.data();
  const double* SLUNG_RESTRICT cl = cl_.data();
  const double* SLUNG_RESTRICT cu = cu_.data();
  const double* SLUNG_RESTRICT icl = icl_.data();
  const double* SLUNG_RESTRICT icu = icu_.data();
  const double* SLUNG_RESTRICT Wl = Wl_.data();
  const double* SLUNG_RESTRICT Wu = Wu_.data();
  double* SLUNG_RESTRICT gsl = gsl_.data();
  double* SLUNG_RESTRICT gsu = gsu_.data();
  double* SLUNG_RESTRICT grow = grow_.data();
  const int* comp = comp_.data();
  const char* isU = is_u_.data();
  const int* sidx = sidx_.data();
  for (int k = 0; k <= N_; ++k) {
    if (k < N_) gu_[k] = ru_[k];
    if (k > 0) gx_[k] = rx_[k];
    double* gu = k < N_ ? gu_[k].data() : nullptr;
    double* gx = gx_[k].data();
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const double rl = (rcl[i] + laml[i] * rpl[i]) * itl[i];
      const double rr = (rcu[i] + lamu[i] * rpu[i]) * itu[i];
      double g = rl - rr;
      const int si = sidx[i];
      if (si >= 0) {
        const double al = rsl[si] + rcsl[si] * isl[si], au = rsu[si] + rcsu[si] * isu[si];
        gsl[si] = al + rl;
        gsu[si] = au + rr;
        // rl − W·(al + rl)/c = (rl·(c − W) − W·al)/c, again without cancellation.
        g = ((cl[si] - Wl[i]) * rl - Wl[i] * al) * icl[si] -
            ((cu[si] - Wu[i]) * rr - Wu[i] * au) * icu[si];
      }
      grow[i] = g;
      (isU[i] ? gu : gx)[comp[i]] += g;
    }
  }
}

template <int NX, int NU>
void Core<NX, NU>::riccatiSolve(const OcpQp& qp) {
  if constexpr (kBlockedStage<NX, NU>) {
    riccatiSolveBlocked(qp);
    return;
  }
  if constexpr (kLaneStage<NX, NU>) {
    struct View {
      Core& c;
      const OcpQp& qp;
      const double* B(int k) const { return c.B(qp, k).data(); }
      const double* P(int k) const { return c.P_[k].data(); }
      const double* L(int k) const { return c.L_[k].data(); }
      const double* K(int k) const { return c.K_[k].data(); }
      const double* Acl(int k) const { return c.Acl_[k].data(); }
      const double* gx(int k) const { return c.gx_[k].data(); }
      const double* gu(int k) const { return c.gu_[k].data(); }
      const double* rdyn(int k) const { return c.rdyn_[k].data(); }
      double* p(int k) const { return c.p_[k].data(); }
      double* kff(int k) const { return c.kff_[k].data(); }
      double* du(int k) const { return c.du_[k].data(); }
      double* dx(int k) const { return c.dx_[k].data(); }
      double* dpi(int k) const { return c.dpi_[k].data(); }
    } view{*this, qp};
    riccatiSolveLanes<double, NX, NU>(view, N_);
    return;
  }
  // Backward pass for the linear terms.
  p_[N_] = gx_[N_];
  for (int k = N_ - 1; k >= 0; --k) {
    w_.noalias() = mul(P_[k + 1], rdyn_[k]);
    w_ += p_[k + 1];
    rb_ = gu_[k];
    rb_.noalias() += mul(B(qp, k).transpose(), w_);
    kff_[k] = -rb_;
    lowerSolve(L_[k], kff_[k], nu_);
    upperSolve(L_[k], kff_[k], nu_);
    if (k > 0) {
      // gx + Aᵀw + Kᵀ(gu + Bᵀw) = gx + Kᵀgu + (A + BK)ᵀw.
      p_[k] = gx_[k];
      p_[k].noalias() += mul(K_[k].transpose(), gu_[k]);
      p_[k].noalias() += mul(Acl_[k].transpose(), w_);
    }
  }
  // Forward pass: dx' = rdyn + A dx + B(kff + K dx) = rdyn + B kff + (A + BK) dx.
  dx_[0].setZero();
  for (int k = 0; k < N_; ++k) {
    du_[k] = kff_[k];
    du_[k].noalias() += mul(K_[k], dx_[k]);
    dx_[k + 1] = rdyn_[k];
    dx_[k + 1].noalias() += mul(B(qp, k), kff_[k]);
    dx_[k + 1].noalias() += mul(Acl_[k], dx_[k]);
    dpi_[k] = p_[k + 1];
    dpi_[k].noalias() += mul(P_[k + 1], dx_[k + 1]);
  }
}

template <int NX, int NU>
void Core<NX, NU>::riccatiSolveBlocked(const OcpQp& qp) {
  if constexpr (kBlockedStage<NX, NU>) {
    // The general path's recursions without A + BK: gx + Kᵀgu + (A + BK)ᵀw = gx + Aᵀw + Kᵀrb
    // with rb = gu + Bᵀw, and dx' = rdyn + A dx + B du. P·rdyn is off the recursion's chain
    // (p_{k+1} is added after it).
    p_[N_] = gx_[N_];
    for (int k = N_ - 1; k >= 0; --k) {
      gemv<NX, NX, false>(P_[k + 1].data(), rdyn_[k].data(), nullptr, w_.data());
      w_ += p_[k + 1];
      gemvT<NX, NU, true>(B(qp, k).data(), w_.data(), gu_[k].data(), rb_.data());
      kff_[k] = -rb_;
      lowerSolve(L_[k], kff_[k], nu_);
      upperSolve(L_[k], kff_[k], nu_);
      if (k > 0) {
        gemv<NX, NX, true>(At_[k].data(), w_.data(), gx_[k].data(), p_[k].data());
        gemv<NX, NU, true>(KT_[k].data(), rb_.data(), p_[k].data(), p_[k].data());
      }
    }
    dx_[0].setZero();
    for (int k = 0; k < N_; ++k) {
      gemvT<NX, NU, true>(KT_[k].data(), dx_[k].data(), kff_[k].data(), du_[k].data());
      gemv<NX, NX, true>(A(qp, k).data(), dx_[k].data(), rdyn_[k].data(), dx_[k + 1].data());
      gemv<NX, NU, true>(B(qp, k).data(), du_[k].data(), dx_[k + 1].data(), dx_[k + 1].data());
      gemv<NX, NX, true>(P_[k + 1].data(), dx_[k + 1].data(), p_[k + 1].data(), dpi_[k].data());
    }
  }
}

template <int NX, int NU>
void Core<NX, NU>::boundRowsStep() {
  // The eliminated slacks and multipliers of every bound row, from du_, dx_.
  const double* SLUNG_RESTRICT ml = ml_.data();
  const double* SLUNG_RESTRICT mu = mu_.data();
  const double* SLUNG_RESTRICT rpl = rpl_.data();
  const double* SLUNG_RESTRICT rpu = rpu_.data();
  const double* SLUNG_RESTRICT rcl = rcl_.data();
  const double* SLUNG_RESTRICT rcu = rcu_.data();
  const double* SLUNG_RESTRICT laml = lam_l_.data();
  const double* SLUNG_RESTRICT lamu = lam_u_.data();
  const double* SLUNG_RESTRICT itl = itl_.data();
  const double* SLUNG_RESTRICT itu = itu_.data();
  const double* SLUNG_RESTRICT Wl = Wl_.data();
  const double* SLUNG_RESTRICT Wu = Wu_.data();
  const double* SLUNG_RESTRICT hrow = hrow_.data();
  const double* SLUNG_RESTRICT grow = grow_.data();
  const double* SLUNG_RESTRICT gsl = gsl_.data();
  const double* SLUNG_RESTRICT gsu = gsu_.data();
  const double* SLUNG_RESTRICT icl = icl_.data();
  const double* SLUNG_RESTRICT icu = icu_.data();
  const double* SLUNG_RESTRICT rsl = rsl_.data();
  const double* SLUNG_RESTRICT rsu = rsu_.data();
  const double* SLUNG_RESTRICT Zl = Zl_.data();
  const double* SLUNG_RESTRICT Zu = Zu_.data();
  double* SLUNG_RESTRICT dtl = dt_l_.data();
  double* SLUNG_RESTRICT dtu = dt_u_.data();
  double* SLUNG_RESTRICT dlaml = dlam_l_.data();
  double* SLUNG_RESTRICT dlamu = dlam_u_.data();
  double* SLUNG_RESTRICT dsl = ds_l_.data();
  double* SLUNG_RESTRICT dsu = ds_u_.data();
  double* SLUNG_RESTRICT dlamsl = dlam_sl_.data();
  double* SLUNG_RESTRICT dlamsu = dlam_su_.data();
  const int* comp = comp_.data();
  const char* isU = is_u_.data();
  const int* sidx = sidx_.data();
  for (int k = 0; k <= N_; ++k) {
    const double* du = k < N_ ? du_[k].data() : nullptr;
    const double* dx = dx_[k].data();
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const double dv = (isU[i] ? du : dx)[comp[i]];
      const int si = sidx[i];
      double ds1 = 0.0, ds2 = 0.0;
      if (si >= 0) {
        ds1 = dsl[si] = -(gsl[si] + Wl[i] * dv) * icl[si];
        ds2 = dsu[si] = -(gsu[si] - Wu[i] * dv) * icu[si];
      }
      const double dt1 = ml[i] * (dv + ds1 + rpl[i]);
      const double dt2 = mu[i] * (-dv + ds2 + rpu[i]);
      dtl[i] = dt1;
      dtu[i] = dt2;
      // The multiplier of the tighter side (larger W = lam/t) from the reduced stationarity the
      // Riccati step satisfied, dlam_l − dlam_u = −(h·dv + g), the other from its complementarity
      // (the same step in exact arithmetic): dividing by a tiny t would amplify round-off into
      // the stationarity residual and stall the last iterations. Both candidates are computed
      // and one is selected: which side is tighter changes from row to row and iteration to
      // iteration, a branch no predictor learns.
      const double net = -(hrow[i] * dv + grow[i]);
      const double from_l = -(rcl[i] + laml[i] * dt1) * itl[i];
      const double from_u = -(rcu[i] + lamu[i] * dt2) * itu[i];
      const bool upper = Wu[i] >= Wl[i];
      const double dl = upper ? from_l : ml[i] * (from_u + net);
      const double dup = upper ? mu[i] * (from_l - net) : from_u;
      dlaml[i] = dl;
      dlamu[i] = dup;
      if (si >= 0) {
        // The slack multipliers from the linearised slack stationarity Z·s + z − lam − lam_s
        // rather than from lam_s·s (same step in exact arithmetic): on a degenerate soft row
        // (t, s → 0 together) dividing by s amplifies round-off into that residual.
        dlamsl[si] = rsl[si] + Zl[si] * ds1 - dl;
        dlamsu[si] = rsu[si] + Zu[si] * ds2 - dup;
      }
    }
  }
}

#define SLUNG_INSTANTIATE(NX, NU)                                   \
  template bool Core<NX, NU>::factorize(const OcpQp&, double); \
  template void Core<NX, NU>::step(const OcpQp&);
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE
// The parts of a step CorePair (ipm_pair.cpp) runs per core around its two-lane recursions.
#define SLUNG_INSTANTIATE(NX, NU)                         \
  template void Core<NX, NU>::reduceRows(double);         \
  template void Core<NX, NU>::reducedGradients();         \
  template void Core<NX, NU>::boundRowsStep();
SLUNG_QP_PAIR_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
