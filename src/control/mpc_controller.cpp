#include "slung/control/mpc_controller.hpp"

#include "slung/model/attitude.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"
#include "slung/model/validation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slung::control {
namespace {

namespace ix = model::ix;
namespace iu = model::iu;

constexpr int kNx = ix::N;
constexpr int kNu = iu::N;

qp::OcpQpDims makeDims(const MpcSettings& s) {
  requireValid(s);
  // Hard: thrust. Soft: θ_d, φ_d on every input; ẋ, ẏ on x_1..x_N.
  return qp::OcpQpDims::uniform(s.horizon, kNx, kNu, /*nbu=*/1, /*nbx=*/0, /*nsu=*/2, /*nsx=*/2);
}

qp::OcpQpSettings solverSettingsFor(const MpcSettings& s) {
  qp::OcpQpSettings q;
  q.max_iterations = s.max_iterations;
  q.tol_stat = q.tol_eq = q.tol_ineq = q.tol_comp = s.tolerance;
  q.time_limit = s.time_limit;
  // The warm start's floor on slacks and multipliers below the complementarity tolerance: a
  // floor above it would push a last-tick point that already meets the test back out (two
  // iterations per tick instead of one on the figure-8).
  q.warm_start_min = std::min(1e-5, 0.1 * s.tolerance);
  return q;
}

/// Multiplies (a, b) by [cos psi, sin psi; −sin psi, cos psi]. For a horizontal vector of W:
/// psi = the yaw of the target frame. For a tilt-like pair (θ, φ) — the small-angle vector
/// (θ, −φ) of the thrust or cable direction's horizontal part, whose φ sign reverses the sense —
/// psi = yaw_from − yaw_to.
inline void rotateXY(double& a, double& b, double c, double s) noexcept {
  const double x = c * a + s * b;
  const double y = -s * a + c * b;
  a = x;
  b = y;
}
inline void rotateXY(double& a, double& b, double psi) noexcept {
  rotateXY(a, b, std::cos(psi), std::sin(psi));
}

/// cos and sin of a frame's yaw ψ, once for the many vectors turned into that frame (a
/// tilt-like pair turns by −ψ: cos ψ, −sin ψ).
struct FrameTurn {
  double c, s;
  explicit FrameTurn(double psi) noexcept : c(std::cos(psi)), s(std::sin(psi)) {}
};

/// A world-frame state w in the frame of yaw ψ [rad] (h: positions and velocities turned by ψ,
/// the cable angles, their rates and the tilt by −ψ).
void turnState(const model::State& w, const FrameTurn& f, model::State& h) noexcept {
  h = w;
  rotateXY(h(ix::X), h(ix::Y), f.c, f.s);
  rotateXY(h(ix::VX), h(ix::VY), f.c, f.s);
  rotateXY(h(ix::THETA_L), h(ix::PHI_L), f.c, -f.s);
  rotateXY(h(ix::DTHETA_L), h(ix::DPHI_L), f.c, -f.s);
  rotateXY(h(ix::THETA), h(ix::PHI), f.c, -f.s);
}

}  // namespace

MpcController::MpcController(const model::VehicleParams& vehicle, const MpcSettings& settings)
    : vehicle_(vehicle),
      settings_(settings),
      tuning_(settings.tuning),
      pending_(settings.tuning),
      qp_(makeDims(settings)),
      sol_(qp_.dims),
      solver_(qp_.dims, solverSettingsFor(settings)) {
  model::requireValid(vehicle_);
  td_ = mpcStepFor(settings_, vehicle_);
  const model::LinearModel lin = model::hoverLinearization(vehicle_);
  model::ModelDiscretizer disc(lin);
  disc.discretize(settings_.tick, model0_);
  disc.discretize(td_, model_);
  model::ContinuousLinear<kNx, kNx> dist;
  dist.A = lin.A;
  dist.B.setIdentity();
  model::Discretizer<kNx, kNx> ddisc(dist);
  ddisc.discretize(settings_.tick, gamma0_);
  ddisc.discretize(td_, gamma_);
  u_hover_ = model::hoverInput(vehicle_);

  const int N = settings_.horizon;
  for (int k = 0; k < N; ++k) {
    auto& st = qp_.stage[k];
    const model::DiscreteModel& m = k == 0 ? model0_ : model_;
    st.A = m.A;
    st.B = m.B;
    st.b = m.c;
    st.bu.idx(0) = iu::F;
    st.su.idx(0) = iu::THETA_D;
    st.su.idx(1) = iu::PHI_D;
  }
  for (int k = 1; k <= N; ++k) {
    qp_.stage[k].sx.idx(0) = ix::VX;
    qp_.stage[k].sx.idx(1) = ix::VY;
  }
  plan_t_.assign(N + 1, 0.0);
  knot_t_.assign(N + 1, 0.0);
  plan_x_.assign(N + 1, model::State::Zero());
  plan_u_.assign(N, model::Input::Zero());
  plan_K0_ = Eigen::MatrixXd::Zero(kNu, kNx);
  ref_x_.assign(N + 1, model::State::Zero());
  ref_u_.assign(N + 1, model::Input::Zero());
  applyTuning();
  const qp::InputCheck check = qp::checkData(qp_);
  if (!check.ok()) throw std::invalid_argument("MPC problem data: " + check.message);
  // Size the solver's sub-problem workspaces now (the coupling pattern of A, B, Q, R is fixed in
  // the heading frame): without this the first tick would find it and allocate.
  solver_.prepare(qp_);
}

bool MpcController::setTuning(const MpcTuning& tuning, std::string* why) noexcept {
  try {
    const FieldErrors errors = validate(tuning);
    if (!errors.empty()) {
      if (why) *why = joinMessages(errors);
      return false;
    }
  } catch (...) {  // only the message's allocation can throw
    return false;
  }
  pending_ = tuning;
  pending_valid_ = true;
  return true;
}

void MpcController::applyTuning() noexcept {
  tuning_ = pending_;
  pending_valid_ = false;
  matrices_changed_ = true;
  const MpcWeights& w = tuning_.weights;
  const MpcLimits& l = tuning_.limits;
  const MatrixXX Q = w.q.asDiagonal();
  const MatrixUU R = w.r.asDiagonal();
  const DareResult d = solveDare(model_.A, model_.B, Q, R);
  if (d.ok) {
    lqr_ = d;
  } else if (!lqr_.ok) {
    lqr_.P = Q;  // no stabilising solution: fall back to the stage weight, no feedback
    lqr_.K.setZero();
  }
  const int N = settings_.horizon;
  const double first = settings_.tick / td_;
  for (int k = 0; k <= N; ++k) {
    auto& st = qp_.stage[k];
    if (k < N) {
      const double scale = k == 0 ? first : 1.0;
      st.Q = Q * scale;
      st.R = R * scale;
      st.bu.lower(0) = l.thrust_min_ratio * vehicle_.hoverThrust();
      st.bu.upper(0) = thrustMax();
      st.su.lower.setConstant(-l.tilt_max);
      st.su.upper.setConstant(l.tilt_max);
      st.su.Zl.setConstant(l.soft_quadratic);
      st.su.Zu.setConstant(l.soft_quadratic);
      st.su.zl.setConstant(l.soft_linear);
      st.su.zu.setConstant(l.soft_linear);
    } else {
      st.Q = w.terminal_scale > 0.0 ? MatrixXX(w.terminal_scale * lqr_.P) : Q;
    }
    if (k >= 1) {
      st.sx.lower.setConstant(-l.speed_max);
      st.sx.upper.setConstant(l.speed_max);
      st.sx.Zl.setConstant(l.soft_quadratic);
      st.sx.Zu.setConstant(l.soft_quadratic);
      st.sx.zl.setConstant(l.soft_linear);
      st.sx.zu.setConstant(l.soft_linear);
    }
  }
}

double MpcController::thrustMax() const noexcept {
  return std::min(tuning_.limits.thrust_max_ratio * vehicle_.hoverThrust(), vehicle_.maxThrust());
}

bool MpcController::buildProblem(const MpcInput& in, double frame_yaw) noexcept {
  const int N = settings_.horizon;
  const ReferenceTrajectory& ref = *in.reference;
  const FrameTurn turn(frame_yaw);
  model::State xh;
  turnState(in.x, turn, xh);
  qp_.x0 = xh;
  model::State dh = model::State::Zero();
  if (settings_.use_disturbance && in.disturbance.allFinite())
    turnState(in.disturbance, turn, dh);
  for (int k = 0; k <= N; ++k) {
    const double tk = k == 0 ? in.t : in.t + settings_.tick + (k - 1) * td_;
    knot_t_[k] = tk;
    model::State xr = model::State::Zero();
    model::Input ur = model::Input::Zero();
    double yr = 0.0;
    ref.sample(tk, xr, ur, yr);
    model::State& xh_ref = ref_x_[k];
    turnState(xr, turn, xh_ref);
    model::Input& uh = ref_u_[k];
    uh = ur;
    rotateXY(uh(iu::THETA_D), uh(iu::PHI_D), turn.c, -turn.s);
    if (!xh_ref.allFinite() || !uh.allFinite()) return false;
  }
  // The disturbance's effect over one stage: the same for every stage after the first.
  const model::State gd0 = gamma0_.B * dh, gd = gamma_.B * dh;
  for (int k = 0; k <= N; ++k) {
    auto& st = qp_.stage[k];
    // Fixed-size views: Eigen's coefficient-based product, not its general matrix-vector kernel.
    st.q.noalias() = -Eigen::Map<const MatrixXX>(st.Q.data()).lazyProduct(ref_x_[k]);
    if (k < N) {
      st.r.noalias() = -Eigen::Map<const MatrixUU>(st.R.data()).lazyProduct(ref_u_[k]);
      st.b = (k == 0 ? model0_ : model_).c + (k == 0 ? gd0 : gd);
    }
  }
  return true;
}

bool MpcController::shiftWarmStart(double t, double frame_yaw) noexcept {
  const double dt = t - warm_t_;
  if (!(dt >= 0.0) || dt > horizonTime() || !std::isfinite(frame_yaw)) return false;
  const int N = settings_.horizon;
  const double tick = settings_.tick, td = td_;
  // Knot j of the last solve lies rel(j) after its start: stage 0 lasts one tick, the others T_d.
  // Knot k of this solve is at rel(k) + dt on that grid; it takes the linear interpolation of the
  // last solution there (held beyond its end). A tick later every knot has moved by
  // tick/T_d of a stage: an unshifted point would sit that far from this problem's optimum, a
  // whole-stage shift (shiftSolution) 1 − tick/T_d the other way.
  const auto source = [&](int k, int& j, double& a) {
    const double s = (k == 0 ? 0.0 : tick + (k - 1) * td) + dt;
    if (s < tick) {
      j = 0;
      a = s / tick;
    } else {
      const double f = (s - tick) / td;
      j = 1 + static_cast<int>(std::floor(f));
      a = f - std::floor(f);
    }
  };
  // In place from k = 0 up: every source index is ≥ k (dt ≥ 0), so nothing is read after it was
  // overwritten. last: the highest index of the sequence.
  const auto blend = [](std::vector<Eigen::VectorXd>& v, int k, int j, double a, int last) {
    if (j >= last) {
      if (v[last].size() == v[k].size()) v[k] = v[last];
    } else if (v[j].size() == v[k].size() && v[j + 1].size() == v[k].size()) {
      v[k] = (1.0 - a) * v[j] + a * v[j + 1];
    }
  };
  for (int k = 0; k <= N; ++k) {
    int j = 0;
    double a = 0.0;
    source(k, j, a);
    blend(sol_.x, k, j, a, N);
    if (k < N) {
      blend(sol_.u, k, j, a, N - 1);
      blend(sol_.pi, k, j, a, N - 1);
    }
    for (auto* v : {&sol_.sl, &sol_.su, &sol_.lam_lb, &sol_.lam_ub, &sol_.lam_ls, &sol_.lam_us,
                    &sol_.t_lb, &sol_.t_ub, &sol_.t_ls, &sol_.t_us})
      blend(*v, k, j, a, N);
  }
  // The last solution is in its own heading frame: turn it into this one (the multipliers of the
  // dynamics are rotated like the states they price; the soft speed rows keep theirs).
  const double dyaw = frame_yaw - warm_yaw_;
  if (dyaw != 0.0) {
    const FrameTurn turn(dyaw);
    model::State w, h;
    for (int k = 0; k <= N; ++k) {
      w = sol_.x[k];
      turnState(w, turn, h);
      sol_.x[k] = h;
      if (k == N) break;
      w = sol_.pi[k];
      turnState(w, turn, h);
      sol_.pi[k] = h;
      rotateXY(sol_.u[k](iu::THETA_D), sol_.u[k](iu::PHI_D), turn.c, -turn.s);
    }
  }
  return true;
}

Command commandForInput(const model::Input& u, const MpcLimits& l, double hover_thrust, double thrust_max,
                        double frame_yaw) noexcept {
  Command c;
  const auto clampf = [](double v, double lo, double hi, double fallback) {
    return std::isfinite(v) ? std::clamp(v, lo, hi) : fallback;
  };
  c.pitch = clampf(u(iu::THETA_D), -l.tilt_max, l.tilt_max, 0.0);
  c.roll = clampf(u(iu::PHI_D), -l.tilt_max, l.tilt_max, 0.0);
  c.yaw = std::isfinite(frame_yaw) ? frame_yaw : 0.0;
  const double lift = clampf(u(iu::F), l.thrust_min_ratio * hover_thrust, thrust_max, hover_thrust);
  // The hover model's F lifts straight up; the rotors lift by F_c·cos θ·cos φ (the z of body z).
  // The collective F_c = F/(cos θ·cos φ) gives the plan its vertical thrust. Where the limit
  // cannot, lift comes first: the thrust axis turns towards vertical in its own azimuth until
  // F_max·cos(tilt) = F, but keeps min(tilt, tilt_reserve), as a flight controller's xy thrust
  // margin keeps the horizontal (and the swing damping) going while it climbs at full thrust.
  const double n_z = std::cos(c.pitch) * std::cos(c.roll);
  if (lift <= thrust_max * n_z) {
    c.thrust = lift / n_z;
    return c;
  }
  const double tilt = std::acos(n_z);
  const double allowed = std::max(std::acos(std::min(lift / thrust_max, 1.0)), std::min(tilt, l.tilt_reserve));
  const Eigen::Vector3d b = model::thrustDirection(c.roll, c.pitch, 0.0);
  const double h = std::hypot(b.x(), b.y());  // sin(tilt) > 0 here: lift ≤ thrust_max at tilt 0
  const Eigen::Vector3d b_new(b.x() / h * std::sin(allowed), b.y() / h * std::sin(allowed), std::cos(allowed));
  const Eigen::Vector3d rpy = model::attitudeFromThrustVector(b_new, 0.0);
  c.roll = rpy.x();
  c.pitch = rpy.y();
  c.thrust = std::min(lift / std::cos(allowed), thrust_max);
  return c;
}

Command MpcController::clampCommand(const model::Input& u, double frame_yaw) const noexcept {
  return commandForInput(u, tuning_.limits, vehicle_.hoverThrust(), thrustMax(), frame_yaw);
}

void MpcController::reset() noexcept {
  plan_valid_ = false;
  warm_valid_ = false;
  hover_active_ = false;
}

MpcOutput MpcController::update(const MpcInput& in) noexcept {
  if (pending_valid_) applyTuning();
  MpcOutput out;
  const bool have_ref = in.reference != nullptr && !in.reference->empty();
  const bool state_ok = std::isfinite(in.t) && in.x.allFinite() && std::isfinite(in.yaw) &&
                        std::abs(in.x(ix::THETA_L)) < 1.4 && std::abs(in.x(ix::PHI_L)) < 1.4;
  if (!have_ref || !state_ok) {
    out.status = have_ref ? Status::HoverFallback : Status::NotInitialised;
    const Status s = out.status;
    out = fallback(in, state_ok, out);
    out.status = s;
    return out;
  }
  model::State xr = model::State::Zero();
  model::Input ur = model::Input::Zero();
  double frame_yaw = 0.0;
  in.reference->sample(in.t, xr, ur, frame_yaw);
  out.x_ref = xr;
  out.yaw_ref = frame_yaw;
  if (!std::isfinite(frame_yaw)) frame_yaw = in.yaw;
  out.frame_yaw = frame_yaw;

  if (!buildProblem(in, frame_yaw)) {
    out.solver_status = qp::SolveStatus::NanInData;
    return fallback(in, state_ok, out);
  }
  const bool warm = settings_.warm_start && warm_valid_ && shiftWarmStart(in.t, frame_yaw);
  const qp::DataChange change =
      matrices_changed_ ? qp::DataChange::Any : qp::DataChange::VectorsOnly;
  const qp::SolveInfo info =
      warm ? solver_.solveWarm(qp_, sol_, change) : solver_.solve(qp_, sol_, change);
  matrices_changed_ = false;
  // Only a solved point is a warm start worth shifting; after a failure the next tick starts cold.
  warm_valid_ = info.status == qp::SolveStatus::Solved;
  warm_t_ = in.t;
  warm_yaw_ = frame_yaw;
  out.solver_status = info.status;
  out.iterations = info.iterations;
  out.solve_time_us = info.solve_time * 1e6;
  if (info.status == qp::SolveStatus::Solved && sol_.u[0].allFinite() && sol_.K0.allFinite()) {
    const int N = settings_.horizon;
    std::copy(knot_t_.begin(), knot_t_.end(), plan_t_.begin());
    for (int k = 0; k <= N; ++k) plan_x_[k] = sol_.x[k];
    for (int k = 0; k < N; ++k) plan_u_[k] = sol_.u[k];
    plan_K0_ = sol_.K0;
    plan_frame_yaw_ = frame_yaw;
    plan_valid_ = true;
    hover_active_ = false;
    last_good_frame_yaw_ = frame_yaw;
    out.command = clampCommand(plan_u_[0], frame_yaw);
    out.status = Status::Ok;
    return out;
  }
  return fallback(in, state_ok, out);
}

MpcOutput MpcController::fallback(const MpcInput& in, bool state_ok, MpcOutput out) noexcept {
  const int N = settings_.horizon;
  // 1. The last good plan, with its first-stage feedback, while it is young enough.
  if (state_ok && plan_valid_ && in.t >= plan_t_[0] &&
      in.t - plan_t_[0] <= settings_.fallback_max_age) {
    int j = 0;
    while (j + 1 < N && plan_t_[j + 1] <= in.t) ++j;
    const double span = plan_t_[j + 1] - plan_t_[j];
    const double a = span > 0.0 ? std::clamp((in.t - plan_t_[j]) / span, 0.0, 1.0) : 0.0;
    const model::State xp = (1.0 - a) * plan_x_[j] + a * plan_x_[j + 1];
    model::State xh;
    turnState(in.x, FrameTurn(plan_frame_yaw_), xh);
    model::Input u = plan_u_[j];
    u.noalias() += plan_K0_ * (xh - xp);
    if (u.allFinite()) {
      out.command = clampCommand(u, plan_frame_yaw_);
      out.frame_yaw = plan_frame_yaw_;
      out.status = Status::SolverFallback;
      return out;
    }
  }
  // 2. Hover-safe: LQR hold of the position where the fallback began. The estimated vertical
  // force is held off in the thrust: at the told hover thrust a vehicle heavier than told
  // (f̂_z < 0: a payload heavier than told) sank for as long as the fallback lasted.
  out.status = Status::HoverFallback;
  plan_valid_ = false;
  model::Input u_hold = u_hover_;
  if (settings_.use_disturbance && std::isfinite(in.disturbance(ix::VZ)))
    u_hold(iu::F) -= vehicle_.totalMass() * in.disturbance(ix::VZ);  // d_z = f̂_z / M_t
  // A swing estimate out of range (or not finite) with the UAV's own states usable: hold those,
  // the payload taken as hanging still, rather than fly level without position feedback.
  model::State x = in.x;
  const bool uav_ok = std::isfinite(in.t) && std::isfinite(in.yaw) && x.head<3>().allFinite() &&
                      x.segment<3>(ix::VX).allFinite() && std::isfinite(x(ix::THETA)) &&
                      std::isfinite(x(ix::PHI));
  if (!state_ok && uav_ok) {
    x(ix::PHI_L) = x(ix::THETA_L) = x(ix::DPHI_L) = x(ix::DTHETA_L) = 0.0;
  } else if (!state_ok) {
    const double yaw = std::isfinite(in.yaw) ? in.yaw : last_good_frame_yaw_;
    out.command = clampCommand(u_hold, yaw);  // level
    out.frame_yaw = out.command.yaw;
    return out;
  }
  if (!hover_active_) {
    hover_active_ = true;
    hover_hold_ = x.head<3>();
    hover_yaw_ = in.yaw;
  }
  model::State xh, target = model::State::Zero();
  turnState(x, FrameTurn(hover_yaw_), xh);
  target.head<3>() = hover_hold_;
  rotateXY(target(ix::X), target(ix::Y), hover_yaw_);
  model::Input u = u_hold;
  u.noalias() += lqr_.K * (xh - target);
  out.command = clampCommand(u, hover_yaw_);
  out.frame_yaw = hover_yaw_;
  return out;
}

}  // namespace slung::control
