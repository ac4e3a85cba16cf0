#include "slung/control/trajectory_generator.hpp"

#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"
#include "slung/model/validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace slung::control {
namespace {

using model::ix::N;
namespace ix = model::ix;
namespace iu = model::iu;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMoveEps = 1e-6;  // [m] a segment shorter than this is a hold
constexpr double kRestSpeed = 0.25;  // [m/s] horizontal speed below which a vehicle starts from rest

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Hard input rows θ_d, φ_d, F (an input box can always be met); soft state rows ẋ, ẏ, θ, φ, φ_l,
// θ_l (stages 1..N: a state limit may be violated by x0 or made unreachable by it).
qp::OcpQpDims makeDims(const TrajectoryGeneratorSettings& s) {
  return qp::OcpQpDims::uniform(s.horizon, N, iu::N, /*nbu*/ 3, /*nbx*/ 0, /*nsu*/ 0, /*nsx*/ 6);
}

// Rest-to-rest time over distance d with a trapezoidal speed profile (accel a, cruise v).
double restToRestTime(double d, double v, double a) {
  if (d <= 0.0) return 0.0;
  return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

}  // namespace

FieldErrors validate(const TrajectoryGeneratorSettings& s) {
  FieldChecker c;
  c.inRange("horizon", s.horizon, 10, 2000);
  c.check("step", s.step, s.step == 0.0 || (s.step >= 0.01 && s.step <= 0.5),
          "0 (automatic) or in [0.01, 0.5]", "s");
  c.check("step_min", s.step_min, s.step_min > 0.0 && s.step_min <= 0.5, "in (0, 0.5]", "s");
  c.check("step_max", s.step_max, s.step_max >= s.step_min && s.step_max <= 0.5,
          "in [step_min, 0.5]", "s");
  c.eachNonNegative("q", s.q, model::kStateNames);
  c.eachPositive("r", s.r, model::kInputNames);
  c.nonNegative("terminal_scale", s.terminal_scale);
  c.nonNegative("terminal_rate_weight", s.terminal_rate_weight);
  c.nonNegative("arrival_weight", s.arrival_weight, "1/m^2");
  c.check("arrival_ramp", s.arrival_ramp, s.arrival_ramp >= 0.0 && s.arrival_ramp <= 10.0, "in [0, 10]",
          "pendulum periods");
  c.nonNegative("tilt_rate_weight", s.tilt_rate_weight, "1/rad^2");
  c.nonNegative("hold_weight", s.hold_weight, "1/m^2");
  c.nonNegative("start_radius", s.start_radius, "m");
  c.check("tilt_max", s.tilt_max, s.tilt_max > 0.0 && s.tilt_max <= 1.2, "in (0, 1.2]", "rad");
  c.check("swing_max", s.swing_max, s.swing_max > 0.0 && s.swing_max <= 1.2, "in (0, 1.2]", "rad");
  c.positive("speed_max", s.speed_max, "m/s");
  c.check("thrust_min_ratio", s.thrust_min_ratio,
          s.thrust_min_ratio >= 0.0 && s.thrust_min_ratio < 1.0, "in [0, 1)");
  c.check("thrust_max_ratio", s.thrust_max_ratio, s.thrust_max_ratio > 1.0, "> 1");
  c.nonNegative("soft_linear", s.soft_linear);
  c.nonNegative("soft_quadratic", s.soft_quadratic);
  c.check("retime_accel", s.retime_accel, s.retime_accel > 0.0 && s.retime_accel <= 1.0,
          "in (0, 1]");
  c.nonNegative("retime_settle", s.retime_settle, "pendulum periods");
  c.positive("vz_nominal", s.vz_nominal, "m/s");
  c.positive("yaw_rate_max", s.yaw_rate_max, "rad/s");
  c.inRange("max_waypoints", s.max_waypoints, 1, 100000);
  c.nested("solver", qp::validate(s.solver));
  return c.take();
}

const TrajectoryGeneratorSettings& requireValid(const TrajectoryGeneratorSettings& s) {
  throwIfInvalid("TrajectoryGeneratorSettings", validate(s));
  return s;
}

std::string_view toString(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::Ok: return "ok";
    case PlanStatus::NoWaypoints: return "no_waypoints";
    case PlanStatus::BadState: return "bad_state";
    case PlanStatus::SolverFailed: return "solver_failed";
  }
  return "unknown";
}

TrajectoryGenerator::TrajectoryGenerator(const model::VehicleParams& vehicle,
                                         const TrajectoryGeneratorSettings& settings)
    : vehicle_(model::requireValid(vehicle)),
      s_(requireValid(settings)),
      discretizer_(model::hoverLinearization(vehicle), settings.discretization),
      dims_(makeDims(settings)),
      qp_(dims_),
      solver_(dims_, settings.solver),
      sol_(dims_),
      sol_prev_(dims_) {
  const int n = s_.horizon;
  for (int k = 0; k <= n; ++k) {
    auto& st = qp_.stage[static_cast<std::size_t>(k)];
    if (k < n) {
      st.bu.idx << iu::THETA_D, iu::PHI_D, iu::F;
    }
    if (k > 0) st.sx.idx << ix::VX, ix::VY, ix::THETA, ix::PHI, ix::PHI_L, ix::THETA_L;
  }
  applyLimits();
  // Size the solver's sub-problem workspaces now: the coupling pattern of A, B, Q, R does not
  // depend on the step, and without this the first plan would find it and allocate.
  discretiseModel(s_.step > 0.0 ? s_.step : s_.step_min);
  solver_.prepare(qp_);
  traj_.reserve(n + 1);
  arrival_weight_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  waypoints_.reserve(static_cast<std::size_t>(s_.max_waypoints));
  arrival_.reserve(static_cast<std::size_t>(s_.max_waypoints));
  legs_.reserve(static_cast<std::size_t>(s_.max_waypoints));
}

double TrajectoryGenerator::thrustMax() const noexcept {
  return std::min(s_.thrust_max_ratio * vehicle_.hoverThrust(), vehicle_.maxThrust());
}

void TrajectoryGenerator::applyLimits() {
  const double hover = vehicle_.hoverThrust();
  const int n = s_.horizon;
  for (int k = 0; k <= n; ++k) {
    auto& st = qp_.stage[static_cast<std::size_t>(k)];
    if (k < n) {
      st.bu.lower << -s_.tilt_max, -s_.tilt_max, s_.thrust_min_ratio * hover;
      st.bu.upper << s_.tilt_max, s_.tilt_max, thrustMax();
      st.R.setZero();
      st.R.diagonal() = s_.r;
      // w_t·(θ_d − θ)² as ½[x; u]ᵀ[Q Sᵀ; S R][x; u]: 2w_t on both diagonals, −2w_t across.
      st.S.setZero();
      st.R(iu::THETA_D, iu::THETA_D) += 2.0 * s_.tilt_rate_weight;
      st.R(iu::PHI_D, iu::PHI_D) += 2.0 * s_.tilt_rate_weight;
      st.S(iu::THETA_D, ix::THETA) = -2.0 * s_.tilt_rate_weight;
      st.S(iu::PHI_D, ix::PHI) = -2.0 * s_.tilt_rate_weight;
    }
    if (k > 0) {
      st.sx.lower << -s_.speed_max, -s_.speed_max, -s_.tilt_max, -s_.tilt_max, -s_.swing_max,
          -s_.swing_max;
      st.sx.upper << s_.speed_max, s_.speed_max, s_.tilt_max, s_.tilt_max, s_.swing_max,
          s_.swing_max;
      st.sx.Zl.setConstant(s_.soft_quadratic);
      st.sx.Zu.setConstant(s_.soft_quadratic);
      st.sx.zl.setConstant(s_.soft_linear);
      st.sx.zu.setConstant(s_.soft_linear);
    }
  }
  solver_.setSettings(s_.solver);
  discretizer_.setMethod(s_.discretization);
  current_dt_ = 0.0;  // re-discretise at the next plan
  have_prev_ = false;
}

std::string TrajectoryGenerator::checkWaypoints(std::span<const Waypoint> waypoints, double t_now,
                                                int max_waypoints) {
  std::ostringstream err;
  if (waypoints.empty()) return "no waypoints given: at least one is needed";
  if (waypoints.size() > static_cast<std::size_t>(max_waypoints)) {
    err << "too many waypoints: " << waypoints.size() << " given, allowed at most " << max_waypoints
        << " (TrajectoryGeneratorSettings.max_waypoints)";
    return err.str();
  }
  if (!std::isfinite(t_now)) {
    err << "current time t_now = " << t_now << " is not finite";
    return err.str();
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    if (!std::isfinite(w.t)) {
      err << "waypoint " << i << ": t = " << w.t << " is not finite";
    } else if (!w.position.allFinite()) {
      err << "waypoint " << i << ": position = (" << w.position.x() << ", " << w.position.y() << ", "
          << w.position.z() << ") is not finite";
    } else if (!std::isfinite(w.yaw)) {
      err << "waypoint " << i << ": yaw = " << w.yaw << " is not finite";
    } else if (w.t < t_now) {
      err << "waypoint " << i << ": t = " << w.t << " s is in the past: allowed t >= " << t_now
          << " s (the current time)";
    } else if (i > 0 && !(w.t > waypoints[i - 1].t)) {
      err << "waypoint " << i << ": t = " << w.t << " s does not come after waypoint " << i - 1
          << " (t = " << waypoints[i - 1].t << " s): allowed t > " << waypoints[i - 1].t
          << " s (times must strictly increase)";
    } else {
      continue;
    }
    return err.str();
  }
  return {};
}

bool TrajectoryGenerator::setWaypoints(std::span<const Waypoint> waypoints, double t_now) {
  if (auto e = checkWaypoints(waypoints, t_now, s_.max_waypoints); !e.empty()) {
    error_ = std::move(e);
    return false;
  }
  waypoints_.assign(waypoints.begin(), waypoints.end());
  arrival_.resize(waypoints_.size());
  legs_.resize(waypoints_.size());
  for (std::size_t i = 0; i < waypoints_.size(); ++i) arrival_[i] = waypoints_[i].t;
  anchored_ = false;  // the next plan anchors the pre-waypoint target and re-times
  have_prev_ = false;
  error_.clear();
  return true;
}

bool TrajectoryGenerator::setSettings(const TrajectoryGeneratorSettings& settings) {
  if (const FieldErrors errors = validate(settings); !errors.empty()) {
    error_ = "invalid TrajectoryGeneratorSettings: " + joinMessages(errors);
    return false;
  }
  if (settings.horizon != s_.horizon || settings.max_waypoints != s_.max_waypoints) {
    error_ = "TrajectoryGeneratorSettings.horizon and .max_waypoints size the buffers and cannot "
             "change after construction (construct a new generator)";
    return false;
  }
  s_ = settings;
  applyLimits();
  if (anchored_) retime(retime_t_);
  return true;
}

void TrajectoryGenerator::retime(double t_start) noexcept {
  const double a_full = vehicle_.gravity * std::tan(s_.tilt_max);
  const double az_full = std::max(thrustMax() - vehicle_.hoverThrust(), 1e-3) / vehicle_.totalMass();
  const double t_l = model::pendulumPeriod(vehicle_);
  const std::size_t n = waypoints_.size();
  Eigen::Vector3d prev = anchor_;
  double t_prev = t_start, yaw_prev = anchor_yaw_;
  for (std::size_t i = 0; i < n; ++i) {
    PathLeg& g = legs_[i];
    g.p0 = prev;
    g.p1 = waypoints_[i].position;
    g.t0 = t_prev;
    g.yaw0 = yaw_prev;
    g.yaw_change = wrapAngle(waypoints_[i].yaw - yaw_prev);
    g.d = (g.p1 - g.p0).norm();
    g.smooth = false;
    prev = g.p1;
    yaw_prev = waypoints_[i].yaw;
    t_prev = 0.0;  // set below
  }
  last_move_start_ = -kInf;
  double stretch_start = kNoEntry;  // start of the current stretch of moving legs, if from rest
  // Rest at both ends (the first leg and one after a hold start from rest; the last leg and
  // one before a hold end at rest): a smoothed rest-to-rest profile. Else the leg passes
  // through at constant speed.
  for (std::size_t i = 0; i < n; ++i) {
    PathLeg& g = legs_[i];
    const bool moves = g.d > kMoveEps;
    const bool rest_before = i == 0 || legs_[i - 1].d <= kMoveEps;
    const bool rest_after = i + 1 == n || legs_[i + 1].d <= kMoveEps;
    g.t0 = i == 0 ? t_start : arrival_[i - 1];
    const double asked = waypoints_[i].t - g.t0;
    const double t_yaw = std::abs(g.yaw_change) / s_.yaw_rate_max;
    double duration = std::max(asked, t_yaw);
    if (moves) {
      // Limits along the leg's direction: horizontal speed and acceleration, vertical ones.
      const Eigen::Vector3d e = (g.p1 - g.p0) / g.d;
      const double eh = e.head<2>().norm(), ez = std::abs(e.z());
      g.v_lim = std::min(eh > 1e-9 ? s_.speed_max / eh : kInf, ez > 1e-9 ? s_.vz_nominal / ez : kInf);
      const double a_lim = std::min(eh > 1e-9 ? a_full / eh : kInf, ez > 1e-9 ? az_full / ez : kInf);
      g.smooth = rest_before && rest_after;
      if (g.smooth) {
        // On time when the limits allow it (T_b shrinks to fit), else the nominal transfer:
        // retime_accel of the limit and a box of retime_settle pendulum periods.
        const double t_min = restToRestTime(g.d, g.v_lim, a_lim);
        const double t_nom = restToRestTime(g.d, g.v_lim, s_.retime_accel * a_lim) + s_.retime_settle * t_l;
        if (!(asked + 1e-9 >= t_min)) duration = std::max(t_nom, t_yaw);
        g.t_box = std::clamp(duration - t_min, 0.0, t_l);
        fitTrapezoid(g, duration - g.t_box);
      } else {
        const double t_min = std::max(g.d / g.v_lim, rest_before ? restToRestTime(g.d, g.v_lim, a_lim) : 0.0);
        duration = std::max(duration, t_min);
      }
    }
    arrival_[i] = g.t0 + std::max(duration, 0.0);
    g.t1 = arrival_[i];
    g.entry = kNoEntry;
    if (moves) {
      // A stretch of moving legs starts from rest after a hold that follows a move, the first
      // one when the vehicle was at rest at the anchor.
      const bool moved_before = last_move_start_ != -kInf;
      if (rest_before) stretch_start = (moved_before || anchored_at_rest_) ? g.t0 : kNoEntry;
      if (!g.smooth && g.t1 - g.t0 < 0.5 * t_l) g.entry = stretch_start;  // a path's sample
      last_move_start_ = g.t0;
    }
  }
}

void TrajectoryGenerator::fitTrapezoid(PathLeg& g, double T) noexcept {
  // The lowest acceleration that covers d in T with |v| <= v_lim: a triangle when its peak
  // speed 2d/T is within the limit, else cruise at v_lim.
  T = std::max(T, 1e-6);
  if (2.0 * g.d / T <= g.v_lim) {
    g.tau = 0.5 * T;
    g.acc = 4.0 * g.d / (T * T);
  } else {
    g.tau = std::max(T - g.d / g.v_lim, 1e-6);
    g.acc = g.v_lim / g.tau;
  }
  g.t_trap = T;
}

namespace {
// Trapezoidal speed profile from 0 to d (acceleration a for tau, cruise, deceleration for tau,
// total T) at time s: distance p and its time integral P.
void trapezoid(double a, double tau, double T, double d, double s, double& p, double& P) noexcept {
  const double V = a * tau;
  const double p_tau = 0.5 * a * tau * tau, P_tau = a * tau * tau * tau / 6.0;
  const double t2 = T - tau;
  const double p_t2 = p_tau + V * (t2 - tau), P_t2 = P_tau + p_tau * (t2 - tau) + 0.5 * V * (t2 - tau) * (t2 - tau);
  const double P_T = P_t2 + d * tau - a * tau * tau * tau / 6.0;
  if (s <= 0.0) {
    p = P = 0.0;
  } else if (s <= tau) {
    p = 0.5 * a * s * s;
    P = a * s * s * s / 6.0;
  } else if (s <= t2) {
    p = p_tau + V * (s - tau);
    P = P_tau + p_tau * (s - tau) + 0.5 * V * (s - tau) * (s - tau);
  } else if (s <= T) {
    const double r = T - s;
    p = d - 0.5 * a * r * r;
    P = P_t2 + d * (s - t2) - a / 6.0 * (tau * tau * tau - r * r * r);
  } else {
    p = d;
    P = P_T + d * (s - T);
  }
  (void)p_t2;
}
}  // namespace

double TrajectoryGenerator::legProgress(const PathLeg& g, double t) const noexcept {
  // Distance along the leg at t [m]: the trapezoid averaged over a box of t_box (a moving
  // average: it keeps the distance and the timing, bounds the acceleration's rate, and for
  // t_box = T_l leaves no swing at the end, the box filter's zero at the pendulum frequency).
  const double s = t - g.t0;
  if (s <= 0.0) return 0.0;
  if (s >= g.t1 - g.t0) return g.d;
  if (!g.smooth) return g.d * s / (g.t1 - g.t0);
  double p1, P1;
  trapezoid(g.acc, g.tau, g.t_trap, g.d, s, p1, P1);
  if (g.t_box <= 1e-9) return p1;
  double p0, P0;
  trapezoid(g.acc, g.tau, g.t_trap, g.d, s - g.t_box, p0, P0);
  return std::clamp((P1 - P0) / g.t_box, 0.0, g.d);
}

Eigen::Vector3d TrajectoryGenerator::pathPosition(double t) const noexcept {
  // The timed path: the anchor before the first leg, then leg by leg, the last waypoint after.
  if (waypoints_.empty()) return anchor_;
  const std::size_t n = waypoints_.size();
  if (t <= legs_[0].t0) return anchor_;
  const auto it = std::lower_bound(arrival_.begin(), arrival_.begin() + static_cast<long>(n), t);
  if (it == arrival_.begin() + static_cast<long>(n)) return waypoints_.back().position;
  const PathLeg& g = legs_[static_cast<std::size_t>(it - arrival_.begin())];
  if (g.d <= kMoveEps) return g.p1;
  return g.p0 + (g.p1 - g.p0) * (legProgress(g, t) / g.d);
}

bool TrajectoryGenerator::pathHoldsBeforeMove(double t) const noexcept {
  if (waypoints_.empty() || !(t < last_move_start_)) return false;
  if (t <= legs_[0].t0) return true;  // before the first leg
  // t is before the last moving leg starts, so within the legs: holding unless on a moving one.
  const auto it = std::lower_bound(arrival_.begin(), arrival_.begin() + static_cast<long>(waypoints_.size()), t);
  return legs_[static_cast<std::size_t>(it - arrival_.begin())].d <= kMoveEps;
}

double TrajectoryGenerator::pathYaw(double t) const noexcept {
  if (waypoints_.empty()) return anchor_yaw_;
  const std::size_t n = waypoints_.size();
  if (t <= legs_[0].t0) return anchor_yaw_;
  const auto it = std::lower_bound(arrival_.begin(), arrival_.begin() + static_cast<long>(n), t);
  if (it == arrival_.begin() + static_cast<long>(n)) return waypoints_.back().yaw;
  const PathLeg& g = legs_[static_cast<std::size_t>(it - arrival_.begin())];
  const double span = g.t1 - g.t0;
  const double f = span > 1e-9 ? std::clamp((t - g.t0) / span, 0.0, 1.0) : 1.0;
  return g.yaw0 + f * g.yaw_change;
}

int TrajectoryGenerator::waypointIndexAt(double t) const noexcept {
  // Last waypoint whose time has come (−1: before the first). Binary search: waypoints sorted.
  const auto it = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                   [](double tt, const Waypoint& w) { return tt < w.t; });
  return static_cast<int>(it - waypoints_.begin()) - 1;
}

Eigen::Vector3d TrajectoryGenerator::target(double t) const noexcept {
  if (waypoints_.empty()) return anchor_;
  const int i = waypointIndexAt(t);
  if (i < 0) return anchored_ ? anchor_ : waypoints_.front().position;
  return waypoints_[static_cast<std::size_t>(i)].position;
}

double TrajectoryGenerator::chooseStep(double t) const noexcept {
  if (s_.step > 0.0) return s_.step;
  const double tl = model::pendulumPeriod(vehicle_);
  const double t_last = arrival_.empty() ? t : arrival_.back();
  const double span = std::max(t_last - t, 0.0) + (s_.retime_settle + 2.0) * tl;
  return std::clamp(span / s_.horizon, s_.step_min, s_.step_max);
}

void TrajectoryGenerator::discretiseModel(double dt) noexcept {
  discretizer_.discretize(dt, model_d_);
  for (int k = 0; k < s_.horizon; ++k) {
    auto& st = qp_.stage[static_cast<std::size_t>(k)];
    st.A = model_d_.A;
    st.B = model_d_.B;
    st.b = model_d_.c;
  }
  current_dt_ = dt;
}

void TrajectoryGenerator::fillProblem(double t, double dt) noexcept {
  const int n = s_.horizon;
  if (dt != current_dt_) discretiseModel(dt);
  const model::Input u_h = model::hoverInput(vehicle_);
  // Stage costs: ½(x − x̄_k)ᵀQ(x − x̄_k) + ½(u − u_h)ᵀR(u − u_h). x̄_k is the timed path at t_k
  // (position, velocity) with the cable and the tilt at the angle a steady acceleration holds
  // them (θ_l = θ = a_x/g, φ_l = φ = −a_y/g): a state the hover model can follow, so the plan
  // tracks the path at every knot instead of trading position against swing.
  // Arrival costs ½·w_a·|p(x_k) − p(t_k)|²: each (re-timed) arrival t_i shares w_a between the
  // two knots around it by how near each is (s = (t_i − t)/dt, k0 = ⌊s⌋, α = s − k0: 1 − α on
  // k0, α on k0 + 1), aimed at the timed path there, which passes p_i at t_i. A waypoint between
  // two knots then pulls the plan neither early nor late, whatever the re-plans' phase. A path's
  // sample gets a smoothstep of w_a over the entry of its stretch (arrival_ramp, PathLeg::entry).
  std::fill(arrival_weight_.begin(), arrival_weight_.end(), 0.0);
  if (s_.arrival_weight > 0.0) {
    const double entry_time = s_.arrival_ramp * model::pendulumPeriod(vehicle_);
    for (std::size_t i = 0; i < waypoints_.size(); ++i) {
      const double s = (arrival_[i] - t) / dt;
      if (!(s > 0.0) || s > n) continue;  // already past, or beyond the horizon
      double w_a = s_.arrival_weight;
      if (s_.arrival_ramp > 0.0 && legs_[i].entry != kNoEntry) {
        const double x = std::clamp((arrival_[i] - legs_[i].entry) / entry_time, 0.0, 1.0);
        w_a *= x * x * (3.0 - 2.0 * x);
      }
      const int k0 = static_cast<int>(std::floor(s));
      const double alpha = s - k0;
      if (k0 >= 1) arrival_weight_[static_cast<std::size_t>(k0)] += (1.0 - alpha) * w_a;
      if (k0 + 1 <= n) arrival_weight_[static_cast<std::size_t>(k0) + 1] += alpha * w_a;
    }
  }
  // The path's v and a by central differences over one knot step: a waypoint path is piecewise
  // linear, and over ±dt its kinks average into the acceleration a knot can hold, the same at
  // any phase of the knots against the waypoints.
  const double h = dt, g = vehicle_.gravity;
  for (int k = 0; k <= n; ++k) {
    auto& st = qp_.stage[static_cast<std::size_t>(k)];
    const double tk = t + k * dt;
    const Eigen::Vector3d pm = pathPosition(tk - h), pc = pathPosition(tk), pp = pathPosition(tk + h);
    const Eigen::Vector3d v = (pp - pm) / (2.0 * h), acc = (pp - 2.0 * pc + pm) / (h * h);
    model::State xr = model::State::Zero();
    xr.head<3>() = pc;
    xr.segment<3>(ix::VX) = v;
    xr(ix::THETA_L) = xr(ix::THETA) = acc.x() / g;
    xr(ix::PHI_L) = xr(ix::PHI) = -acc.y() / g;
    st.Q.setZero();
    if (k < n) {
      st.Q.diagonal() = s_.q;
      st.r.noalias() = -(s_.r.asDiagonal() * u_h);
    } else {
      st.Q.diagonal() = s_.terminal_scale * s_.q;
      st.Q.diagonal().segment<5>(ix::VX).array() += s_.terminal_rate_weight;
      st.Q.diagonal().segment<2>(ix::THETA).array() += s_.terminal_rate_weight;
    }
    st.q.noalias() = -(st.Q.diagonal().asDiagonal() * xr);
    if (s_.hold_weight > 0.0 && k > 0 && pathHoldsBeforeMove(tk)) {
      // The UAV at the hold's point and the payload under it: w_h on the position and on the
      // payload's offset l·(φ_l, θ_l) from below the UAV (the reference there is 0).
      const double l = vehicle_.cable_length;
      st.Q.diagonal().head<3>().array() += s_.hold_weight;
      st.q.head<3>() -= s_.hold_weight * pc;
      st.Q(ix::PHI_L, ix::PHI_L) += s_.hold_weight * l * l;
      st.Q(ix::THETA_L, ix::THETA_L) += s_.hold_weight * l * l;
      st.q(ix::PHI_L) -= s_.hold_weight * l * l * xr(ix::PHI_L);
      st.q(ix::THETA_L) -= s_.hold_weight * l * l * xr(ix::THETA_L);
    }
    if (k < n) {  // the tilt-rate term's share of Q (no reference: the path's own rate is small)
      st.Q(ix::THETA, ix::THETA) += 2.0 * s_.tilt_rate_weight;
      st.Q(ix::PHI, ix::PHI) += 2.0 * s_.tilt_rate_weight;
    }
    if (const double w = arrival_weight_[static_cast<std::size_t>(k)]; w > 0.0) {
      st.Q.diagonal().head<3>().array() += w;
      st.q.head<3>() -= w * pc;
    }
  }
}

void TrajectoryGenerator::writeTrajectory(double t, double dt, double yaw0) noexcept {
  const int n = s_.horizon;
  traj_.t0 = t;
  traj_.dt = dt;
  traj_.count = n + 1;
  double yaw = yaw0;
  const double max_step = s_.yaw_rate_max * dt;
  for (int k = 0; k <= n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    traj_.x[i] = sol_.x[i];
    traj_.u[i] = sol_.u[std::min(i, static_cast<std::size_t>(n - 1))];
    if (k > 0) {
      const double goal = pathYaw(t + k * dt);
      yaw += std::clamp(wrapAngle(goal - yaw), -max_step, max_step);
    }
    traj_.yaw[i] = yaw;
  }
}

PlanInfo TrajectoryGenerator::plan(double t, const model::State& x0, double yaw0) noexcept {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  PlanInfo info;
  if (waypoints_.empty()) {
    info.status = PlanStatus::NoWaypoints;
    return info;
  }
  if (!std::isfinite(t) || !x0.allFinite()) {
    info.status = PlanStatus::BadState;
    return info;
  }
  // Heading to start from: given, else where the previous plan is now, else the first waypoint's.
  if (!std::isfinite(yaw0)) {
    model::State xs;
    model::Input us;
    if (!traj_.sample(t, xs, us, yaw0)) yaw0 = waypoints_.front().yaw;
  }
  if (!anchored_) {
    anchor_ = x0.head<3>();
    // Hovering at the first waypoint, within the fix's noise: there (start_radius).
    if ((waypoints_.front().position - anchor_).norm() <= s_.start_radius) anchor_ = waypoints_.front().position;
    anchor_yaw_ = yaw0;
    // The entry ramp is for a vehicle that starts the path from rest; one already flying when new
    // waypoints arrive (a stream of them) keeps the full arrival costs.
    anchored_at_rest_ = x0.segment<2>(ix::VX).norm() <= kRestSpeed;
    anchored_ = true;
    retime_t_ = t;
    retime(t);
  }
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    if (arrival_[i] > waypoints_[i].t + 1e-9) {
      ++info.retimed;
      info.max_delay = std::max(info.max_delay, arrival_[i] - waypoints_[i].t);
    }
  }
  const double dt = chooseStep(t);
  info.step = dt;
  fillProblem(t, dt);
  qp_.x0 = x0;

  // Warm start: the previous plan shifted to t (same waypoints and step, not too old).
  bool warm = false;
  if (have_prev_ && dt == prev_dt_ && t >= prev_t0_) {
    const long shift = std::lround((t - prev_t0_) / dt);
    if (shift < s_.horizon) {
      sol_ = sol_prev_;
      for (long i = 0; i < shift; ++i) qp::shiftSolution(sol_);
      sol_.x[0] = x0;
      warm = true;
    }
  }
  const qp::SolveInfo si = warm ? solver_.solveWarm(qp_, sol_) : solver_.solve(qp_, sol_);
  info.warm_started = warm;
  info.solver_status = si.status;
  info.iterations = si.iterations;
  info.solve_time = si.solve_time;
  if (si.status != qp::SolveStatus::Solved) {
    info.status = PlanStatus::SolverFailed;
    sol_ = sol_prev_;  // the working point is garbage now; keep the last good one
  } else {
    writeTrajectory(t, dt, yaw0);
    sol_prev_ = sol_;
    prev_t0_ = t;
    prev_dt_ = dt;
    have_prev_ = true;
    info.status = PlanStatus::Ok;
  }
  info.plan_time = std::chrono::duration<double>(Clock::now() - start).count();
  return info;
}

}  // namespace slung::control
