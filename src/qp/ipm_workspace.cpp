// The IPM core's workspace: every buffer sized once, from the dimensions and the slice.
#include "ipm_core.hpp"
#include "ipm_kernels.hpp"

#include <utility>

namespace slung::qp::detail {

template <int NX, int NU>
Core<NX, NU>::Core(const OcpQpDims& dims, std::vector<int> xs, std::vector<int> us)
    : dims_(dims),
      N_(dims.N),
      nx_(xs.empty() ? dims.nx : static_cast<int>(xs.size())),
      nu_(us.empty() ? dims.nu : static_cast<int>(us.size())),
      full_(xs.empty() && us.empty()),
      isa_(kernelIsa()),
      xs_(std::move(xs)),
      us_(std::move(us)) {
  const auto n1 = static_cast<std::size_t>(N_ + 1);
  const auto n = static_cast<std::size_t>(N_);
  if (full_) {
    for (int i = 0; i < nx_; ++i) xs_.push_back(i);
    for (int i = 0; i < nu_; ++i) us_.push_back(i);
  }
  xloc_.assign(static_cast<std::size_t>(dims.nx), -1);
  uloc_.assign(static_cast<std::size_t>(dims.nu), -1);
  for (int i = 0; i < nx_; ++i) xloc_[xs_[i]] = i;
  for (int i = 0; i < nu_; ++i) uloc_[us_[i]] = i;
  if (!full_) {
    const auto sx = static_cast<std::size_t>(nx_), su = static_cast<std::size_t>(nu_);
    gA_.assign(n * sx * sx, 0.0);
    gB_.assign(n * sx * su, 0.0);
    gQ_.assign(n1 * sx * sx, 0.0);
    gS_.assign(n * su * sx, 0.0);
    gR_.assign(n * su * su, 0.0);
    gb_.assign(n * sx, 0.0);
    gq_.assign(n1 * sx, 0.0);
    gr_.assign(n * su, 0.0);
    gx0_.assign(sx, 0.0);
    // The slice's blocks as offsets into the full matrices' column-major storage.
    auto block = [](const std::vector<int>& rows, int full_rows, const std::vector<int>& cols) {
      std::vector<int> at;
      for (const int c : cols)
        for (const int r : rows) at.push_back(c * full_rows + r);
      return at;
    };
    atXX_ = block(xs_, dims.nx, xs_);
    atXU_ = block(xs_, dims.nx, us_);
    atUX_ = block(us_, dims.nu, xs_);
    atUU_ = block(us_, dims.nu, us_);
  }
  int cap = 0, scap = 0;
  for (int k = 0; k <= N_; ++k) {
    cap += dims.nbAt(k);
    scap += dims.nsAt(k);
  }
  hcap_ = cap - scap;
  off_.assign(n1 + 1, 0);
  soff_.assign(n1 + 1, 0);
  const auto nr = static_cast<std::size_t>(cap), ns = static_cast<std::size_t>(scap);
  comp_.assign(nr, 0);
  is_u_.assign(nr, 0);
  sidx_.assign(nr, -1);
  src_.assign(nr, 0);
  ssrc_.assign(ns, 0);
  lb_.assign(nr, -kInf);
  ub_.assign(nr, kInf);
  ml_.assign(nr, 0.0);
  mu_.assign(nr, 0.0);
  idx_seen_.assign(nr, -1);
  row_of_.assign(nr, -1);
  Zl_.assign(ns, 0.0);
  Zu_.assign(ns, 0.0);
  zl_.assign(ns, 0.0);
  zu_.assign(ns, 0.0);

  sizeAll(x_, n1, nx_);
  sizeAll(pi_, n, nx_);
  sizeAll(u_, n, nu_);
  for (auto* v : {&lam_l_, &lam_u_, &t_l_, &t_u_, &rpl_, &rpu_, &rcl_, &rcu_, &Wl_, &Wu_, &itl_, &itu_, &hrow_,
                  &grow_, &dlam_l_, &dlam_u_, &dt_l_, &dt_u_})
    *v = Eigen::VectorXd::Zero(cap);
  for (auto* v : {&s_l_, &s_u_, &lam_sl_, &lam_su_, &rsl_, &rsu_, &rcsl_, &rcsu_, &cl_, &cu_, &isl_, &isu_, &icl_, &icu_,
                  &gsl_, &gsu_, &ds_l_, &ds_u_, &dlam_sl_, &dlam_su_})
    *v = Eigen::VectorXd::Zero(scap);
  sizeAll(rx_, n1, nx_);
  sizeAll(rdyn_, n, nx_);
  sizeAll(ru_, n, nu_);
  sizeAll(dQ_, n1, nx_);
  sizeAll(gx_, n1, nx_);
  sizeAll(p_, n1, nx_);
  sizeAll(dR_, n, nu_);
  sizeAll(gu_, n, nu_);
  sizeAll(kff_, n, nu_);
  sizeAll(P_, n1, nx_, nx_);
  sizeAll(K_, n, nu_, nx_);
  if constexpr (kBlockedStage<NX, NU>) {
    sizeAll(KT_, n, nx_, nu_);
    sizeAll(At_, n, nx_, nx_);
    sizeAll(St_, n, nx_, nu_);
  } else {
    sizeAll(Acl_, n, nx_, nx_);
  }
  sizeAll(L_, n, nu_, nu_);
  PA_ = MXX::Zero(nx_, nx_);
  PB_ = MXU::Zero(nx_, nu_);
  Rb_ = MUU::Zero(nu_, nu_);
  Sb_ = MUX::Zero(nu_, nx_);
  w_ = VX::Zero(nx_);
  rb_ = VU::Zero(nu_);
  sizeAll(dx_, n1, nx_);
  sizeAll(dpi_, n, nx_);
  sizeAll(du_, n, nu_);
  for (auto* v : {&at_v_, &at_r_, &at_g_, &at_d_, &at_h_}) v->assign(nr, nullptr);
}

#define SLUNG_INSTANTIATE(NX, NU) \
  template Core<NX, NU>::Core(const OcpQpDims&, std::vector<int>, std::vector<int>);
SLUNG_QP_CORE_SIZES(SLUNG_INSTANTIATE)
#undef SLUNG_INSTANTIATE

}  // namespace slung::qp::detail
