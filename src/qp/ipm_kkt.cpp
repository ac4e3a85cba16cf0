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
  for (int k = 0; k <= N_; ++k) {
    dQ_[k].setZero();
    if (k < N_) dR_[k].setConstant(reg);
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      // Reciprocals once per factorisation: step() (twice per iteration) only multiplies.
      const double itl = ml_[i] / t_l_[i], itu = mu_[i] / t_u_[i];
      itl_[i] = itl;
      itu_[i] = itu;
      const double wl = lam_l_[i] * itl, wu = lam_u_[i] * itu;
      Wl_[i] = wl;
      Wu_[i] = wu;
      double h = wl + wu;
      const int si = sidx_[i];
      if (si >= 0) {
        // Eliminate the slacks: [W, ±W; ±W, Z + W + lam_s/s] → W − W²/c = W·(Z + lam_s/s)/c,
        // c = Z + W + lam_s/s; the product form avoids cancellation when W ≫ Z (active row).
        isl_[si] = 1.0 / s_l_[si];
        isu_[si] = 1.0 / s_u_[si];
        const double el = Zl_[si] + lam_sl_[si] * isl_[si], eu = Zu_[si] + lam_su_[si] * isu_[si];
        cl_[si] = el + wl;
        cu_[si] = eu + wu;
        icl_[si] = 1.0 / cl_[si];
        icu_[si] = 1.0 / cu_[si];
        h = wl * el * icl_[si] + wu * eu * icu_[si];
      }
      hrow_[i] = h;
      (is_u_[i] ? dR_[k][comp_[i]] : dQ_[k][comp_[i]]) += h;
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
  for (int k = 0; k <= N_; ++k) {
    if (k < N_) gu_[k] = ru_[k];
    if (k > 0) gx_[k] = rx_[k];
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const double rl = (rcl_[i] + lam_l_[i] * rpl_[i]) * itl_[i];
      const double rr = (rcu_[i] + lam_u_[i] * rpu_[i]) * itu_[i];
      double g = rl - rr;
      const int si = sidx_[i];
      if (si >= 0) {
        const double al = rsl_[si] + rcsl_[si] * isl_[si], au = rsu_[si] + rcsu_[si] * isu_[si];
        gsl_[si] = al + rl;
        gsu_[si] = au + rr;
        // rl − W·(al + rl)/c = (rl·(c − W) − W·al)/c, again without cancellation.
        g = ((cl_[si] - Wl_[i]) * rl - Wl_[i] * al) * icl_[si] -
            ((cu_[si] - Wu_[i]) * rr - Wu_[i] * au) * icu_[si];
      }
      grow_[i] = g;
      (is_u_[i] ? gu_[k][comp_[i]] : gx_[k][comp_[i]]) += g;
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
  for (int k = 0; k <= N_; ++k) {
    for (int i = off_[k]; i < off_[k + 1]; ++i) {
      const double dv = is_u_[i] ? du_[k][comp_[i]] : dx_[k][comp_[i]];
      const int si = sidx_[i];
      double dsl = 0.0, dsu = 0.0;
      if (si >= 0) {
        dsl = ds_l_[si] = -(gsl_[si] + Wl_[i] * dv) * icl_[si];
        dsu = ds_u_[si] = -(gsu_[si] - Wu_[i] * dv) * icu_[si];
      }
      dt_l_[i] = ml_[i] * (dv + dsl + rpl_[i]);
      dt_u_[i] = mu_[i] * (-dv + dsu + rpu_[i]);
      // The multiplier of the tighter side (larger W = lam/t) from the reduced stationarity the
      // Riccati step satisfied, dlam_l − dlam_u = −(h·dv + g), the other from its complementarity
      // (the same step in exact arithmetic): dividing by a tiny t would amplify round-off into
      // the stationarity residual and stall the last iterations.
      const double net = -(hrow_[i] * dv + grow_[i]);
      if (Wu_[i] >= Wl_[i]) {
        dlam_l_[i] = -(rcl_[i] + lam_l_[i] * dt_l_[i]) * itl_[i];
        dlam_u_[i] = mu_[i] * (dlam_l_[i] - net);
      } else {
        dlam_u_[i] = -(rcu_[i] + lam_u_[i] * dt_u_[i]) * itu_[i];
        dlam_l_[i] = ml_[i] * (dlam_u_[i] + net);
      }
      if (si >= 0) {
        // The slack multipliers from the linearised slack stationarity Z·s + z − lam − lam_s
        // rather than from lam_s·s (same step in exact arithmetic): on a degenerate soft row
        // (t, s → 0 together) dividing by s amplifies round-off into that residual.
        dlam_sl_[si] = rsl_[si] + Zl_[si] * dsl - dlam_l_[i];
        dlam_su_[si] = rsu_[si] + Zu_[si] * dsu - dlam_u_[i];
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
