// Loading the data into an IPM core: the slice gathered into owned buffers, the NaN checks and
// the bound rows of the slice with their soft-bound weights.
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"

#include <cmath>

namespace slung::qp::detail {
namespace {

// out[i] = M(at[i]) over the column-major storage: at lists a block's entries in the block's
// own column-major order (Core's constructor).
void gather(const double* m, const std::vector<int>& at, double* out) {
  const std::size_t n = at.size();
  for (std::size_t i = 0; i < n; ++i) out[i] = m[at[i]];
}

bool badIndex(const Eigen::VectorXi& idx, int n) {
  return idx.size() > 0 && (idx.minCoeff() < 0 || idx.maxCoeff() >= n);
}

}  // namespace

template <int NX, int NU>
Load Core<NX, NU>::load(const OcpQp& qp, bool matrices) {
  if (std::isnan(qp.constant)) return Load::Nan;
  if (!full_) gatherSlice(qp, matrices);
  if (x0v(qp).hasNaN()) return Load::Nan;
  if (rows_known_) {
    bool changed = false;
    const Load l = loadRowValues(qp, matrices, changed);
    if (!changed) {
      if (l == Load::Ok || l == Load::Infeasible) transposeMatrices(qp, matrices);
      return l;
    }
  }
  rows_known_ = false;  // until this load has laid out every row
  npairs_ = 0;
  RowCursor c;
  // Stage by stage, so the first bad stage decides between invalid and nan.
  for (int k = 0; k <= N_; ++k) {
    if (stageHasNaN(qp, k, matrices)) return Load::Nan;
    if (const Load l = loadStageRows(qp, k, c); l != Load::Ok) return l;
  }
  off_[N_ + 1] = c.row;
  soff_[N_ + 1] = c.srow;
  nhard_ = c.row;
  nsoft_ = c.srow;
  nrows_ = nhard_ + nsoft_;
  // The soft rows were put after the most hard rows there can be; close the gap (a slice holds
  // only its own rows).
  if (nhard_ < hcap_) {
    for (int si = 0; si < nsoft_; ++si) {
      const int from = hcap_ + si, to = nhard_ + si;
      comp_[to] = comp_[from];
      is_u_[to] = is_u_[from];
      sidx_[to] = sidx_[from];
      src_[to] = src_[from];
      lb_[to] = lb_[from];
      ub_[to] = ub_[from];
      ml_[to] = ml_[from];
      mu_[to] = mu_[from];
    }
  }
  for (int k = 0; k <= N_; ++k) {
    forStageRows(k, [&](int i) {
      const int j = comp_[i];
      const bool u = is_u_[i] != 0;
      at_v_[i] = u ? &u_[k][j] : &x_[k][j];
      at_r_[i] = u ? &ru_[k][j] : &rx_[k][j];
      at_g_[i] = u ? &gu_[k][j] : &gx_[k][j];
      at_d_[i] = u ? &du_[k][j] : &dx_[k][j];
      at_h_[i] = u ? &dR_[k][j] : &dQ_[k][j];
    });
  }
  rows_known_ = true;
  transposeMatrices(qp, matrices);
  return c.infeasible ? Load::Infeasible : Load::Ok;
}

template <int NX, int NU>
void Core<NX, NU>::transposeMatrices(const OcpQp& qp, bool matrices) {
  if constexpr (kBlockedStage<NX, NU>) {
    // Aᵀ and Sᵀ for the blocked kernels, once per change of the matrices rather than once per
    // factorisation: the products S + Aᵀ(PB), Aᵀw, S·x and Sᵀu then run down columns.
    if (matrices) {
      for (int k = 0; k < N_; ++k) {
        transposeSquare<NX>(isa_, A(qp, k).data(), At_[k].data());
        St_[k] = S(qp, k).transpose();
      }
    }
  }
}

template <int NX, int NU>
Load Core<NX, NU>::loadRowValues(const OcpQp& qp, bool matrices, bool& changed) {
  // The full load's checks in the same order within each stage (its vectors, then its rows);
  // no index can be bad, as each equals one a good load accepted.
  const auto& d = qp.dims;
  const int* SLUNG_RESTRICT seen = idx_seen_.data();
  const int* SLUNG_RESTRICT row_of = row_of_.data();
  double* SLUNG_RESTRICT lb = lb_.data();
  double* SLUNG_RESTRICT ub = ub_.data();
  double* SLUNG_RESTRICT ml = ml_.data();
  double* SLUNG_RESTRICT mu = mu_.data();
  int p = 0, npairs = 0;
  bool infeasible = false;
  changed = false;
  const auto box = [&](const Eigen::VectorXi& idx, const Eigen::VectorXd& lo,
                       const Eigen::VectorXd& up, int count, const SoftBox* soft) {
    for (int j = 0; j < count; ++j, ++p) {
      if (idx[j] != seen[p]) {
        changed = true;
        return false;
      }
      int r = row_of[p];
      if (r == -1) continue;  // another slice's row
      const int si = soft ? -2 - r : -1;
      if (soft) r = nhard_ + si;
      const double l = lo[j], u = up[j];
      lb[r] = l;
      ub[r] = u;
      ml[r] = std::isfinite(l) ? 1.0 : 0.0;
      mu[r] = std::isfinite(u) ? 1.0 : 0.0;
      npairs += static_cast<int>(ml[r] + mu[r]);
      if (soft) {
        Zl_[si] = soft->Zl[j];
        Zu_[si] = soft->Zu[j];
        zl_[si] = soft->zl[j];
        zu_[si] = soft->zu[j];
        if (!std::isfinite(Zl_[si] + Zu_[si] + zl_[si] + zu_[si])) return false;
        npairs += 2;
      } else if (l > u) {
        infeasible = true;  // an empty box: no point can satisfy it
      }
      if (std::isnan(l) || std::isnan(u)) return false;
    }
    return true;
  };
  for (int k = 0; k <= N_; ++k) {
    if (stageHasNaN(qp, k, matrices)) return Load::Nan;
    const auto& s = qp.stage[k];
    const bool ok = box(s.bu.idx, s.bu.lower, s.bu.upper, d.nbu[k], nullptr) &&
                    box(s.bx.idx, s.bx.lower, s.bx.upper, d.nbx[k], nullptr) &&
                    box(s.su.idx, s.su.lower, s.su.upper, d.nsu[k], &s.su) &&
                    box(s.sx.idx, s.sx.lower, s.sx.upper, d.nsx[k], &s.sx);
    if (changed) return Load::Invalid;
    if (!ok) return Load::Nan;
  }
  npairs_ = npairs;
  return infeasible ? Load::Infeasible : Load::Ok;
}

template <int NX, int NU>
void Core<NX, NU>::gatherSlice(const OcpQp& qp, bool matrices) {
  gather(qp.x0.data(), xs_, gx0_.data());
  for (int k = 0; k <= N_; ++k) {
    const auto& s = qp.stage[k];
    if (matrices) gather(s.Q.data(), atXX_, &gQ_[k * nx_ * nx_]);
    gather(s.q.data(), xs_, &gq_[k * nx_]);
    if (k == N_) break;
    if (matrices) {
      gather(s.A.data(), atXX_, &gA_[k * nx_ * nx_]);
      gather(s.B.data(), atXU_, &gB_[k * nx_ * nu_]);
      gather(s.S.data(), atUX_, &gS_[k * nu_ * nx_]);
      gather(s.R.data(), atUU_, &gR_[k * nu_ * nu_]);
    }
    gather(s.b.data(), xs_, &gb_[k * nx_]);
    gather(s.r.data(), us_, &gr_[k * nu_]);
  }
}

template <int NX, int NU>
bool Core<NX, NU>::stageHasNaN(const OcpQp& qp, int k, bool matrices) const {
  if (k < N_ && (bv(qp, k).hasNaN() || rv(qp, k).hasNaN())) return true;
  if (qv(qp, k).hasNaN()) return true;
  if (!matrices) return false;
  if (k < N_ && (A(qp, k).hasNaN() || B(qp, k).hasNaN() || S(qp, k).hasNaN() || R(qp, k).hasNaN()))
    return true;
  return Q(qp, k).hasNaN();
}

template <int NX, int NU>
Load Core<NX, NU>::loadStageRows(const OcpQp& qp, int k, RowCursor& c) {
  const auto& d = qp.dims;
  const auto& s = qp.stage[k];
  const int nu = d.nuAt(k);
  off_[k] = c.row;
  soff_[k] = c.srow;
  c.pos = c.spos = 0;
  const bool ok = addRows(s.bu.idx, s.bu.lower, s.bu.upper, d.nbu[k], nu, true, nullptr, c) &&
                  addRows(s.bx.idx, s.bx.lower, s.bx.upper, d.nbx[k], dims_.nx, false, nullptr, c) &&
                  addRows(s.su.idx, s.su.lower, s.su.upper, d.nsu[k], nu, true, &s.su, c) &&
                  addRows(s.sx.idx, s.sx.lower, s.sx.upper, d.nsx[k], dims_.nx, false, &s.sx, c);
  if (ok) return Load::Ok;
  // A false return is a bad index (invalid) or NaN; tell them apart.
  if (badIndex(s.bu.idx, nu) || badIndex(s.su.idx, nu) || badIndex(s.bx.idx, dims_.nx) ||
      badIndex(s.sx.idx, dims_.nx))
    return Load::Invalid;
  return Load::Nan;
}

template <int NX, int NU>
bool Core<NX, NU>::addRows(const Eigen::VectorXi& idx, const Eigen::VectorXd& lo,
                           const Eigen::VectorXd& up, int count, int n, bool isU,
                           const SoftBox* soft, RowCursor& c) {
  const std::vector<int>& loc = isU ? uloc_ : xloc_;
  for (int j = 0; j < count; ++j, ++c.pos, ++c.flat) {
    if (idx[j] < 0 || idx[j] >= n) return false;
    const int comp = loc[idx[j]];
    idx_seen_[c.flat] = idx[j];
    row_of_[c.flat] = comp < 0 ? -1 : soft ? -2 - c.srow : c.row;
    if (comp < 0) {  // another slice's row
      if (soft) ++c.spos;
      continue;
    }
    const int row = soft ? hcap_ + c.srow : c.row;
    comp_[row] = comp;
    is_u_[row] = isU ? 1 : 0;
    src_[row] = c.pos;
    lb_[row] = lo[j];
    ub_[row] = up[j];
    ml_[row] = std::isfinite(lo[j]) ? 1.0 : 0.0;
    mu_[row] = std::isfinite(up[j]) ? 1.0 : 0.0;
    npairs_ += static_cast<int>(ml_[row] + mu_[row]);
    if (soft) {
      const int srow = c.srow;
      sidx_[row] = srow;
      ssrc_[srow] = c.spos++;
      Zl_[srow] = soft->Zl[j];
      Zu_[srow] = soft->Zu[j];
      zl_[srow] = soft->zl[j];
      zu_[srow] = soft->zu[j];
      if (!std::isfinite(Zl_[srow] + Zu_[srow] + zl_[srow] + zu_[srow])) return false;
      npairs_ += 2;
      ++c.srow;
    } else {
      sidx_[row] = -1;
      if (lo[j] > up[j]) c.infeasible = true;  // an empty box: no point can satisfy it
    }
    if (std::isnan(lo[j]) || std::isnan(up[j])) return false;
    if (!soft) ++c.row;
  }
  return true;
}

#define SLUNG_INSTANTIATE(NX, NU) template Load Core<NX, NU>::load(const OcpQp&, bool);
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
