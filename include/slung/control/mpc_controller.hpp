#pragma once
// Tracking model predictive controller for the UAV with a slung load (thesis ch. 4, 5.3), on the
// OCP-QP solver of slung::qp.
//
// Problem solved every tick (absolute coordinates, heading-aligned frame H, see below):
//   min  Σ_{k=0}^{N−1} ½‖x_k − r_k‖²_{Q_k} + ½‖u_k − u_ff,k‖²_{R_k} + ½‖x_N − r_N‖²_P + slack cost
//   s.t. x_0 = x̂,  x_{k+1} = A_k x_k + B_k u_k + c_k + Γ_k d̂        (hover linearisation, ZOH)
//        F_min ≤ F_k ≤ F_max                                        (hard; F_max ≤ the
//                                                        vehicle's capacity maxThrust())
//        |θ_d,k|, |φ_d,k| ≤ tilt_max,  |ẋ_k|, |ẏ_k| ≤ speed_max        (soft, exact penalty)
// Time grid: stage 0 lasts one controller tick (10 ms) and stages 1..N−1 last T_d (thesis rule
// N·T_d ≈ 2.5·T_l), so u_0 is exactly the input held until the next tick and the horizon keeps its
// length. Costs scale with the stage length (Q_k, R_k = Q, R · Δt_k/T_d): without that the short
// first stage would get a fraction of its input weight's effect and a 5× weaker feedback.
// P solves the DARE for (A_Td, B_Td, Q, R), so without active limits the first input is the LQR
// feedback of this grid (tested). r_k, u_ff,k are the reference sampled at the knot times.
//
// Offset-free tracking: d̂ is a constant additive rate ẋ = f(x, u) + d̂ (e.g. wind force / mass on
// the velocity rows, an attitude offset on the tilt rows), held over the horizon; Γ_k = ∫₀^Δt_k
// e^{Aτ}dτ. Equilibria of the prediction then include the input that cancels it.
//
// Free heading: every horizontal quantity is rotated into the frame H yawed by ψ_ref(t): position,
// velocity, payload angles (as the small-angle vector of the cable's horizontal direction), UAV
// tilt (small-angle rotation of the tilt vectors; the reference x_ref, u_ff is world-aligned at
// ψ = 0 like the generator's). The command's roll/pitch are in H and its yaw is ψ_ref, so the
// flight controller's R = Rz(ψ_ref)Ry(θ_d)Rx(φ_d) is what the model assumed. The speed box is
// in H.
//
// Failure handling, in order: solver not `solved` (iteration or time budget, step failure) →
// SolverFallback: the last good plan evaluated at the current time with its first-stage Riccati
// feedback, u = u_plan(t) + K0·(x̂ − x_plan(t)), while it is younger than fallback_max_age →
// HoverFallback: LQR hold of the position where the fallback began, the payload taken as hanging
// when the swing estimate is out of range, the estimated vertical force held off in the thrust
// (with no usable UAV state: level, that thrust). Commands are clamped to the limits and always
// finite.
//
// Setup (constructor) allocates; update() and setTuning() allocate nothing and never throw.
// Not thread-safe: call setTuning() from the thread that calls update() (it applies at the next
// update()).
#include "slung/control/controller.hpp"
#include "slung/control/mpc_dare.hpp"
#include "slung/control/mpc_settings.hpp"
#include "slung/control/reference_trajectory.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"
#include "slung/qp/ocp_qp.hpp"
#include "slung/qp/ocp_qp_solver.hpp"

#include <string>
#include <vector>

namespace slung::control {

/// What one MPC tick needs.
struct MpcInput {
  double t = 0.0;  ///< now [s]
  /// State estimate in model coordinates (the filter's x̂): W-frame positions, velocities and
  /// payload angles, and the WORLD-ALIGNED tilt (θ_W, φ_W) of estimation/heading.hpp (the tilt
  /// that points the thrust the same way at ψ = 0), never the body Euler angles.
  model::State x = model::State::Zero();
  double yaw = 0.0;  ///< measured UAV heading ψ [rad] (held by the hover fallback)
  /// Disturbance d̂ as an additive rate on ẋ (the filter's disturbanceTerm(), same layout and
  /// frame as x). Used when settings.use_disturbance.
  model::State disturbance = model::State::Zero();
  /// The plan to track (world frame; its yaw gives ψ_ref). Must stay alive during update().
  const ReferenceTrajectory* reference = nullptr;
};

/// What one MPC tick did.
struct MpcOutput {
  Command command;
  Status status = Status::NotInitialised;
  qp::SolveStatus solver_status = qp::SolveStatus::MaxIterations;
  int iterations = 0;
  double solve_time_us = 0.0;  ///< QP wall time [µs]
  model::State x_ref = model::State::Zero();  ///< reference at now (world frame)
  double yaw_ref = 0.0;
  double frame_yaw = 0.0;  ///< yaw of the frame H the command refers to [rad]
};

/// The flight controller's command for a hover-model input u = (θ_d, φ_d, F) in the frame of
/// yaw frame_yaw [rad] (F: the vertical thrust [N]). Tilts clamped to ±tilt_max, F to
/// [thrust_min_ratio·hover_thrust, thrust_max], non-finite entries replaced by level and
/// hover_thrust. The command's thrust is the collective F/(cos θ·cos φ), at most thrust_max
/// [N]; where that would exceed it, the tilt is reduced in its own azimuth to
/// max(acos(F/thrust_max), min(tilt, tilt_reserve)) and the thrust is the most it may be.
/// noexcept, always finite (docs/mpc.md, "Command thrust").
Command commandForInput(const model::Input& u, const MpcLimits& limits, double hover_thrust, double thrust_max,
                        double frame_yaw) noexcept;

class MpcController {
 public:
  /// Hard thrust limit [N]: thrust_max_ratio·M_t·g, at most the rotors' capacity maxThrust().
  double thrustMax() const noexcept;
  /// Throws ValidationError (slung/common/validation.hpp) when the settings or the vehicle are
  /// invalid.
  MpcController(const model::VehicleParams& vehicle, const MpcSettings& settings = {});

  /// One tick. noexcept, allocation-free, always a finite command.
  MpcOutput update(const MpcInput& in) noexcept;

  /// Queues new weights/limits for the next update(); returns false and leaves the current
  /// tuning in place when they are invalid (message in *why if given; only then allocates).
  bool setTuning(const MpcTuning& tuning, std::string* why = nullptr) noexcept;
  const MpcTuning& tuning() const noexcept { return tuning_; }

  /// Solver settings (e.g. max_iterations 1 or a tiny time_limit to test fallbacks).
  FieldErrors setSolverSettings(const qp::OcpQpSettings& s) { return solver_.setSettings(s); }
  const qp::OcpQpSettings& solverSettings() const { return solver_.settings(); }

  const MpcSettings& settings() const noexcept { return settings_; }
  double step() const noexcept { return td_; }  ///< T_d [s]
  /// Horizon length in time, tick + (N−1)·T_d [s].
  double horizonTime() const noexcept { return settings_.tick + (settings_.horizon - 1) * td_; }
  /// The DARE solution of the current tuning (terminal cost before terminal_scale, LQR gain).
  const DareResult& lqr() const noexcept { return lqr_; }
  /// First-stage Riccati gain of the last successful solve (Δu_0 = K0·Δx_0), in frame H.
  const Eigen::MatrixXd& firstStageGain() const noexcept { return plan_K0_; }
  /// Discrete model of stage k (0: one tick, else T_d), frame H.
  const model::DiscreteModel& stageModel(int k) const noexcept { return k == 0 ? model0_ : model_; }
  /// The last QP (for inspection and tests).
  const qp::OcpQp& problem() const noexcept { return qp_; }
  const qp::OcpQpSolution& solution() const noexcept { return sol_; }

  /// Forgets the stored plan (e.g. after a reset of the estimator).
  void reset() noexcept;

 private:
  void applyTuning() noexcept;
  bool buildProblem(const MpcInput& in, double frame_yaw) noexcept;
  /// Moves the last solve's primal-dual point (sol_, knot times from warm_t_, frame warm_yaw_)
  /// onto the grid of a solve at time t in frame frame_yaw; false when it does not reach it
  /// (t before the last solve or past its horizon: solve cold).
  bool shiftWarmStart(double t, double frame_yaw) noexcept;
  /// commandForInput on this controller's limits, hover thrust and thrustMax().
  Command clampCommand(const model::Input& u, double frame_yaw) const noexcept;
  MpcOutput fallback(const MpcInput& in, bool state_ok, MpcOutput out) noexcept;

  model::VehicleParams vehicle_;
  MpcSettings settings_;
  MpcTuning tuning_;
  MpcTuning pending_;
  bool pending_valid_ = false;
  double td_ = 0.05;

  model::DiscreteModel model0_, model_;  ///< stage 0 (tick) and stages ≥ 1 (T_d)
  model::DiscreteLinear<model::ix::N, model::ix::N> gamma0_, gamma_;  ///< B = Γ for d̂
  DareResult lqr_;
  model::Input u_hover_ = model::Input::Zero();

  qp::OcpQp qp_;
  qp::OcpQpSolution sol_;
  qp::OcpQpSolver solver_;
  /// A, B, Q, R of qp_ differ from those of the last solve (setup, a new tuning): the next
  /// solve reads them; the others tell the solver only the vectors and bounds changed.
  bool matrices_changed_ = true;

  // Last good plan (frame H of that tick): knot times, states, inputs, feedback gain.
  bool plan_valid_ = false;
  double plan_frame_yaw_ = 0.0;
  std::vector<double> plan_t_;
  std::vector<model::State> plan_x_;
  std::vector<model::Input> plan_u_;
  Eigen::MatrixXd plan_K0_;

  // Hover fallback: the position held.
  bool hover_active_ = false;
  Eigen::Vector3d hover_hold_ = Eigen::Vector3d::Zero();
  double hover_yaw_ = 0.0;
  double last_good_frame_yaw_ = 0.0;

  // The point in sol_: the time and frame of the solve that left it there.
  bool warm_valid_ = false;
  double warm_t_ = 0.0;
  double warm_yaw_ = 0.0;
  // Scratch (sized at setup).
  std::vector<double> knot_t_;  ///< knot times of the problem being solved
  std::vector<model::State> ref_x_;
  std::vector<model::Input> ref_u_;
};

}  // namespace slung::control
