#pragma once
// Asynchronous linear Kalman filter for the payload swing and the disturbances (thesis ch. 3 and
// 5.2, docs/conventions.md; disturbance estimation is what the thesis's 5.2.3 could not finish).
//
// State (kNumStates = 19): the 12 model states of state.hpp, then the disturbances
//   z = [x y z φ_l θ_l ẋ ẏ ż φ̇_l θ̇_l θ φ | f_x f_y f_z | b_θ b_φ | o_θ o_φ]
//   f [N]   force on the UAV in W, a random walk (wind, mass or thrust error);
//   b [rad] bias of the reported attitude: reported = (inner-loop attitude) + b (optional);
//   o [rad] offset of the flight controller's attitude estimate in the body frame (pitch, roll),
//           which its inner loop flies on (optional, on by default): the true world-aligned tilt
//           is the reported one − M(ψ)·o, so o acts as the force J(ψ)·o = M_t·g·diag(−1, 1)·M(ψ)·o
//           in W (M(ψ): body → world-aligned tilt at heading ψ, heading.hpp). At one heading it
//           is indistinguishable from f; a turn tells them apart (a 3° offset after a half turn
//           is a 2.8 N change of the force in W, which f's random walk took seconds to follow).
// Continuous model: ż = A_z·z + B_z·u + c_z with the model's hover linearisation
// (hoverLinearization, absolute thrust, c = −g at ż) and the force entering like thrust tilt:
//   ∂ẋ_dot/∂f_x = 1/m_uav, ∂θ̈_l/∂f_x = 1/(m_uav·l), ∂ÿ/∂f_y = 1/m_uav, ∂φ̈_l/∂f_y = −1/(m_uav·l),
//   ∂z̈/∂f_z = 1/M_t  (the Lagrange equations at hover; forceInputMatrix()).
// A force on the payload was considered and left out: at hover a steady payload force is
// indistinguishable from a UAV force plus a swing offset (the pair is unobservable), and the
// MPC needs only the UAV-equivalent force.
//
// Time update (thesis 5.2.2): every call carries a time stamp; the model is discretised for the
// actual interval (ZOH of [A B c], the input held since the previous call), process noise
// Q_d = ∫₀ᵀ (I + Aτ) Q_c (I + Aτ)ᵀ dτ (second-order in T, positive semi-definite by
// construction). Measurement updates fuse each sensor when it arrives, with its own noise, in
// Joseph form, and re-symmetrise: the covariance stays symmetric positive definite.
// Measurements: position y_p = p − τ·v (latency τ), attitude y_a = (θ_W, φ_W) + b (heading.hpp),
// and optionally the accelerometer's specific force rotated into W with the reported attitude,
// y_f = a + g·e_z = rows ẋ ẏ of (A z + B u + c), horizontal only: the UAV's acceleration, in which the
// cable's pull −(m_l g/m_uav)·θ_l appears directly instead of twice integrated (the frame of the
// reported attitude is the accelerometer's, so an attitude offset cancels out of y_f).
// The cable pulls with its tension T, not with the told payload weight m_l·g: a payload heavier
// than told pulls harder at the same angle, and the filter read the difference as swing (a 50 %
// heavier payload on a hard figure-8: swing estimates 0.5 rad off). The vertical specific force
// shows T (the UAV's vertical balance, with the thrust held), low-passed into
// cableTensionRatio() = T/(m_l·g), which scales the pull in y_f and in the time update.
//
// For the MPC: state() is x̂ in model coordinates (θ, φ = world-aligned tilt without the bias),
// and disturbanceTerm() = G·(f̂ + J(ψ)·ô) is an extra continuous affine term: predict with
// ẋ = A x + B u + (c + G·f̂), i.e. add it to c before discretising (or add the discretised
// c_d-equivalent to every stage's affine term).
//
// Lifetime: the constructor validates and sizes everything (may throw); every other member is
// noexcept and allocation-free. Before the first position fix and the first attitude sample the
// filter is not ready(); those first samples initialise their states directly.
#include "slung/estimation/estimator_settings.hpp"
#include "slung/estimation/estimator_status.hpp"
#include "slung/estimation/jump_detector.hpp"
#include "slung/model/discretization.hpp"
#include "slung/model/state.hpp"
#include "slung/model/vehicle_params.hpp"

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace slung::estimation {

/// Layout of the augmented state.
namespace iz {
enum : int { FX = model::ix::N, FY, FZ, B_THETA, B_PHI, O_THETA, O_PHI, N };
}  // namespace iz
inline constexpr int kNumStates = iz::N;  ///< 19

/// Counts of every status returned since construction (for logs and health checks).
struct EstimatorCounters {
  long ok = 0, initialised = 0, rejected_non_finite = 0, rejected_time_backwards = 0,
       repeated_timestamp = 0, gap_reset = 0, covariance_reset = 0;
  long kicks_detected = 0;  ///< swing-rate jumps detected and corrected (jump_detector.hpp)
  long kicks_rejected = 0;  ///< fits larger than kick_max_jump, not applied
};

class SwingEstimator {
 public:
  using AugState = Eigen::Matrix<double, kNumStates, 1>;
  using Covariance = Eigen::Matrix<double, kNumStates, kNumStates>;
  using ForceMatrix = Eigen::Matrix<double, model::ix::N, 3>;

  /// Validates params and settings; throws ValidationError naming each bad field.
  SwingEstimator(const model::VehicleParams& params, const EstimatorSettings& settings = {});

  /// Back to the state after construction (not ready, no time, hover input held, the start's
  /// covariance: EstimatorSettings::start_at_rest).
  void reset() noexcept;

  /// Time update to t [s] with the input held since the previous call, then holds `u` from t on.
  /// u = (θ_W,d, φ_W,d, F): world-aligned tilt command [rad] and collective thrust along body z [N]
  /// (the filter lifts with its vertical component at the estimated tilt; commandToInput converts
  /// a flight-controller command). The first call only sets the time.
  /// Same t as the filter's time: just replaces the held input.
  EstimatorStatus predict(double t, const model::Input& u) noexcept;
  /// Time update to t [s] with the held input.
  EstimatorStatus predict(double t) noexcept;

  /// Fuses a UAV position fix p [m] in W stamped t [s] (time update to t first).
  EstimatorStatus updatePosition(double t, const Eigen::Vector3d& p) noexcept;
  /// Fuses an attitude sample (roll φ, pitch θ, yaw ψ) [rad] stamped t [s]; the heading is kept
  /// for commandToInput and the tilt converted to world-aligned tilt (heading.hpp).
  EstimatorStatus updateAttitude(double t, double roll, double pitch, double yaw) noexcept;
  /// Fuses an accelerometer sample: specific force f [m/s²] in the body frame of the attitude
  /// (roll φ, pitch θ, yaw ψ) [rad] reported with it, stamped t [s]. Ignored (status Ok, time
  /// update only) until specific_force_start_delay after ready(), and while the estimated tilt
  /// exceeds specific_force_max_tilt.
  EstimatorStatus updateSpecificForce(double t, const Eigen::Vector3d& f_body, double roll,
                                      double pitch, double yaw) noexcept;

  /// Flight-controller command (roll_d, pitch_d [rad], thrust [N]) → model input at the last
  /// measured heading (inputFromCommand, heading.hpp).
  model::Input commandToInput(double roll_d, double pitch_d, double thrust) const noexcept;

  /// x̂ in model coordinates (state.hpp order).
  model::State state() const noexcept { return z_.head<model::ix::N>(); }
  /// Estimated payload angles (φ_l, θ_l) [rad].
  Eigen::Vector2d payloadAngles() const noexcept {
    return {z_(model::ix::PHI_L), z_(model::ix::THETA_L)};
  }
  /// f̂ [N] in W (zero when estimate_force is off): the force that does not turn with the UAV.
  Eigen::Vector3d force() const noexcept { return z_.segment<3>(iz::FX); }
  /// b̂ (θ, φ) [rad] (zero when estimate_attitude_bias is off).
  Eigen::Vector2d attitudeBias() const noexcept { return z_.segment<2>(iz::B_THETA); }
  /// ô (θ, φ) [rad] in the body frame: the offset the flight controller flies on (zero when
  /// estimate_attitude_offset is off).
  Eigen::Vector2d attitudeOffset() const noexcept { return z_.segment<2>(iz::O_THETA); }
  /// J(ψ) [N/rad] at the last measured heading: the force in W (x, y) an offset o flown on acts as.
  Eigen::Matrix2d offsetForceMatrix() const noexcept { return offsetForceMatrix(yaw_); }
  Eigen::Matrix2d offsetForceMatrix(double yaw) const noexcept;
  /// f̂ + J(ψ)·ô [N] in W: every force the UAV feels now, the offset's at the current heading.
  /// At one heading only this sum is observable; a turn splits it into f̂ and ô.
  Eigen::Vector3d totalForce() const noexcept;
  /// totalForce() read as the attitude offset (θ, φ) [rad], world-aligned, of a flight
  /// controller that flies on an offset estimate: (−F_x, F_y)/(M_t·g). Only one of "wind" and
  /// "offset" can be told apart from the measurements at one heading; this is the offset
  /// reading of the same force.
  Eigen::Vector2d equivalentAttitudeOffset() const noexcept;
  /// G·totalForce(): the continuous affine term the disturbances add to ẋ = A x + B u + c
  /// (12, state.hpp order).
  model::State disturbanceTerm() const noexcept { return force_matrix_ * totalForce(); }
  /// G [12×3]: how a force on the UAV [N] enters ẋ.
  const ForceMatrix& forceInputMatrix() const noexcept { return force_matrix_; }

  const AugState& augmentedState() const noexcept { return z_; }
  const Covariance& covariance() const noexcept { return P_; }
  /// The discrete model of the last time update, z⁺ = Φ·z + Γ·u + c_d, for its interval .dt
  /// (tests and analysis: the filter's own Φ; dt = 0 before the first time update).
  const model::DiscreteLinear<kNumStates, model::iu::N>& lastTransition() const noexcept { return step_; }
  /// Measurement matrices of a position fix (3 × 19, with the latency's −τ·v) and of an
  /// attitude sample (2 × 19, with the bias states when estimated).
  const Eigen::Matrix<double, 3, kNumStates>& positionMatrix() const noexcept { return Hp_; }
  const Eigen::Matrix<double, 2, kNumStates>& attitudeMatrix() const noexcept { return Ha_; }
  /// The cable's tension over the told payload weight m_l·g [-], low-passed over
  /// EstimatorSettings::cable_tension_time_constant (1 before the accelerometer's first sample,
  /// and with cable_tension_from_accelerometer off; clamped to [0.3, 3]).
  double cableTensionRatio() const noexcept { return tension_ratio_; }
  /// The horizontal force walk's intensity over force_std [-], in [1, force_adapt_max_scale]
  /// (EstimatorSettings::force_adapt_max_scale): above 1 in gusts.
  double forceNoiseScale() const noexcept { return std::sqrt(force_scale2_); }
  /// Filter time [s] (NaN before the first call).
  double time() const noexcept { return t_; }
  /// True once a position fix and an attitude sample have been fused.
  bool ready() const noexcept { return position_init_ && attitude_init_; }
  /// Last measured heading ψ [rad].
  double yaw() const noexcept { return yaw_; }
  const EstimatorCounters& counters() const noexcept { return counters_; }
  const EstimatorSettings& settings() const noexcept { return settings_; }
  const model::VehicleParams& params() const noexcept { return params_; }

  /// Starts from a known estimate at time t [s] (tests, a known start): sets the time, marks
  /// both sensors initialised and holds `u`. Not checked.
  void setEstimate(double t, const AugState& z, const Covariance& P, const model::Input& u) noexcept {
    z_ = z;
    P_ = P;
    u_ = u;
    t_ = t;
    has_time_ = position_init_ = attitude_init_ = true;
    markReady();
  }

 private:
  EstimatorStatus count(EstimatorStatus s) noexcept;
  EstimatorStatus advance(double t) noexcept;  // time update to t (t ≥ t_ checked by caller)
  void discretiseFor(double dt) noexcept;
  /// Sets the offset's columns of the transition (step_) and of the accelerometer's matrix (Hf_)
  /// for the last measured heading: the force columns times offsetForceMatrix().
  void setOffsetColumns() noexcept;
  /// Adds the weight's excess over the told M_t·g (−f̂_z), tilted, to the velocity and swing-rate
  /// rows over a time update of dt [s] from z_before.
  void thrustTiltCorrection(double dt, const AugState& z_before) noexcept;
  /// Adds the pull of the cable's tension beyond the told payload weight (cableTensionRatio())
  /// to the velocity and swing-rate rows over a time update of dt [s] from z_before.
  void cablePullCorrection(double dt, const AugState& z_before) noexcept;
  /// Low-passes the cable's tension seen in an accelerometer sample stamped t [s]: f_z the
  /// vertical specific force in W [m/s²], (roll, pitch) the reported attitude [rad].
  void learnCableTension(double t, double f_z, double roll, double pitch) noexcept;
  /// 0 near hover, 1 in flight, linear in between (EstimatorSettings::hover_speed); 1 while the
  /// accelerometer is not in use (the hover tuning needs it).
  double flightBlend() const noexcept;
  /// An accelerometer sample was fused in the last 0.1 s (10 samples at 100 Hz).
  bool accelerometerInUse() const noexcept { return t_ - t_specific_force_fused_ <= 0.1; }
  /// The kick detector runs: detect_kicks, ready, and the accelerometer in use or the force
  /// states on.
  bool watchingForKicks() const noexcept;
  void resetSwingAndVelocity() noexcept;
  /// Returns false when S is not positive definite; `S_out` (if given) receives the innovation's
  /// covariance S = H P Hᵀ + R before the update.
  template <int M>
  bool fuse(const Eigen::Matrix<double, M, 1>& innovation,
            const Eigen::Matrix<double, M, kNumStates>& H,
            const Eigen::Matrix<double, M, 1>& r_diag,
            Eigen::Matrix<double, M, M>* S_out = nullptr) noexcept;
  /// Moves forceNoiseScale() by one accelerometer sample's horizontal innovation ν (covariance
  /// S_h, the horizontal block of its S) over dt [s] since the previous one.
  void adaptForceNoise(const Eigen::Vector2d& nu, const Eigen::Matrix2d& S_h, double dt) noexcept;
  /// First time ready(): the start is like a kick (large covariance, one-signed innovations).
  void markReady() noexcept;
  /// Kick detector (EstimatorSettings::detect_kicks): applies the most likely swing-rate jump
  /// once its likelihood ratio passes kick_threshold, near hover and outside the hold-off.
  /// It fits every sensor's innovations. On position fixes alone it needs the force states: a
  /// steady force the model cannot explain is otherwise fitted as wrong jumps, and the estimate
  /// ends worse than without the detector.
  void checkForKick() noexcept;
  bool covarianceHealthy() const noexcept;
  /// After a non-finite or non-PSD covariance: P back to P0 (z zeroed if not finite), kick
  /// hypotheses dropped; returns CovarianceReset.
  EstimatorStatus resetCovariance() noexcept;

  model::VehicleParams params_;
  EstimatorSettings settings_;
  ForceMatrix force_matrix_ = ForceMatrix::Zero();
  model::Discretizer<kNumStates, model::iu::N> discretizer_;
  model::DiscreteLinear<kNumStates, model::iu::N> step_;  // Φ, Γ, c_d for step_.dt
  Covariance A_ = Covariance::Zero();   // continuous augmented A
  Covariance Qc_ = Covariance::Zero();  // continuous process noise intensity
  Covariance Qd_ = Covariance::Zero();  // discrete process noise for step_.dt
  Covariance Qc_hover_ = Covariance::Zero();  // the same near hover (hover_* scales)
  Covariance Qd_hover_ = Covariance::Zero();
  // The horizontal force walk's share of Qc_, apart: the gust scale multiplies it alone.
  Covariance Qc_force_ = Covariance::Zero();
  Covariance Qd_force_ = Covariance::Zero();  // ... discretised for step_.dt
  double force_scale2_ = 1.0;                 // forceNoiseScale()²
  Covariance P0_ = Covariance::Zero();       // nothing known: after a gap or a covariance reset
  Covariance P_start_ = Covariance::Zero();  // the start (start_at_rest: hovering at rest)
  Covariance tmp_ = Covariance::Zero();
  Eigen::Matrix<double, 3, kNumStates> Hp_ = Eigen::Matrix<double, 3, kNumStates>::Zero();
  Eigen::Matrix<double, 2, kNumStates> Ha_ = Eigen::Matrix<double, 2, kNumStates>::Zero();
  // Accelerometer, horizontal axes: y_f = Hf z + Df u + cf (+ the held thrust's tilt term).
  Eigen::Matrix<double, 3, kNumStates> Hf_ = Eigen::Matrix<double, 3, kNumStates>::Zero();
  Eigen::Matrix<double, 3, model::iu::N> Df_ = Eigen::Matrix<double, 3, model::iu::N>::Zero();
  Eigen::Vector3d cf_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_specific_force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_position_hover_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d r_attitude_ = Eigen::Vector2d::Zero();

  AugState z_ = AugState::Zero();
  Covariance P_ = Covariance::Zero();
  model::Input u_ = model::Input::Zero();  // held input; F is the collective thrust [N]
  /// u_ with F replaced by its vertical component at the tilt of z: the hover model's F.
  model::Input heldInput(const AugState& z) const noexcept;
  double t_ = 0.0;
  double t_position_ = 0.0;
  double t_attitude_ = 0.0;
  double t_specific_force_ = 0.0;
  double t_specific_force_fused_ = -1e300;  // last accelerometer sample fused [s]
  double t_ready_ = 0.0;  // first time ready() held [s]
  bool ready_seen_ = false;
  // A kick on the payload is a jump of the swing rates (φ̇_l, θ̇_l); 18 onsets in kick_window
  // (50 ms apart by default: with 75 ms the fitted jump depended on where the grid fell).
  static constexpr int kKickHypotheses = 18;
  JumpDetector<kNumStates, 2, kKickHypotheses> kicks_;
  double kick_seen_ = -1.0;     // when the best fit first passed kick_threshold (−1: not now) [s]
  double kick_last_ = -1e300;  // time of the last detected kick (or of the start) [s]
  double yaw_ = 0.0;
  // The cable's tension over the told payload weight, learned from the accelerometer.
  static constexpr double kTensionRatioMin = 0.3, kTensionRatioMax = 3.0;
  double tension_ratio_ = 1.0;
  double t_tension_ = 0.0;  // last sample that taught it [s]
  bool has_tension_ = false;
  bool has_time_ = false;
  bool has_step_ = false;
  bool position_init_ = false;
  bool attitude_init_ = false;
  bool position_seen_ = false;
  bool attitude_seen_ = false;
  bool specific_force_seen_ = false;
  EstimatorCounters counters_;
};

}  // namespace slung::estimation
