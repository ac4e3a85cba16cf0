#pragma once
// Tuning of the swing estimator (swing_estimator.hpp). Every field has its unit and default;
// validate() lists what is out of range. Defaults are tuned for the shipped vehicle
// (config/f450.yaml) with the simulator's default sensors (RTK GPS 10 Hz / 1 cm / 50 ms,
// attitude 100 Hz / 0.005 rad); docs/estimation.md describes them.
//
// Noise is given as standard deviations: the measurement noise R = diag(std²) and the process
// noise as continuous-time white-noise intensities Q_c = diag(std²) on each state's derivative
// (units per √s), so the tuning does not depend on the step (thesis 5.2.1 tuned a per-step Q;
// its Table 5.1 ratios are the starting point: velocities and swing rates carry the noise).
#include "slung/common/validation.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/state.hpp"

#include <Eigen/Core>

namespace slung::estimation {

struct EstimatorSettings {
  /// Process noise on ẋ for the 12 model states in state.hpp order
  /// [x y z φ_l θ_l ẋ ẏ ż φ̇_l θ̇_l θ φ]; units [m, rad, m/s, rad/s] per √s, each ≥ 0.
  /// Velocities: unmodelled accelerations; swing rates: unmodelled load dynamics (the largest,
  /// as in the thesis); attitude: inner-loop mismatch.
  /// The swing rates' 0.05 is for smooth flight; knocks are left to the kick detector below.
  /// Near hover the horizontal velocity noise is scaled down (hover_* below).
  /// ż as ẋ, ẏ: the vertical is predicted from the thrust's vertical component and read by the
  /// accelerometer; with 0.1 each 10 Hz fix's noise went into ż, and the stiff vertical loop flew
  /// it as thrust chatter (envelope median |dF/dt| 45–60 N/s against 19–38 at 0.03).
  model::State process_std = (model::State() << 1e-3, 1e-3, 1e-3, 1e-3, 1e-3,  //
                              0.03, 0.03, 0.03, 0.05, 0.05, 0.05, 0.05).finished();

  /// Position fix noise per axis [m], > 0 (RTK GPS ≈ 0.01, motion capture ≈ 0.001).
  Eigen::Vector3d position_std = Eigen::Vector3d::Constant(0.01);
  /// Attitude estimate noise (θ, φ) [rad], > 0.
  Eigen::Vector2d attitude_std = Eigen::Vector2d::Constant(0.005);
  /// Accelerometer (specific force) noise per horizontal axis of W (x, y) [m/s²], > 0, when
  /// one is fused (updateSpecificForce): sensor noise and vibration after the flight
  /// controller's filtering. The attitude noise's share, g·attitude_std through the rotation
  /// into W, is added.
  Eigen::Vector2d specific_force_std = Eigen::Vector2d::Constant(0.2);
  /// ... and on the vertical axis [m/s²], > 0: above the horizontal value for the rotors' lag
  /// behind the commanded thrust (the filter predicts with the command) and the vibration.
  double specific_force_std_z = 0.5;
  /// The horizontal accelerometer is fused from this long after the filter became ready [s],
  /// ≥ 0; default 0 (from the first sample). With the at-rest start below the swing covariance
  /// is small from the start and the accelerometer is what keeps the swing and velocity
  /// estimates right while the fixes are few. A filter started without that prior
  /// (start_at_rest false) has a large covariance at first, and a sample taken in a hard
  /// manoeuvre then threw the swing estimate far (measured: 0.7 rad): a delay of about 1 s
  /// lets the fixes narrow it first.
  double specific_force_start_delay = 0.0;
  /// ... and only while the estimated tilt is below this [rad], > 0 (same reason; above the
  /// MPC's soft 0.5 rad: a tighter gate left the 2.5 m-cable step without it for seconds and
  /// cost 2 s of settling).
  double specific_force_max_tilt = 0.6;
  /// Learn the cable's tension from the accelerometer's vertical reading (cableTensionRatio(),
  /// swing_estimator.hpp) and let the cable pull with it instead of the told payload weight
  /// (default true): a payload whose mass is off by ±50 % is then estimated on its own pull.
  bool cable_tension_from_accelerometer = true;
  /// Time constant of that tension's low-pass [s], > 0; default 2: long against the rotors' lag
  /// and the thrust chatter of the first second (the command is the thrust it assumes; 0.1 s put
  /// their noise into the swing at the start), so what it learns is the payload's weight and the
  /// swing's mean pull rather than their swing-by-swing variation.
  double cable_tension_time_constant = 2.0;
  /// Age of a position fix when it arrives [s], ≥ 0 and < 1: the fix is modelled as
  /// p(t − τ) ≈ p(t) − τ·v(t), which removes the lag error at constant velocity.
  double position_latency = 0.0;

  /// Estimate a slowly varying force on the UAV in W [N] (wind, mass/thrust error, and an
  /// attitude offset the flight controller flies on, which acts exactly like a horizontal force).
  bool estimate_force = true;
  /// Random-walk intensity of that force (x, y, z) [N/√s], > 0 when enabled.
  Eigen::Vector3d force_std = Eigen::Vector3d(0.15, 0.15, 0.15);
  /// Gusts: the horizontal force walk's intensity is scaled by up to this factor [-], ≥ 1
  /// (1: off), while the accelerometer's horizontal innovations are larger than the
  /// filter predicts (their normalised square ν'S⁻¹ν is χ²(2), mean 2, in a filter that models
  /// its world). Gusts move the force on the UAV faster than force_std's walk follows (σ 1 m/s
  /// with 2 s of correlation is a few N/√s on the F450), and what the force does not take the
  /// swing estimate takes; a walk that fast in calm air takes a knock's first samples as force
  /// and the kick detector finds it late (docs/estimation.md). So the pace rises only while the
  /// innovations say so, and falls back when they no longer do. It cannot tell gusts from an
  /// accelerometer noisier than specific_force_std: tell the filter the sensor's real noise.
  /// Only with the accelerometer fused and estimate_force on; the vertical walk keeps force_std.
  /// A gap keeps the scale (the air is the same), a covariance reset returns it to 1.
  double force_adapt_max_scale = 4.0;
  /// Time constant of that scale [s], > 0: log(scale²) moves by (ν'S⁻¹ν − 2)/2 per
  /// this long (≥ −1 as ν'S⁻¹ν ≥ 0), one sample's term capped at 4 so that a knock (a few
  /// large innovations before the kick detector fits it) moves it little. 3 s: on the filter's
  /// linear model with the force walking 4× faster than told the scale reaches about 2 in a
  /// minute (10 s: 1.4); in calm air and after a knock it stays below 1.07.
  double force_adapt_time = 3.0;
  /// Estimate a constant bias of the reported attitude (θ, φ) relative to the attitude the
  /// inner loop achieves (reported = true + bias) [rad]. Off by default.
  bool estimate_attitude_bias = false;
  /// Random-walk intensity of that bias [rad/√s], > 0 when enabled.
  Eigen::Vector2d attitude_bias_std = Eigen::Vector2d::Constant(0.002);
  /// Estimate the offset (θ, φ) of the flight controller's attitude estimate in the body frame
  /// [rad], which its inner loop flies on (a mis-mounted or mis-levelled IMU): it tilts the
  /// thrust by the offset turned with the heading, so it acts as a force in W that turns with
  /// the UAV. f alone learns it again after every turn at force_std's pace (measured: a 3°
  /// offset and a half turn on a 5 m move left the UAV 3.6 s late); with these two states a
  /// turn tells the offset from the wind. Needs nothing at one heading (the sum is what f held).
  bool estimate_attitude_offset = true;
  /// Random-walk intensity of that offset [rad/√s], > 0 when enabled (a mounting is constant).
  Eigen::Vector2d attitude_offset_std = Eigen::Vector2d::Constant(0.001);

  /// Hover tuning (noise scheduling on the estimated horizontal speed v): the hover model's own
  /// error grows with the departure from hover, so the noise above is for flight; near hover the
  /// horizontal velocity random walk is scaled by hover_velocity_scale and the horizontal
  /// position noise by hover_position_scale, so that the velocity the MPC feeds back is smooth
  /// and the 10 Hz fixes' noise no longer keeps the payload swinging. Fully at v ≤ hover_speed,
  /// not at all from 2·hover_speed, linear in between; only while the accelerometer is fused
  /// (without it the fixes carry the swing alone). Both scales 1: one tuning everywhere.
  /// The price is a little more steady error in gusty wind (the force noise is left unscaled: scaling
  /// it too cost more); in flight the same values would double the figure-8's error against its
  /// plan, hence the schedule.
  double hover_speed = 0.5;            ///< [m/s], > 0
  double hover_velocity_scale = 0.5;   ///< (0, 1]
  double hover_position_scale = 3.0;   ///< ≥ 1

  /// The start: the filter's first covariance says "hovering at rest, the payload hanging"
  /// (start_at_rest, default true): velocities, swing and swing rates start at zero with the
  /// at_rest_* deviations below instead of initial_std's, the force and attitude offset with
  /// initial_std's (the force prior holds the lean at rest, see swing_estimator.hpp). That is how
  /// a flight starts: slung takes over from the autopilot's position hold. With initial_std's
  /// 1 m/s and 0.3 rad the first second's velocity and swing estimates were the noise of the
  /// first fixes, and the MPC acting on them swung a payload at rest (envelope: 0.075 rad median
  /// before the target moved, 0.025 rad on the true state). false: a start with nothing known
  /// (a vehicle taken over in flight, the payload swinging), as after a gap.
  bool start_at_rest = true;
  double at_rest_velocity_std = 0.1;     ///< ẋ, ẏ, ż at the start [m/s], > 0 (a hover's drift)
  double at_rest_swing_std = 0.05;       ///< φ_l, θ_l at the start [rad], > 0 (≈ the settled band)
  double at_rest_swing_rate_std = 0.1;   ///< φ̇_l, θ̇_l at the start [rad/s], > 0

  /// Initial standard deviations, each > 0: after a gap or a covariance reset, and at the start
  /// for the states start_at_rest leaves out (all of them when it is false).
  double initial_position_std = 1.0;    ///< [m] (replaced by position_std at the first fix)
  double initial_swing_std = 0.3;       ///< φ_l, θ_l [rad]
  double initial_velocity_std = 1.0;    ///< ẋ, ẏ, ż [m/s]
  double initial_swing_rate_std = 1.0;  ///< φ̇_l, θ̇_l [rad/s]
  double initial_attitude_std = 0.1;    ///< θ, φ [rad] (replaced by attitude_std at the first sample)
  double initial_force_std = 2.0;       ///< [N]
  double initial_attitude_bias_std = 0.05;  ///< [rad]
  double initial_attitude_offset_std = 0.05;  ///< [rad] (3°)

  /// Kick detection (a knock on the payload, a gust on it): the swing's process noise is tuned
  /// for smooth flight, so a sudden change of the swing rate would take seconds to show in the
  /// estimate. A GLR detector (jump_detector.hpp) fits "the swing rates jumped by ν at θ" to
  /// every measurement's innovations (position, attitude, accelerometer) for onsets θ in the
  /// last kick_window; once the best fit's log-likelihood ratio passes kick_threshold the
  /// estimate is corrected by the fitted jump, with its uncertainty added to the covariance.
  /// Without the accelerometer only with estimate_force on: a steady force the model cannot
  /// explain is otherwise fitted as jumps (measured: the estimate thrown to 180 rad).
  bool detect_kicks = true;
  /// On l = bᵀC⁻¹b, χ²(2)-distributed without a kick, > 0 (25: false-alarm probability 4e-6 per
  /// test; set on 60 s of sensor-noise hover without a false kick, see the tests).
  double kick_threshold = 25.0;
  /// Onsets considered [s] (18 hypotheses spread over it), > 0. With the accelerometer a kick
  /// is found within about 0.2 s, from 10 Hz fixes alone after about 1 s: 0.9 s covers both.
  double kick_window = 0.9;
  /// After the fit first passes kick_threshold it is applied this much later [s], ≥ 0, if
  /// still above: the onset is then better resolved (measured: 0.1 halved the worst case).
  double kick_confirm = 0.1;
  double kick_holdoff = 0.5;           ///< [s] between two kicks, ≥ 0
  /// A fitted jump larger than this [rad/s] (> 0) is not a knock but the model's own error
  /// (an unmodelled force, a wrong parameter): it is dropped. 3 rad/s is a 1.5 N·s blow on the
  /// shipped 0.5 kg payload on 1 m, five times the scenarios' kick.
  double kick_max_jump = 3.0;
  /// The detector watches only near hover (estimated tilt and horizontal speed below these),
  /// where the hover model predicts the acceleration well; in a manoeuvre its own linearisation
  /// error (thrust × tilt) makes the innovations one-signed too.
  double kick_max_tilt = 0.1;   ///< [rad], > 0
  double kick_max_speed = 1.0;  ///< [m/s], > 0

  /// A step longer than this [s] (> 0) is a gap: the prediction over it is not trusted, the swing
  /// and velocities are reset (status GapReset).
  double max_gap = 0.5;
  /// The transition matrix and Q_d are reused while the step differs from the previous one by
  /// at most this [s] (≥ 0; 0: recompute every time the step changes at all).
  double dt_reuse_tolerance = 1e-6;
  /// How each time update discretises the continuous model (ZOH is exact for a held input).
  model::Discretization discretization = model::Discretization::ZeroOrderHold;
};

/// Every violation of the ranges above (slung/common/validation.hpp); empty when valid, e.g.
/// {"position_std[2]", -1, "position_std[2] = -1 is out of range: must be > 0 m"}.
FieldErrors validate(const EstimatorSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const EstimatorSettings& requireValid(const EstimatorSettings& s);

}  // namespace slung::estimation
