// Size checks of the data and the solution against the dimensions, shared by every core.
#include "ipm_core.hpp"

namespace slung::qp::detail {

bool dataSized(const OcpQpDims& d, const OcpQp& qp) {
  const auto& q = qp.dims;
  if (q.N != d.N || q.nx != d.nx || q.nu != d.nu || q.nbu != d.nbu || q.nbx != d.nbx ||
      q.nsu != d.nsu || q.nsx != d.nsx || qp.stage.size() != static_cast<std::size_t>(d.N + 1) ||
      qp.x0.size() != d.nx)
    return false;
  for (int k = 0; k <= d.N; ++k) {
    const auto& s = qp.stage[k];
    const int nu = d.nuAt(k);
    const int nxn = k < d.N ? d.nx : 0;
    if (s.A.rows() != nxn || s.A.cols() != (nxn ? d.nx : 0) || s.B.rows() != nxn ||
        s.B.cols() != (nxn ? nu : 0) || s.b.size() != nxn || s.Q.rows() != d.nx ||
        s.Q.cols() != d.nx || s.S.rows() != nu || s.S.cols() != d.nx || s.R.rows() != nu ||
        s.R.cols() != nu || s.q.size() != d.nx || s.r.size() != nu)
      return false;
    auto hard = [](const HardBox& h, int n) {
      return h.idx.size() == n && h.lower.size() == n && h.upper.size() == n;
    };
    auto soft = [&](const SoftBox& h, int n) {
      return h.idx.size() == n && h.lower.size() == n && h.upper.size() == n &&
             h.Zl.size() == n && h.Zu.size() == n && h.zl.size() == n && h.zu.size() == n;
    };
    if (!hard(s.bu, d.nbu[k]) || !hard(s.bx, d.nbx[k]) || !soft(s.su, d.nsu[k]) ||
        !soft(s.sx, d.nsx[k]))
      return false;
  }
  return true;
}

bool solutionSized(const OcpQpDims& d, const OcpQpSolution& sol) {
  const auto n1 = static_cast<std::size_t>(d.N + 1), n = static_cast<std::size_t>(d.N);
  bool sized = sol.x.size() == n1 && sol.u.size() == n && sol.pi.size() == n &&
               sol.K0.rows() == d.nu && sol.K0.cols() == d.nx && sol.lam_lb.size() == n1 &&
               sol.lam_ub.size() == n1 && sol.t_lb.size() == n1 && sol.t_ub.size() == n1 &&
               sol.sl.size() == n1 && sol.su.size() == n1 && sol.lam_ls.size() == n1 &&
               sol.lam_us.size() == n1 && sol.t_ls.size() == n1 && sol.t_us.size() == n1;
  for (int k = 0; sized && k <= d.N; ++k) {
    const int nb = d.nbAt(k), ns = d.nsAt(k);
    sized = sol.x[k].size() == d.nx &&
            (k == d.N || (sol.u[k].size() == d.nu && sol.pi[k].size() == d.nx)) &&
            sol.lam_lb[k].size() == nb && sol.lam_ub[k].size() == nb && sol.t_lb[k].size() == nb &&
            sol.t_ub[k].size() == nb && sol.sl[k].size() == ns && sol.su[k].size() == ns &&
            sol.lam_ls[k].size() == ns && sol.lam_us[k].size() == ns &&
            sol.t_ls[k].size() == ns && sol.t_us[k].size() == ns;
  }
  return sized;
}

}  // namespace slung::qp::detail
