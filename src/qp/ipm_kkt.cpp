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
  // Every row's arithmetic in flat loops over the hard and the soft rows, two consecutive rows
  // at a time in the lanes of a SIMD register (forLanePairs), then its diagonal into the stage
  // Hessians (in the rows' order, hard before soft, as in each stage).
  // The row arrays as restrict pointers, here and in the other per-row loops: a store to one
  // would otherwise make the compiler reload every other array's address.
  const int nr = nrows_, nh = nhard_, ns = nsoft_;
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
  forLanePairs(nr, [&](auto z, int i) {
    using T = decltype(z);
    const auto ld = [](const double* p) { return loadLanes<T>(p); };
    // Reciprocals once per factorisation: step() (twice per iteration) only multiplies.
    const T itl = ld(ml + i) / ld(tl + i), itu = ld(mu + i) / ld(tu + i);
    storeLanes(itlp + i, itl);
    storeLanes(itup + i, itu);
    const T wl = ld(laml + i) * itl, wu = ld(lamu + i) * itu;
    storeLanes(Wl + i, wl);
    storeLanes(Wu + i, wu);
    storeLanes(hrow + i, wl + wu);
  });
  forLanePairs(ns, [&](auto z, int si) {
    using T = decltype(z);
    const auto ld = [](const double* p) { return loadLanes<T>(p); };
    // Eliminate the slacks: [W, ±W; ±W, Z + W + lam_s/s] → W − W²/c = W·(Z + lam_s/s)/c,
    // c = Z + W + lam_s/s; the product form avoids cancellation when W ≫ Z (active row).
    const int i = nh + si;
    const T one(1.0);
    const T il = one / ld(sl + si), iu = one / ld(su + si);
    storeLanes(isl + si, il);
    storeLanes(isu + si, iu);
    const T wl = ld(Wl + i), wu = ld(Wu + i);
    const T el = ld(Zl + si) + ld(lamsl + si) * il;
    const T eu = ld(Zu + si) + ld(lamsu + si) * iu;
    const T c1 = el + wl, c2 = eu + wu;
    storeLanes(cl + si, c1);
    storeLanes(cu + si, c2);
    const T ic1 = one / c1, ic2 = one / c2;
    storeLanes(icl + si, ic1);
    storeLanes(icu + si, ic2);
    storeLanes(hrow + i, wl * el * ic1 + wu * eu * ic2);
  });
  for (int k = 0; k <= N_; ++k) {
    dQ_[k].setZero();
    if (k < N_) dR_[k].setConstant(reg);
  }
  double* const* at = at_h_.data();
  for (int i = 0; i < nr; ++i) *at[i] += hrow[i];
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
    if constexpr (kBlockedStage<NX, NU>) {
      gemm<NX, NX, NU>(isa_, P_[k + 1].data(), Bk.data(), PB_.data());
    } else {
      PB_.noalias() = mul(P_[k + 1], Bk);
    }
    Rb_ = R(qp, k);
    Rb_.diagonal() += dR_[k];
    if constexpr (kBlockedStage<NX, NU>) {
      for (int j = 0; j < NU; ++j)
        gemvT<NX, NU, true>(isa_, Bk.data(), PB_.col(j).data(), Rb_.col(j).data(),
                            Rb_.col(j).data());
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
    // (the register-blocked kernels' form): with Aᵀ and Sᵀ (copied by load()) S̄ᵀ = Sᵀ + Aᵀ(PB)
    // and Aᵀ(PA) need no dot products, and Ls, K are kept transposed (NX-long columns). No
    // A + BK: riccatiSolve's blocked path uses A, B and Kᵀ, as many products per stage, and
    // the factorisation saves the NX²·NU product.
    const auto Ak = A(qp, k);
    const auto& Lk = L_[k];
    gemm<NX, NX, NX>(isa_, P_[k + 1].data(), Ak.data(), PA_.data());
    const MXX& At = At_[k];
    MXU LsT;
    gemmAdd<NX, NX, NU>(isa_, At.data(), PB_.data(), St_[k].data(), LsT.data());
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
      symmLowerUpdate<NX, NX, NU>(isa_, At.data(), PA_.data(), LsT.data(), Q(qp, k).data(),
                                  Pk.data());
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
  // g = r_d + Cᵀ T⁻¹(r_c + Λ r_p), with the slacks eliminated: flat loops over the rows, two
  // at a time (forLanePairs), then each row's g into its stage's gradient.
  const int nh = nhard_, ns = nsoft_;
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
  forLanePairs(nh, [&](auto z, int i) {
    using T = decltype(z);
    const auto ld = [](const double* p) { return loadLanes<T>(p); };
    const T rl = (ld(rcl + i) + ld(laml + i) * ld(rpl + i)) * ld(itl + i);
    const T rr = (ld(rcu + i) + ld(lamu + i) * ld(rpu + i)) * ld(itu + i);
    storeLanes(grow + i, rl - rr);
  });
  forLanePairs(ns, [&](auto z, int si) {
    using T = decltype(z);
    const auto ld = [](const double* p) { return loadLanes<T>(p); };
    const int i = nh + si;
    const T rl = (ld(rcl + i) + ld(laml + i) * ld(rpl + i)) * ld(itl + i);
    const T rr = (ld(rcu + i) + ld(lamu + i) * ld(rpu + i)) * ld(itu + i);
    const T al = ld(rsl + si) + ld(rcsl + si) * ld(isl + si);
    const T au = ld(rsu + si) + ld(rcsu + si) * ld(isu + si);
    storeLanes(gsl + si, al + rl);
    storeLanes(gsu + si, au + rr);
    // rl − W·(al + rl)/c = (rl·(c − W) − W·al)/c, again without cancellation.
    const T wl = ld(Wl + i), wu = ld(Wu + i);
    storeLanes(grow + i, ((ld(cl + si) - wl) * rl - wl * al) * ld(icl + si) -
                             ((ld(cu + si) - wu) * rr - wu * au) * ld(icu + si));
  });
  for (int k = 0; k <= N_; ++k) {
    if (k < N_) gu_[k] = ru_[k];
    if (k > 0) gx_[k] = rx_[k];
  }
  double* const* at = at_g_.data();
  for (int i = 0; i < nrows_; ++i) *at[i] += grow[i];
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
      gemv<NX, NX, false>(isa_, P_[k + 1].data(), rdyn_[k].data(), nullptr, w_.data());
      w_ += p_[k + 1];
      gemvT<NX, NU, true>(isa_, B(qp, k).data(), w_.data(), gu_[k].data(), rb_.data());
      kff_[k] = -rb_;
      lowerSolve(L_[k], kff_[k], nu_);
      upperSolve(L_[k], kff_[k], nu_);
      if (k > 0) {
        gemv<NX, NX, true>(isa_, At_[k].data(), w_.data(), gx_[k].data(), p_[k].data());
        gemv<NX, NU, true>(isa_, KT_[k].data(), rb_.data(), p_[k].data(), p_[k].data());
      }
    }
    dx_[0].setZero();
    for (int k = 0; k < N_; ++k) {
      gemvT<NX, NU, true>(isa_, KT_[k].data(), dx_[k].data(), kff_[k].data(), du_[k].data());
      gemv<NX, NX, true>(isa_, A(qp, k).data(), dx_[k].data(), rdyn_[k].data(), dx_[k + 1].data());
      gemv<NX, NU, true>(isa_, B(qp, k).data(), du_[k].data(), dx_[k + 1].data(),
                         dx_[k + 1].data());
      gemv<NX, NX, true>(isa_, P_[k + 1].data(), dx_[k + 1].data(), p_[k + 1].data(),
                         dpi_[k].data());
    }
  }
}

template <int NX, int NU>
void Core<NX, NU>::boundRowsStep() {
  // The eliminated slacks and multipliers of every bound row, from du_, dx_: flat loops over the
  // hard and the soft rows, two rows at a time (forLanePairs).
  const int nh = nhard_, ns = nsoft_;
  double* const* at = at_d_.data();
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
  // The multiplier of the tighter side (larger W = lam/t) from the reduced stationarity the
  // Riccati step satisfied, dlam_l − dlam_u = −(h·dv + g), the other from its complementarity
  // (the same step in exact arithmetic): dividing by a tiny t would amplify round-off into the
  // stationarity residual and stall the last iterations. Both candidates are computed and one
  // is selected, without a branch: which side is tighter changes from row to row.
  const auto multipliers = [&](auto dv, auto dt1, auto dt2, int i) {
    using T = decltype(dv);
    const auto ld = [](const double* p) { return loadLanes<T>(p); };
    storeLanes(dtl + i, dt1);
    storeLanes(dtu + i, dt2);
    const T net = -(ld(hrow + i) * dv + ld(grow + i));
    const T from_l = -(ld(rcl + i) + ld(laml + i) * dt1) * ld(itl + i);
    const T from_u = -(ld(rcu + i) + ld(lamu + i) * dt2) * ld(itu + i);
    const T l_from_u = ld(ml + i) * (from_u + net);
    const T u_from_l = ld(mu + i) * (from_l - net);
    const T wl = ld(Wl + i), wu = ld(Wu + i);
    storeLanes(dlaml + i, selectGe(wu, wl, from_l, l_from_u));
    storeLanes(dlamu + i, selectGe(wu, wl, u_from_l, from_u));
  };
  forLanePairs(nh, [&](auto z, int i) {
    using T = decltype(z);
    const auto ld = [](const double* p) { return loadLanes<T>(p); };
    const T dv = gatherLanes<T>(at + i);
    multipliers(dv, ld(ml + i) * (dv + ld(rpl + i)),
                ld(mu + i) * (-dv + ld(rpu + i)), i);
  });
  forLanePairs(ns, [&](auto z, int si) {
    using T = decltype(z);
    const auto ld = [](const double* p) { return loadLanes<T>(p); };
    const int i = nh + si;
    const T dv = gatherLanes<T>(at + i);
    const T ds1 = -(ld(gsl + si) + ld(Wl + i) * dv) * ld(icl + si);
    const T ds2 = -(ld(gsu + si) - ld(Wu + i) * dv) * ld(icu + si);
    storeLanes(dsl + si, ds1);
    storeLanes(dsu + si, ds2);
    multipliers(dv, ld(ml + i) * (dv + ds1 + ld(rpl + i)),
                ld(mu + i) * (-dv + ds2 + ld(rpu + i)), i);
    // The slack multipliers from the linearised slack stationarity Z·s + z − lam − lam_s
    // rather than from lam_s·s (same step in exact arithmetic): on a degenerate soft row
    // (t, s → 0 together) dividing by s amplifies round-off into that residual.
    storeLanes(dlamsl + si, ld(rsl + si) + ld(Zl + si) * ds1 - ld(dlaml + i));
    storeLanes(dlamsu + si, ld(rsu + si) + ld(Zu + si) * ds2 - ld(dlamu + i));
  });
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
