// OcpQpSolver: settings checks, kernel selection, the split into independent sub-problems,
// status names.
#include "slung/qp/ocp_qp_solver.hpp"

#include "ipm_core.hpp"
#include "ipm_pair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace slung::qp {

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::Solved: return "solved";
    case SolveStatus::MaxIterations: return "max_iterations";
    case SolveStatus::TimeLimit: return "time_limit";
    case SolveStatus::StepFailure: return "step_failure";
    case SolveStatus::NanInData: return "nan_in_data";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

FieldErrors validate(const OcpQpSettings& s) {
  FieldChecker c;
  c.check("max_iterations", s.max_iterations, s.max_iterations >= 1, ">= 1");
  c.positive("tol_stat", s.tol_stat);
  c.positive("tol_eq", s.tol_eq);
  c.positive("tol_ineq", s.tol_ineq);
  c.positive("tol_comp", s.tol_comp);
  c.positive("mu0", s.mu0);
  c.positive("warm_start_min", s.warm_start_min);
  c.check("fraction_to_boundary", s.fraction_to_boundary,
          s.fraction_to_boundary > 0.0 && s.fraction_to_boundary < 1.0, "in (0, 1)");
  c.check("min_step", s.min_step, s.min_step > 0.0 && s.min_step < 1.0, "in (0, 1)");
  c.nonNegative("reg", s.reg);
  c.checkNotNan("time_limit", s.time_limit, s.time_limit > 0.0, "> 0 (inf: none)", "s");
  return c.take();
}

const OcpQpSettings& requireValid(const OcpQpSettings& s) {
  throwIfInvalid("OcpQpSettings", validate(s));
  return s;
}

namespace {

using detail::CoreBase;
using detail::Load;

// Fixed-size kernels for the sizes slung meets (the full 12×3 model and its 5×1 / 2×1 chains);
// any other size runs the same algorithm on dynamic-size Eigen matrices.
std::unique_ptr<CoreBase> makeCore(const OcpQpDims& dims, std::vector<int> xs,
                                   std::vector<int> us) {
  const int nx = xs.empty() ? dims.nx : static_cast<int>(xs.size());
  const int nu = us.empty() ? dims.nu : static_cast<int>(us.size());
  if (nx == 12 && nu == 3)
    return std::make_unique<detail::Core<12, 3>>(dims, std::move(xs), std::move(us));
  if (nx == 5 && nu == 1)
    return std::make_unique<detail::Core<5, 1>>(dims, std::move(xs), std::move(us));
  if (nx == 2 && nu == 1)
    return std::make_unique<detail::Core<2, 1>>(dims, std::move(xs), std::move(us));
  return std::make_unique<detail::Core<Eigen::Dynamic, Eigen::Dynamic>>(dims, std::move(xs),
                                                                        std::move(us));
}

SolveStatus toStatus(Load l) {
  switch (l) {
    case Load::Invalid: return SolveStatus::InvalidInput;
    case Load::Nan: return SolveStatus::NanInData;
    case Load::Infeasible: return SolveStatus::Infeasible;
    case Load::Ok: break;
  }
  return SolveStatus::Solved;
}

// Severity order for merging the sub-problems' statuses (the worst is reported).
int severity(SolveStatus s) {
  switch (s) {
    case SolveStatus::Solved: return 0;
    case SolveStatus::MaxIterations: return 1;
    case SolveStatus::TimeLimit: return 2;
    case SolveStatus::StepFailure: return 3;
    case SolveStatus::Infeasible: return 4;
    case SolveStatus::NanInData: return 5;
    case SolveStatus::InvalidInput: return 6;
  }
  return 6;
}

// What a warm start may have caused, and a cold start may cure.
bool restartable(SolveStatus s) {
  return s == SolveStatus::StepFailure || s == SolveStatus::MaxIterations;
}

// Runs core (loaded) from the warm start in sol, or cold; a failed warm start is repeated cold
// once when the settings allow it and time is left. elapsed: seconds since the solve began.
template <class Elapsed>
void coldRestart(CoreBase& core, const OcpQp& qp, OcpQpSolution& sol, bool warm,
                 OcpQpSettings set, const Elapsed& elapsed, SolveInfo& info) {
  const double limit = set.time_limit;
  if (!warm || !set.cold_restart || !restartable(info.status) || elapsed() >= limit) return;
  set.time_limit = std::max(limit - elapsed(), 1e-12);
  const int warm_iterations = info.iterations;
  info = core.iterate(qp, sol, false, set);
  info.iterations += warm_iterations;
  info.cold_restart = true;
}

template <class Elapsed>
SolveInfo runCore(CoreBase& core, const OcpQp& qp, OcpQpSolution& sol, bool warm,
                  OcpQpSettings set, const Elapsed& elapsed) {
  const double limit = set.time_limit;
  set.time_limit = std::max(limit - elapsed(), 1e-12);
  SolveInfo info = core.iterate(qp, sol, warm, set);
  set.time_limit = limit;
  coldRestart(core, qp, sol, warm, set, elapsed, info);
  return info;
}

// runCore for the two cores of a pair at once; each one that fails from its warm start
// restarts cold alone.
template <class Elapsed>
void runPair(detail::PairBase& pair, CoreBase& a, CoreBase& b, const OcpQp& qp,
             OcpQpSolution& sol, bool warm, OcpQpSettings set, const Elapsed& elapsed,
             SolveInfo info[2]) {
  const double limit = set.time_limit;
  set.time_limit = std::max(limit - elapsed(), 1e-12);
  pair.iterate(qp, sol, warm, set, info);
  set.time_limit = limit;
  coldRestart(a, qp, sol, warm, set, elapsed, info[0]);
  coldRestart(b, qp, sol, warm, set, elapsed, info[1]);
}

}  // namespace

struct OcpQpSolver::Impl {
  OcpQpDims dims;
  OcpQpSettings settings;
  std::unique_ptr<CoreBase> coupled;

  // The split: one core per independent sub-problem (empty: none found yet / not separable).
  bool analysed = false;
  std::vector<std::unique_ptr<CoreBase>> parts;
  // Pairs of equal-size parts solved side by side (OcpQpSettings::simd_pairs): pairs[i] runs
  // parts pair_parts[i][0] and [1].
  std::vector<std::unique_ptr<detail::PairBase>> pairs;
  std::vector<std::array<int, 2>> pair_parts;
  std::vector<int> paired;  // per part: its pair, or −1
  std::vector<SolveInfo> part_info;  // per part: a pair's outcome until it is merged
  // 1 where an entry would couple two sub-problems (state/input labels differ), else 0.
  Eigen::MatrixXd crossXX, crossXU, crossUX, crossUU;

  // The path whose cores hold the matrices of the last solve that loaded its data (DataChange).
  enum class Known { None, Coupled, Split };
  Known known = Known::None;

  int analyse(const OcpQp& qp);
  bool stillSeparable(const OcpQp& qp) const;
  SolveInfo solve(const OcpQp& qp, OcpQpSolution& sol, bool warm, DataChange change);
};

int OcpQpSolver::Impl::analyse(const OcpQp& qp) {
  analysed = true;
  known = Known::None;
  parts.clear();
  pairs.clear();
  pair_parts.clear();
  paired.clear();
  part_info.clear();
  if (!detail::dataSized(dims, qp)) return 1;
  const int nx = dims.nx, nu = dims.nu, n = nx + nu;
  // Union-find on the variables: states 0..nx-1, inputs nx..nx+nu-1.
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto join = [&](int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  // Any entry other than an exact 0 couples (NaN included: the coupled path reports it).
  auto scan = [&](const Eigen::MatrixXd& M, int roff, int coff) {
    for (Eigen::Index c = 0; c < M.cols(); ++c)
      for (Eigen::Index r = 0; r < M.rows(); ++r)
        if (!(M(r, c) == 0.0)) join(roff + static_cast<int>(r), coff + static_cast<int>(c));
  };
  for (int k = 0; k <= dims.N; ++k) {
    const auto& s = qp.stage[k];
    scan(s.Q, 0, 0);
    if (k == dims.N) break;
    scan(s.A, 0, 0);
    scan(s.B, 0, nx);
    scan(s.S, nx, 0);
    scan(s.R, nx, nx);
  }
  // Components by root; one without states or without inputs is no OCP-QP of its own (nothing
  // to control, or an input acting on nothing): fold it into the first proper component.
  std::vector<int> label(static_cast<std::size_t>(n), -1);
  std::vector<int> root_label(static_cast<std::size_t>(n), -1);
  std::vector<int> cx, cu;  // states / inputs per label
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (root_label[r] < 0) {
      root_label[r] = static_cast<int>(cx.size());
      cx.push_back(0);
      cu.push_back(0);
    }
    label[i] = root_label[r];
    (i < nx ? cx : cu)[label[i]]++;
  }
  int host = -1;
  for (std::size_t c = 0; c < cx.size() && host < 0; ++c)
    if (cx[c] > 0 && cu[c] > 0) host = static_cast<int>(c);
  if (host < 0) return 1;
  std::vector<int> renumber(cx.size(), -1);
  int ncomp = 0;
  for (std::size_t c = 0; c < cx.size(); ++c)
    if (cx[c] > 0 && cu[c] > 0) renumber[c] = ncomp++;
  for (std::size_t c = 0; c < cx.size(); ++c)
    if (renumber[c] < 0) renumber[c] = renumber[host];
  for (int& l : label) l = renumber[l];
  if (ncomp <= 1) return 1;

  for (int c = 0; c < ncomp; ++c) {
    std::vector<int> xs, us;
    for (int i = 0; i < nx; ++i)
      if (label[i] == c) xs.push_back(i);
    for (int i = 0; i < nu; ++i)
      if (label[nx + i] == c) us.push_back(i);
    parts.push_back(makeCore(dims, std::move(xs), std::move(us)));
  }
  paired.assign(parts.size(), -1);
  part_info.assign(parts.size(), SolveInfo{});
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (std::size_t j = i + 1; j < parts.size() && paired[i] < 0; ++j) {
      if (paired[j] >= 0) continue;
      if (auto pair = detail::makePair(*parts[i], *parts[j])) {
        paired[i] = paired[j] = static_cast<int>(pairs.size());
        pairs.push_back(std::move(pair));
        pair_parts.push_back({static_cast<int>(i), static_cast<int>(j)});
      }
    }
  auto cross = [&](int rows, int roff, int cols, int coff) {
    Eigen::MatrixXd m(rows, cols);
    for (int c = 0; c < cols; ++c)
      for (int r = 0; r < rows; ++r) m(r, c) = label[roff + r] != label[coff + c] ? 1.0 : 0.0;
    return m;
  };
  crossXX = cross(nx, 0, nx, 0);
  crossXU = cross(nx, 0, nu, nx);
  crossUX = cross(nu, nx, nx, 0);
  crossUU = cross(nu, nx, nu, nx);
  return ncomp;
}

bool OcpQpSolver::Impl::stillSeparable(const OcpQp& qp) const {
  // Σ |M|∘cross = 0 exactly iff no entry crosses the split; NaN/∞ anywhere makes it fail
  // (0·NaN = NaN), so such data go to the coupled path, which reports them.
  double sum = 0.0;
  for (int k = 0; k <= dims.N; ++k) {
    const auto& s = qp.stage[k];
    sum += s.Q.cwiseAbs().cwiseProduct(crossXX).sum();
    if (k == dims.N) break;
    sum += s.A.cwiseAbs().cwiseProduct(crossXX).sum() + s.B.cwiseAbs().cwiseProduct(crossXU).sum() +
           s.S.cwiseAbs().cwiseProduct(crossUX).sum() + s.R.cwiseAbs().cwiseProduct(crossUU).sum();
  }
  return sum == 0.0;
}

SolveInfo OcpQpSolver::Impl::solve(const OcpQp& qp, OcpQpSolution& sol, bool warm,
                                   DataChange change) {
  const double start = detail::now(settings);
  auto elapsed = [&] { return detail::now(settings) - start; };
  SolveInfo info;
  auto fail = [&](SolveStatus st) {
    info.status = st;
    info.solve_time = elapsed();
    return info;
  };
  if (!detail::dataSized(dims, qp) || !detail::solutionSized(dims, sol)) {
    known = Known::None;
    return fail(SolveStatus::InvalidInput);
  }
  if (settings.decompose && !analysed) analyse(qp);
  const bool can_split = settings.decompose && !parts.empty();
  // With the matrices vouched for, the path they took last time is still right (the coupled
  // one stays correct even where a changed `decompose` would now allow the split).
  const bool reuse = change == DataChange::VectorsOnly &&
                     (known == Known::Coupled || (known == Known::Split && can_split));
  const bool split = reuse ? known == Known::Split : can_split && stillSeparable(qp);
  const bool matrices = !reuse;
  // Data whose load fails leave no matrices to rely on; a good load leaves them on this path.
  auto loaded = [&](Load l) {
    known = l == Load::Ok || l == Load::Infeasible ? (split ? Known::Split : Known::Coupled)
                                                   : Known::None;
    return l;
  };
  if (!split) {
    if (const Load l = loaded(coupled->load(qp, matrices)); l != Load::Ok) return fail(toStatus(l));
    info = runCore(*coupled, qp, sol, warm, settings, elapsed);
    info.solve_time = elapsed();
    return info;
  }
  // Load every part before iterating any, so that bad data leave sol untouched.
  info.components = static_cast<int>(parts.size());
  for (auto& p : parts)
    if (const Load l = loaded(p->load(qp, matrices)); l != Load::Ok) return fail(toStatus(l));
  if (matrices)
    for (auto& p : pairs) p->loadMatrices();
  sol.K0.setZero();  // the blocks coupling two sub-problems
  info.status = SolveStatus::Solved;
  info.objective = qp.constant;
  auto merge = [&](const SolveInfo& pi) {
    if (severity(pi.status) > severity(info.status)) info.status = pi.status;
    info.cold_restart = info.cold_restart || pi.cold_restart;
    info.iterations = std::max(info.iterations, pi.iterations);
    info.residuals.stat = std::max(info.residuals.stat, pi.residuals.stat);
    info.residuals.eq = std::max(info.residuals.eq, pi.residuals.eq);
    info.residuals.ineq = std::max(info.residuals.ineq, pi.residuals.ineq);
    info.residuals.comp = std::max(info.residuals.comp, pi.residuals.comp);
    info.objective += pi.objective;
  };
  // Merged in the parts' order (the objective's sum too), a pair when its first part comes.
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (settings.simd_pairs && paired[i] >= 0) {
      const auto pr = static_cast<std::size_t>(paired[i]);
      const auto a = static_cast<std::size_t>(pair_parts[pr][0]);
      const auto b = static_cast<std::size_t>(pair_parts[pr][1]);
      if (i == a) {
        SolveInfo pi[2];
        runPair(*pairs[pr], *parts[a], *parts[b], qp, sol, warm, settings, elapsed, pi);
        part_info[a] = pi[0];
        part_info[b] = pi[1];
        ++info.simd_pairs;
      }
      merge(part_info[i]);
    } else {
      merge(runCore(*parts[i], qp, sol, warm, settings, elapsed));
    }
  }
  sol.objective = info.objective;
  info.solve_time = elapsed();
  return info;
}

OcpQpSolver::OcpQpSolver(const OcpQpDims& dims, const OcpQpSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  if (auto c = checkDims(dims); !c.ok()) throw std::invalid_argument(c.message);
  requireValid(settings);
  impl_->dims = dims;
  impl_->settings = settings;
  impl_->coupled = makeCore(dims, {}, {});
}

OcpQpSolver::~OcpQpSolver() = default;
OcpQpSolver::OcpQpSolver(OcpQpSolver&&) noexcept = default;
OcpQpSolver& OcpQpSolver::operator=(OcpQpSolver&&) noexcept = default;

const OcpQpDims& OcpQpSolver::dims() const { return impl_->dims; }
const OcpQpSettings& OcpQpSolver::settings() const { return impl_->settings; }

FieldErrors OcpQpSolver::setSettings(const OcpQpSettings& settings) {
  FieldErrors errors = validate(settings);
  if (errors.empty()) impl_->settings = settings;
  return errors;
}

int OcpQpSolver::prepare(const OcpQp& qp) {
  const int n = impl_->analyse(qp);
  return impl_->parts.empty() ? 1 : n;
}

SolveInfo OcpQpSolver::solve(const OcpQp& qp, OcpQpSolution& sol, DataChange change) {
  return impl_->solve(qp, sol, false, change);
}

SolveInfo OcpQpSolver::solveWarm(const OcpQp& qp, OcpQpSolution& sol, DataChange change) {
  return impl_->solve(qp, sol, true, change);
}

}  // namespace slung::qp
