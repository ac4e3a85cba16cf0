#pragma once
// Sway-free trajectory generator (thesis 5.3.2, 5.3.5, 5.3.7, 5.3.8; experiment 6.3): a QP optimal
// control problem over a long horizon that turns timestamped waypoints into a feasible reference
// x_ref (12 states, docs/conventions.md order) and feed-forward inputs u_ff = [θ_d, φ_d, F] (absolute
// thrust [N]) on a uniform grid, written into a ReferenceTrajectory.
//
// Usage (the MPC, the simulator and `slung plan` do this):
//
//   #include "slung/control/trajectory_generator.hpp"
//   slung::model::VehicleParams vehicle;                 // validated in the constructor
//   slung::control::TrajectoryGeneratorSettings s;       // thesis defaults (Table 5.3, 5.4)
//   s.q(ix::PHI_L) = s.q(ix::THETA_L) = 1.0;    // e.g. the figure-8's lighter swing weights
//   slung::control::TrajectoryGenerator tg(vehicle, s);  // throws ValidationError (field,
//                                                         // value, allowed range); allocates
//   std::vector<Waypoint> wps = {{0.0, {0, 0, 2}, 0.0}, {7.5, {2, 0, 2}, 0.0}};
//   if (!tg.setWaypoints(wps, t_now)) std::cerr << tg.lastError() << '\n';   // setup path
//   PlanInfo info = tg.plan(t_now, x_hat);   // noexcept, allocation-free; ~tens of ms at N = 250
//   if (info.ok()) { const ReferenceTrajectory& ref = tg.trajectory(); ref.sample(t, x, u, yaw); }
//   // on failure tg.trajectory() still holds the previous plan; info.status says why.
//
// Deployment beside the 100 Hz loop: see trajectory_planner.hpp (worker thread, double-buffered plans,
// or a deterministic synchronous mode for the simulator).
//
// The optimal control problem (time grid t_k = t + k·T, k = 0..N):
//   min Σ_k ½(x_k − x̄_k)ᵀQ(x_k − x̄_k) + ½(u_k − u_h)ᵀR(u_k − u_h)
//       + Σ_waypoints ½·w_a·|p(x_{k_i}) − p_i|²                    (arrival cost, see below)
//       + ½(x_N − x̄_N)ᵀQ_N(x_N − x̄_N) + exact-penalty slack costs
//   s.t. x_0 = x0 (the current estimate), x_{k+1} = A_d x_k + B_d u_k + c_d (hover model, ZOH),
//        F_min ≤ F_k ≤ F_max, |θ_d|, |φ_d| ≤ tilt_max (hard: an input box can always be met),
//        |θ|, |φ| ≤ tilt_max, |ẋ|, |ẏ| ≤ speed_max, |φ_l|, |θ_l| ≤ swing_max on x_1..x_N (soft,
//        ℓ1 + ℓ2 penalised slacks: exact when the limits can be met).
//   x̄_k: the target at t_k (position of the latest waypoint whose time has come — a step
//   reference, before the first waypoint the position where the waypoints were received — with
//   the cable at rest), seen through a per-axis rate limit of speed_max starting at x0's
//   position: a far target then pulls no harder than the speed limit allows (without it a 30 m
//   step makes the position cost swamp the swing weight and the limits' multipliers exceed any
//   well-conditioned exact penalty); u_h = hover input (0, 0, M_t·g). Q = diag(q), R = diag(r)
//   (thesis Table 5.3 defaults), Q_N = terminal_scale·Q + terminal velocity weights (plan ends
//   at rest).
// Preview (5.3.8): a waypoint is where the UAV should BE at its time. The step target alone
// would put the plan halfway at t_i (a quadratic cost splits the error), so each waypoint also
// adds the arrival cost w_a at the knot of its (re-timed) arrival time.
// Re-timing: a waypoint the limits cannot reach in time gets a later arrival time (its target
// switch stays at the requested time, so the cost still tracks what the user asked for):
//   t'_i = max(t_i, t'_{i−1} + T_min(d_i)),  d_i the distance from the previous point,
//   T_min = d/v_nom when the previous segment is a move (dense waypoints: speed limit only),
//   T_min = rest-to-rest time of a trapezoidal profile with a_nom = retime_accel·g·tan(tilt_max)
//           and v_nom = speed_max horizontally (and vz_nominal vertically) when it starts from
//           rest (first waypoint, or after a hold), plus retime_settle·T_l so the swing can settle.
// PlanInfo reports how many waypoints were re-timed and the largest delay.
//
// The linear model is the hover linearisation at ψ = 0, so x_ref and u_ff are world-frame
// quantities at zero heading (θ tilts toward +x, φ toward −y); the heading reference is in the
// trajectory's `yaw` (rate-limited step of the waypoints' yaw). The speed limit is per axis
// (a box: the solver has no general linear rows), so a diagonal flight may reach √2·speed_max.
//
// Allocation: the constructor and setWaypoints()/setSettings() allocate; plan() does not, and
// never throws. Not thread-safe (trajectory_planner.hpp adds the threading).
#include "slung/control/controller.hpp"
#include "slung/control/reference_trajectory.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"
#include "slung/qp/ocp_qp.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <Eigen/Core>

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace slung::control {

/// Settings of the generator; the constructor validates them (validate()).
struct TrajectoryGeneratorSettings {
  int horizon = 250;  ///< N, knots 0..N [-], in [10, 2000]; default 250 (thesis Table 5.2)
  /// T [s]: 0 (automatic) or a fixed step in [0.01, 0.5]; default 0.1 (N·T = 25 s covers a 30 m
  /// step at 4 m/s with time to settle). Automatic: T = clamp((t'_last − t + settle)/N,
  /// step_min, step_max) with settle = retime_settle·T_l + 2·T_l, so the horizon covers every
  /// waypoint.
  double step = 0.1;
  double step_min = 0.04;  ///< lower clamp of the automatic step [s], in (0, 0.5]; default 0.04
  double step_max = 0.2;   ///< upper clamp of the automatic step [s], in [step_min, 0.5]; default 0.2
  /// Diagonal of Q in state order [x, y, z, φ_l, θ_l, ẋ, ẏ, ż, φ̇_l, θ̇_l, θ, φ], each ≥ 0;
  /// default (1 1 100 100 100 0…) (Table 5.3; the thesis's figure-8 used 1 on φ_l, θ_l).
  Eigen::Matrix<double, model::ix::N, 1> q =
      (Eigen::Matrix<double, model::ix::N, 1>() << 1, 1, 100, 100, 100, 0, 0, 0, 0, 0, 0, 0).finished();
  /// Diagonal of R on (θ_d, φ_d, F − M_t·g), each > 0; default (0.01 0.01 0.001) (Table 5.3).
  Eigen::Vector3d r{0.01, 0.01, 0.001};
  /// Q_N = terminal_scale·Q + terminal_rate_weight on the rates [-], ≥ 0; default 10.
  double terminal_scale = 10.0;
  /// Weight on the velocities, cable rates and tilt at the last knot, ≥ 0; default 100 (the
  /// plan ends at rest).
  double terminal_rate_weight = 100.0;
  /// w_a [1/m²] on the position at each waypoint's arrival knot, ≥ 0; default 30.
  double arrival_weight = 30.0;
  /// Entry of a sampled path [pendulum periods T_l of the told cable], ≥ 0. A waypoint that
  /// samples a path (its leg passes through, not rest-to-rest, and lasts less than T_l/2: dense
  /// waypoints, a figure-8) arriving τ after its stretch of moving legs started from rest gets
  /// the arrival cost w_a·s(τ / (arrival_ramp·T_l)), s the smoothstep 3x² − 2x³. From rest the
  /// payload cannot enter a moving path at once: the plan lags it while the cable leans, and
  /// full arrival costs make it catch up with more acceleration than the path asks, the first
  /// seconds then swinging harder than the rest. The lag is made up over the entry instead, at
  /// a larger position error there. A stretch starts from rest after a hold that follows a
  /// move; the first one when the vehicle's horizontal speed at the first plan after
  /// setWaypoints is ≤ 0.25 m/s (a vehicle already flying when new waypoints arrive keeps them).
  /// Steps, timed moves and waypoints T_l/2 or more apart keep the full cost. Default 2; 0: none.
  double arrival_ramp = 2.0;
  /// w_t [1/rad²] on (θ_d − θ)² + (φ_d − φ)² at every knot, ≥ 0: the step the inner loop is
  /// asked to make, i.e. the tilt rate times its time constant. Without it the tilt commands
  /// cost almost nothing (R's 0.01) and the plan may bang them ±tilt_max from knot to knot where
  /// that buys a few centimetres. Default 1.
  double tilt_rate_weight = 1.0;
  /// w_h [1/m²] on the position at every knot where the timed path holds still before a move
  /// (before the first waypoint's leg starts, and on a leg to the waypoint it is already at), ≥ 0:
  /// a hold is held. Without it the plan leaves early where starting a few centimetres ahead
  /// pays off in the tracking after the hold (measured on a figure-8 announced 2 s ahead: 9 cm
  /// and 0.09 rad of swing before the reference moved). Also on the payload's offset
  /// l·(φ_l, θ_l) from below the UAV there: a plan that pre-swings a long cable to meet the
  /// reference's first acceleration swings it 0.15 rad while the target holds. Default 300 (10× the
  /// arrival weight: the hold is kept to centimetres).
  double hold_weight = 300.0;
  /// A first waypoint within this distance of where the vehicle is at the first plan after
  /// setWaypoints [m], ≥ 0, is taken as reached: the timed path starts there, and the hold
  /// before a move is held. A vehicle hovering at its first waypoint is never exactly on it (a
  /// 1 cm fix is off by millimetres), and without this a leg of those millimetres is a
  /// rest-to-rest transfer: re-timed to a pendulum period (the whole reference 1.8 s late on a
  /// 2.8 m cable) and not a hold, so the plan pre-swings the payload for the first move (figure-8
  /// announced 2 s ahead: 0.04 rad before the target moves, held 0.003). The MPC removes the offset. Default
  /// 0.1 (the settling and on-time tolerance); 0: only an exact match.
  double start_radius = 0.1;
  /// Hard limit on |θ_d|, |φ_d| and soft limit on |θ|, |φ| [rad], in (0, 1.2]; default 0.3.
  double tilt_max = 0.3;
  double speed_max = 4.0;  ///< soft limit on |ẋ|, |ẏ| [m/s], > 0; default 4
  /// Soft limit on the cable angles |φ_l|, |θ_l| [rad], in (0, 1.2]; default 0.3. Not in the
  /// thesis: without it a far target (30 m) makes the position cost swamp the swing weight and
  /// the plan lets the load swing past the UAV's tilt; tilt_max keeps the load hanging along
  /// the thrust axis.
  double swing_max = 0.3;
  double thrust_min_ratio = 0.5;  ///< hard F ≥ ratio·M_t·g [-], in [0, 1); default 0.5
  double thrust_max_ratio = 1.5;  ///< hard F ≤ ratio·M_t·g (at most the vehicle's maxThrust()) [-], > 1; default 1.5
  /// Linear (ℓ1) weight of every soft row's slack, ≥ 0; default 1e3 (an exact penalty when it
  /// exceeds the row's multiplier). Same meaning as MpcLimits::soft_linear.
  double soft_linear = 1e3;
  /// Quadratic (ℓ2) weight of every soft row's slack, ≥ 0; default 1e2 (keeps the slack problem
  /// strictly convex). Same meaning as MpcLimits::soft_quadratic.
  double soft_quadratic = 1e2;
  /// Fraction of g·tan(tilt_max) used as the acceleration when re-timing [-], in (0, 1]; default 0.5.
  double retime_accel = 0.5;
  /// Swing settling margin when re-timing [pendulum periods T_l], ≥ 0; default 0.5.
  double retime_settle = 0.5;
  double vz_nominal = 1.5;    ///< vertical speed used for re-timing [m/s], > 0; default 1.5
  double yaw_rate_max = 1.0;  ///< heading reference rate limit [rad/s], > 0; default 1
  /// How the hover model is discretised; default model::kDefaultDiscretization.
  model::Discretization discretization = model::kDefaultDiscretization;
  /// Interior-point settings; default OcpQpSettings with max_iterations raised to 100 and
  /// warm_start_min 1e-5.
  qp::OcpQpSettings solver{};
  /// Waypoints kept at most [-] (setWaypoints rejects longer lists), in [1, 100000]; default 10000.
  int max_waypoints = 10000;

  TrajectoryGeneratorSettings() {
    solver.max_iterations = 100;
    solver.warm_start_min = 1e-5;
  }
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid. q and r
/// entries are named by state and input ("q.phi_l"), the solver's under "solver.".
FieldErrors validate(const TrajectoryGeneratorSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const TrajectoryGeneratorSettings& requireValid(const TrajectoryGeneratorSettings& s);

/// Outcome of plan().
enum class PlanStatus {
  Ok,              ///< new plan written to trajectory()
  NoWaypoints,     ///< setWaypoints() never succeeded: nothing to plan; previous plan kept
  BadState,        ///< x0 or t not finite; previous plan kept
  SolverFailed,    ///< the QP did not converge (see PlanInfo::solver_status); previous plan kept
};
/// "ok", "no_waypoints", "bad_state", "solver_failed".
std::string_view toString(PlanStatus s) noexcept;

/// What a plan() call did.
struct PlanInfo {
  PlanStatus status = PlanStatus::NoWaypoints;
  qp::SolveStatus solver_status = qp::SolveStatus::MaxIterations;
  int iterations = 0;
  double solve_time = 0.0;   ///< wall time of the QP solve [s]
  double plan_time = 0.0;    ///< wall time of the whole plan() (set-up + solve + output) [s]
  double step = 0.0;         ///< T used [s]
  bool warm_started = false; ///< the solve started from the previous plan, shifted
  int retimed = 0;           ///< waypoints whose arrival was moved later
  double max_delay = 0.0;    ///< largest arrival delay t'_i − t_i [s]
  bool ok() const { return status == PlanStatus::Ok; }
};

class TrajectoryGenerator {
 public:
  /// Throws ValidationError on a bad vehicle or bad settings.
  /// Allocates every buffer (QP data, solver workspace, two trajectories of N+1 knots).
  explicit TrajectoryGenerator(const model::VehicleParams& vehicle,
                               const TrajectoryGeneratorSettings& settings = {});

  /// Replaces the waypoints (setup path: allocates). Rejects an empty or too long list, NaN/∞,
  /// times that do not strictly increase and times before t_now [s]. On rejection returns
  /// false, keeps the old waypoints and sets lastError() (names the index, the value and the
  /// allowed range). The next plan() anchors the pre-waypoint target at its x0 and starts cold.
  bool setWaypoints(std::span<const Waypoint> waypoints, double t_now);
  const std::string& lastError() const { return error_; }
  /// The same checks without side effects; "" when acceptable.
  static std::string checkWaypoints(std::span<const Waypoint> waypoints, double t_now,
                                    int max_waypoints);

  /// Plans from state x0 at time t [s]: writes the new plan into trajectory() on success (knot 0
  /// at t, = x0). Warm-starts from the previous plan shifted to t when the waypoints did not
  /// change and the step is the same. yaw0 [rad]: the current heading the yaw reference starts
  /// from (NaN: the previous plan's heading at t, else the first waypoint's yaw).
  /// noexcept, allocation-free.
  PlanInfo plan(double t, const model::State& x0,
                double yaw0 = std::numeric_limits<double>::quiet_NaN()) noexcept;

  /// The latest successful plan (empty before the first). Valid until the next plan().
  const ReferenceTrajectory& trajectory() const { return traj_; }
  bool hasPlan() const { return !traj_.empty(); }

  /// Requested target position at time t [m] (step reference; before the first waypoint the
  /// anchor, i.e. the x0 position of the first plan after setWaypoints).
  Eigen::Vector3d target(double t) const noexcept;
  /// Waypoints in use and their (re-timed) arrival times t'_i [s].
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  const std::vector<double>& arrivalTimes() const { return arrival_; }

  /// Replaces the settings (weights and limits while running, thesis 6.6). horizon and
  /// max_waypoints must stay the same (they size the buffers). Returns false with lastError()
  /// when invalid; the next plan() uses them (cold start).
  bool setSettings(const TrajectoryGeneratorSettings& settings);
  const TrajectoryGeneratorSettings& settings() const { return s_; }
  const model::VehicleParams& vehicle() const { return vehicle_; }

 private:
  /// One leg of the timed path, from the previous waypoint (or the anchor) at t0 to waypoint i
  /// at its arrival t1: a smoothed rest-to-rest profile, or constant speed through.
  static constexpr double kNoEntry = -std::numeric_limits<double>::infinity();  // full arrival cost
  struct PathLeg {
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
    double t0 = 0.0, t1 = 0.0, d = 0.0;   // [s], [s], [m]
    double yaw0 = 0.0, yaw_change = 0.0;  // [rad]
    bool smooth = false;                  // rest-to-rest: trapezoid averaged over t_box
    double entry = kNoEntry;  // [s] start of the entry its arrival cost ramps in over (arrival_ramp)
    double v_lim = 0.0, acc = 0.0, tau = 0.0, t_trap = 0.0, t_box = 0.0;
  };
  void fitTrapezoid(PathLeg& g, double T) noexcept;
  double legProgress(const PathLeg& g, double t) const noexcept;
  Eigen::Vector3d pathPosition(double t) const noexcept;
  /// True when the timed path holds still at t and moves again later (a hold before a move).
  bool pathHoldsBeforeMove(double t) const noexcept;
  double pathYaw(double t) const noexcept;
  void applyLimits();
  /// Hard thrust limit [N]: thrust_max_ratio·M_t·g, at most the rotors' capacity maxThrust().
  double thrustMax() const noexcept;
  void retime(double t_start) noexcept;
  double chooseStep(double t) const noexcept;
  void discretiseModel(double dt) noexcept;  // A, B, b of every stage for step dt [s]
  void fillProblem(double t, double dt) noexcept;  // the stage costs of the plan from t [s], step dt [s]
  void writeTrajectory(double t, double dt, double yaw0) noexcept;
  int waypointIndexAt(double t) const noexcept;

  model::VehicleParams vehicle_;
  TrajectoryGeneratorSettings s_;
  model::ModelDiscretizer discretizer_;
  model::DiscreteModel model_d_;
  qp::OcpQpDims dims_;
  qp::OcpQp qp_;
  qp::OcpQpSolver solver_;
  qp::OcpQpSolution sol_;       // working solution (warm start in, result out)
  qp::OcpQpSolution sol_prev_;  // last successful solution (kept when a solve fails)
  ReferenceTrajectory traj_;
  std::vector<Waypoint> waypoints_;
  std::vector<double> arrival_;
  std::vector<PathLeg> legs_;
  std::vector<double> arrival_weight_;  // per knot: the arrival costs' share of w_a [1/m²]
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();
  double anchor_yaw_ = 0.0;
  bool anchored_ = false;
  bool anchored_at_rest_ = true;  // horizontal speed ≤ 0.25 m/s at the anchoring plan
  double retime_t_ = 0.0;       // time the arrivals were re-timed from
  double last_move_start_ = 0.0;  // start of the last leg that moves (-inf: none), set by retime
  double current_dt_ = 0.0;     // step the QP dynamics are discretised for (0: none yet)
  bool have_prev_ = false;      // sol_prev_ valid for warm start
  double prev_t0_ = 0.0, prev_dt_ = 0.0;
  std::string error_;
};

}  // namespace slung::control
