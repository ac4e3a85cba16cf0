#pragma once
// Settings of the tracking MPC (thesis ch. 4 and 5.3): horizon, step, weights (Table 5.3), soft
// limits (Table 5.4), hard input limits, solver budget and fallback policy.
//
// MpcTuning (weights + limits) may be changed while the controller runs (thesis 6.6, see
// MpcController::setTuning); the rest is fixed at construction because it sizes the problem.
#include "slung/common/validation.hpp"
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"

#include <Eigen/Core>

namespace slung::control {

/// Diagonal stage weights of the tracking cost ½‖x − x_ref‖²_Q + ½‖u − u_ff‖²_R per MPC step.
struct MpcWeights {
  /// Q diagonal, state order of docs/conventions.md [x y z φ_l θ_l ẋ ẏ ż φ̇_l θ̇_l θ φ]; ≥ 0, finite.
  /// Default: thesis Table 5.3, diag(100, 100, 1000, 100, 100, 0…0).
  model::State q = (model::State() << 100, 100, 1000, 100, 100, 0, 0, 0, 0, 0, 0, 0).finished();
  /// R diagonal on (θ_d, φ_d, F); > 0, finite. Default: thesis Table 5.3, diag(50, 50, 0.01).
  model::Input r = model::Input(50.0, 50.0, 0.01);
  /// Terminal cost ½‖x_N − x_ref,N‖²_P with P = terminal_scale · P_LQR, P_LQR the solution of the
  /// discrete algebraic Riccati equation for (A, B, Q, R) at step T_d: the infinite-horizon
  /// cost-to-go, so the unconstrained MPC equals the LQR. 0 → no terminal cost beyond Q. ≥ 0.
  double terminal_scale = 1.0;
};

/// Constraints. Soft rows are exact-penalty slacks (cost ½·soft_quadratic·s² + soft_linear·s),
/// so the QP is always feasible (thesis 5.3.7).
struct MpcLimits {
  double tilt_max = 0.5;   ///< soft |θ_d|, |φ_d| ≤ tilt_max [rad] (Table 5.4), in (0, 1.2]
  double speed_max = 5.0;  ///< soft |ẋ|, |ẏ| ≤ speed_max [m/s] in the heading frame (Table 5.4), > 0
  /// Hard thrust range [thrust_min_ratio, thrust_max_ratio]·M_t·g [N]; 0 ≤ min < 1 < max.
  /// Default 0.3–1.5: the simulated F450 gives 38 N at most, 1.55 × its 24.5 N hover thrust.
  double thrust_min_ratio = 0.3;
  double thrust_max_ratio = 1.5;
  /// Tilt the command keeps where the thrust limit cannot lift the plan's vertical thrust at the
  /// plan's tilt [rad], in [0, 1.2] (above tilt_max: all of the tilt, which tilt_max bounds);
  /// default 0.3 (the vertical keeps cos 0.3 = 96 % of the
  /// limit): a reserve for the horizontal and the swing damping, as a flight controller's xy
  /// thrust margin (docs/mpc.md, "Command thrust").
  double tilt_reserve = 0.3;
  /// Quadratic weight Z of every soft row's slack, > 0; default 1e3 (1e4 made the interior
  /// point stall on long steps).
  double soft_quadratic = 1e3;
  /// Linear weight z of every soft row's slack, ≥ 0; default 1e3 (an exact penalty when larger
  /// than the row's multiplier).
  double soft_linear = 1e3;
};

/// What can change while running (MpcController::setTuning).
struct MpcTuning {
  MpcWeights weights;
  MpcLimits limits;
};

struct MpcSettings {
  int horizon = 100;  ///< N, stages [-], in [2, 400]; default 100
  /// Model step T_d [s] for stages 1..N−1: 0 or in [0.001, 1]; default 0, the thesis rule
  /// T_d = clamp(2.5·T_l/N, 20 ms, 150 ms).
  double step = 0.0;
  /// Controller tick [s], in (0, 0.1]; default 0.01 (100 Hz). Stage 0 lasts exactly one tick,
  /// so u_0 is the input applied until the next solve; the rest of the horizon uses T_d.
  double tick = 0.01;
  MpcTuning tuning;  ///< weights and limits (the part that may change while running)
  /// Put the disturbance estimate d̂ into the prediction (affine term b_k) for offset-free
  /// tracking; default true.
  bool use_disturbance = true;
  /// Warm-start each solve from the previous tick's solution, moved onto this tick's grid; default
  /// true (a cold start needs about three times the iterations). After a solve that was not
  /// `solved`, the next one starts cold.
  bool warm_start = true;
  int max_iterations = 30;    ///< QP iterations per tick [-], in [1, 1000]; default 30
  /// QP wall-time budget per tick [s], > 0 (inf: none); default 0.008 (thesis: 9 ms incl. filter).
  double time_limit = 0.008;
  /// QP KKT tolerances (stationarity, dynamics, bounds, complementarity), in (0, 1); default 1e-6.
  double tolerance = 1e-6;
  /// How long the previous plan may stand in for failed solves (SolverFallback) before the
  /// hover-safe command takes over (HoverFallback) [s], in [0, 10]; default 0.5.
  double fallback_max_age = 0.5;
};

/// Every weight or limit outside its range (slung/common/validation.hpp); empty when valid.
/// Fields: "weights.q.<state>", "weights.r.<input>", "weights.terminal_scale", "limits.<name>".
FieldErrors validate(const MpcTuning& t);
/// Same for the settings; the tuning's fields under "tuning.".
FieldErrors validate(const MpcSettings& s);
/// Throw ValidationError when validate() is not empty; return the argument.
const MpcTuning& requireValid(const MpcTuning& t);
const MpcSettings& requireValid(const MpcSettings& s);
/// The step T_d the settings give for this vehicle [s].
double mpcStepFor(const MpcSettings& s, const model::VehicleParams& p) noexcept;

}  // namespace slung::control
