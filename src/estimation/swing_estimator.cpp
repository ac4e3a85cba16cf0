#include "slung/estimation/swing_estimator.hpp"

#include "slung/estimation/heading.hpp"
#include "slung/model/attitude.hpp"
#include "slung/model/helpers.hpp"
#include "slung/model/linearization.hpp"
#include "slung/model/validation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace slung::estimation {

namespace ix = model::ix;
namespace iu = model::iu;

namespace {
/// The share cos θ·cos φ of a collective thrust that lifts at the tilt of z [-].
double liftShare(const SwingEstimator::AugState& z) noexcept {
  return std::cos(z(ix::THETA)) * std::cos(z(ix::PHI));
}
}  // namespace

SwingEstimator::SwingEstimator(const model::VehicleParams& params, const EstimatorSettings& settings)
    : params_(model::requireValid(params)), settings_(requireValid(settings)) {

  const double m_uav = params.uav_mass, l = params.cable_length, m_t = params.totalMass();
  // A force f on the UAV at hover (Lagrange equations, generalised force [f; 0] on q = [s; φ_l, θ_l]):
  // the UAV accelerates by f/m_uav horizontally and the cable angles by ±f/(m_uav·l) — the same
  // columns as the thrust tilt M_t·g·θ, M_t·g·(−φ). Vertically both bodies move: f_z/M_t.
  force_matrix_(ix::VX, 0) = 1.0 / m_uav;
  force_matrix_(ix::DTHETA_L, 0) = 1.0 / (m_uav * l);
  force_matrix_(ix::VY, 1) = 1.0 / m_uav;
  force_matrix_(ix::DPHI_L, 1) = -1.0 / (m_uav * l);
  force_matrix_(ix::VZ, 2) = 1.0 / m_t;

  const model::LinearModel lin = model::hoverLinearization(params);
  model::ContinuousLinear<kNumStates, iu::N> aug;
  aug.A.topLeftCorner<ix::N, ix::N>() = lin.A;
  // The offset's columns are the force columns turned by J(ψ) (setOffsetColumns); they need the
  // force columns in the transition even when f itself is not estimated (its covariance then 0).
  if (settings.estimate_force || settings.estimate_attitude_offset)
    aug.A.block<ix::N, 3>(0, iz::FX) = force_matrix_;
  aug.B.topRows<ix::N>() = lin.B;
  aug.c.head<ix::N>() = lin.c;
  A_ = aug.A;
  discretizer_ = model::Discretizer<kNumStates, iu::N>(aug, settings.discretization);

  Qc_.setZero();
  Qc_.diagonal().head<ix::N>() = settings.process_std.cwiseAbs2();
  if (settings.estimate_force) Qc_.diagonal().segment<3>(iz::FX) = settings.force_std.cwiseAbs2();
  if (settings.estimate_attitude_bias)
    Qc_.diagonal().segment<2>(iz::B_THETA) = settings.attitude_bias_std.cwiseAbs2();
  // Q_d of the offset is its own random walk only: A_ leaves its columns out (they turn with the
  // heading), which drops cross terms of order T²·σ_o² (σ_o = 0.001 rad/√s).
  if (settings.estimate_attitude_offset)
    Qc_.diagonal().segment<2>(iz::O_THETA) = settings.attitude_offset_std.cwiseAbs2();

  // The gust scale's share (forceNoiseScale()): the horizontal force walk alone.
  if (settings.estimate_force)
    Qc_force_.diagonal().segment<2>(iz::FX) = settings.force_std.head<2>().cwiseAbs2();

  Qc_hover_ = Qc_;
  const double v2 = settings.hover_velocity_scale * settings.hover_velocity_scale;
  Qc_hover_(ix::VX, ix::VX) *= v2;
  Qc_hover_(ix::VY, ix::VY) *= v2;

  Eigen::Matrix<double, kNumStates, 1> p0 = Eigen::Matrix<double, kNumStates, 1>::Zero();
  p0.segment<3>(ix::X).setConstant(settings.initial_position_std);
  p0.segment<2>(ix::PHI_L).setConstant(settings.initial_swing_std);
  p0.segment<3>(ix::VX).setConstant(settings.initial_velocity_std);
  p0.segment<2>(ix::DPHI_L).setConstant(settings.initial_swing_rate_std);
  p0.segment<2>(ix::THETA).setConstant(settings.initial_attitude_std);
  if (settings.estimate_force) p0.segment<3>(iz::FX).setConstant(settings.initial_force_std);
  if (settings.estimate_attitude_bias)
    p0.segment<2>(iz::B_THETA).setConstant(settings.initial_attitude_bias_std);
  if (settings.estimate_attitude_offset)
    p0.segment<2>(iz::O_THETA).setConstant(settings.initial_attitude_offset_std);
  P0_.setZero();
  P0_.diagonal() = p0.cwiseAbs2();
  P_start_ = P0_;
  if (settings.start_at_rest) {
    P_start_.diagonal().segment<3>(ix::VX).setConstant(settings.at_rest_velocity_std * settings.at_rest_velocity_std);
    P_start_.diagonal().segment<2>(ix::PHI_L).setConstant(settings.at_rest_swing_std * settings.at_rest_swing_std);
    P_start_.diagonal().segment<2>(ix::DPHI_L).setConstant(settings.at_rest_swing_rate_std * settings.at_rest_swing_rate_std);
  }

  // Position fix taken τ ago: p(t − τ) ≈ p(t) − τ·v(t).
  Hp_.setZero();
  Hp_.block<3, 3>(0, ix::X).setIdentity();
  Hp_.block<3, 3>(0, ix::VX) = -settings.position_latency * Eigen::Matrix3d::Identity();
  Ha_.setZero();
  Ha_(0, ix::THETA) = 1.0;
  Ha_(1, ix::PHI) = 1.0;
  if (settings.estimate_attitude_bias) {
    Ha_(0, iz::B_THETA) = 1.0;
    Ha_(1, iz::B_PHI) = 1.0;
  }
  // Accelerometer: the UAV's horizontal acceleration rows of the augmented model (the specific
  // force is a − g_W, whose horizontal part is a's). The attitude noise enters through the
  // rotation into W as g·δθ.
  // Vertically the same: a_z = (F − M_t·g + f_z − d·ż)/M_t of the lumped hover model (the cable
  // is taut, the payload moves with the UAV), so the reading gives the thrust actually delivered
  // — a saturated mixer, a thrust curve, a mass error — through f_z, within a few samples.
  Hf_ = aug.A.middleRows<3>(ix::VX);
  Df_ = aug.B.middleRows<3>(ix::VX);
  cf_ = aug.c.segment<3>(ix::VX);
  r_specific_force_.head<2>() = settings.specific_force_std.cwiseAbs2() +
                                (params.gravity * settings.attitude_std).cwiseAbs2();
  r_specific_force_(2) = settings.specific_force_std_z * settings.specific_force_std_z;
  r_position_ = settings.position_std.cwiseAbs2();
  r_position_hover_ = r_position_;
  r_position_hover_.head<2>() *= settings.hover_position_scale * settings.hover_position_scale;
  r_attitude_ = settings.attitude_std.cwiseAbs2();
  // A knock on the payload changes its velocity across the cable, i.e. the swing rates; the UAV's
  // velocity is untouched at the instant (the cable passes no impulse across itself).
  JumpDetector<kNumStates, 2, kKickHypotheses>::Directions E =
      JumpDetector<kNumStates, 2, kKickHypotheses>::Directions::Zero();
  E(ix::DPHI_L, 0) = 1.0;
  E(ix::DTHETA_L, 1) = 1.0;
  kicks_ = JumpDetector<kNumStates, 2, kKickHypotheses>(E);
  reset();
}

void SwingEstimator::reset() noexcept {
  z_.setZero();
  P_ = P_start_;
  u_ = model::hoverInput(params_);
  t_ = std::numeric_limits<double>::quiet_NaN();
  t_position_ = t_attitude_ = t_specific_force_ = t_;
  t_specific_force_fused_ = -1e300;
  yaw_ = 0.0;
  has_time_ = has_step_ = false;
  position_init_ = attitude_init_ = false;
  position_seen_ = attitude_seen_ = specific_force_seen_ = false;
  ready_seen_ = false;
  counters_ = {};
  kicks_.clear();
  kick_seen_ = -1.0;
  kick_last_ = -1e300;
  tension_ratio_ = 1.0;
  t_tension_ = 0.0;
  has_tension_ = false;
  force_scale2_ = 1.0;
}

void SwingEstimator::markReady() noexcept {
  if (ready_seen_ || !ready()) return;
  ready_seen_ = true;
  t_ready_ = t_;
  kick_last_ = t_;
}

bool SwingEstimator::watchingForKicks() const noexcept {
  return settings_.detect_kicks && ready_seen_ && (accelerometerInUse() || settings_.estimate_force);
}

void SwingEstimator::checkForKick() noexcept {
  if (!watchingForKicks()) {
    kicks_.clear();
    return;
  }
  const bool near_hover =
      std::max(std::abs(z_(ix::THETA)), std::abs(z_(ix::PHI))) < settings_.kick_max_tilt &&
      std::hypot(z_(ix::VX), z_(ix::VY)) < settings_.kick_max_speed;
  if (!near_hover) {
    kicks_.clear();  // the hover model's own error in a manoeuvre would read as a jump
    return;
  }
  if (t_ - kick_last_ < settings_.kick_holdoff) return;
  int i = -1;
  const double l = kicks_.best(&i);
  if (i < 0 || l < settings_.kick_threshold) {
    kick_seen_ = -1.0;
    return;
  }
  // Give the fit kick_confirm to settle: at the first crossing the onset is still uncertain, and
  // a jump fitted from the wrong onset is too small (measured: half the true one).
  if (kick_seen_ < 0.0) kick_seen_ = t_;
  if (t_ - kick_seen_ < settings_.kick_confirm) return;
  kick_seen_ = -1.0;
  kick_last_ = t_;
  // A fit beyond any plausible knock is the model's own error (an unmodelled force, a wrong
  // parameter) read as a jump. Dropped, and the hold-off restarts.
  if (!(kicks_.estimate(i).norm() <= settings_.kick_max_jump)) {
    kicks_.clear();
    ++counters_.kicks_rejected;
    return;
  }
  kicks_.apply(i, z_, P_);
  ++counters_.kicks_detected;
}

EstimatorStatus SwingEstimator::count(EstimatorStatus s) noexcept {
  switch (s) {
    case EstimatorStatus::Ok: ++counters_.ok; break;
    case EstimatorStatus::Initialised: ++counters_.initialised; break;
    case EstimatorStatus::RejectedNonFinite: ++counters_.rejected_non_finite; break;
    case EstimatorStatus::RejectedTimeBackwards: ++counters_.rejected_time_backwards; break;
    case EstimatorStatus::RepeatedTimestamp: ++counters_.repeated_timestamp; break;
    case EstimatorStatus::GapReset: ++counters_.gap_reset; break;
    case EstimatorStatus::CovarianceReset: ++counters_.covariance_reset; break;
  }
  return s;
}

void SwingEstimator::discretiseFor(double dt) noexcept {
  if (has_step_ && std::abs(dt - step_.dt) <= settings_.dt_reuse_tolerance) return;
  discretizer_.discretize(dt, step_);
  // Q_d = ∫₀ᵀ (I + Aτ) Q_c (I + Aτ)ᵀ dτ = Q_c T + (A Q_c + Q_c Aᵀ) T²/2 + A Q_c Aᵀ T³/3:
  // an integral of PSD terms, so PSD for any T; its error is O(T⁴‖A‖²).
  const auto integrate = [&](const Covariance& Qc, Covariance& Qd) {
    tmp_.noalias() = A_ * Qc;
    Qd = Qc * dt;
    Qd += (tmp_ + tmp_.transpose()) * (0.5 * dt * dt);
    Qd.noalias() += (tmp_ * A_.transpose()) * (dt * dt * dt / 3.0);
  };
  integrate(Qc_, Qd_);
  integrate(Qc_hover_, Qd_hover_);
  integrate(Qc_force_, Qd_force_);
  has_step_ = true;
}

Eigen::Matrix2d SwingEstimator::offsetForceMatrix(double yaw) const noexcept {
  // The reported world-aligned tilt is the true one + M(ψ)·o (heading.hpp, small angles:
  // θ_W = cψ·θ + sψ·φ, φ_W = −sψ·θ + cψ·φ); the thrust leans by −M(ψ)·o, the force
  // M_t·g·(−Δθ_W, Δφ_W) of the force prior.
  if (!settings_.estimate_attitude_offset) return Eigen::Matrix2d::Zero();
  const double w = params_.totalMass() * params_.gravity, c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d J;
  J << -w * c, -w * s,
       -w * s, w * c;
  return J;
}

void SwingEstimator::setOffsetColumns() noexcept {
  if (!settings_.estimate_attitude_offset) return;
  const Eigen::Matrix2d J = offsetForceMatrix();
  // Only the model's rows: Φ's force columns also hold f's own identity (f⁺ = f), which the
  // offset must not feed. The offset's own rows stay e_o (a random walk).
  step_.A.block<ix::N, 2>(0, iz::O_THETA).noalias() = step_.A.block<ix::N, 2>(0, iz::FX) * J;
  Hf_.block<3, 2>(0, iz::O_THETA).noalias() = Hf_.block<3, 2>(0, iz::FX) * J;
}

void SwingEstimator::thrustTiltCorrection(double dt, const AugState& z_before) noexcept {
  // The hover model tilts the told hover thrust M_t·g; a vehicle whose weight differs from the
  // told one (a payload mass error, read by f_z) holds W = M_t·g − f̂_z at rest and tilts that,
  // so the tilt's columns of the acceleration rows scale by W/(M_t·g) (Euler over the step: a
  // bilinear term the linear model cannot hold). The accelerometer's prediction tilts the thrust
  // held, which at rest is W: without this term the two disagreed by (W − M_t·g)·θ at a tilt
  // held against an attitude offset or wind, and the filter settled that by drifting its
  // position (a 3° offset and a payload 45 % lighter than told: 6 cm steady error; 2 cm with
  // it). Near hover only (the hover tuning's blend, flightBlend): in flight the collective's
  // excess over M_t·g is mostly the bank's (F_v/cos), and this term then takes out of f̂ the
  // hover model's tilt error that the MPC, on the same model, compensates through f̂ (measured:
  // the figure-8 tracks its plan 15–19 % worse with it in flight).
  if (!settings_.estimate_force) return;
  // The thrust that tilts is the collective F = F_v + F·(1 − cos θ̂·cos φ̂), where the hover model
  // lifts with F_v (heldInput) against M_t·g − f̂_z: F/(M_t·g) − 1, as the accelerometer's
  // prediction has it, with f̂_z's slow estimate in place of F's tick-to-tick chatter.
  const double lost_lift = u_(iu::F) * (1.0 - liftShare(z_before));
  const double ratio =
      std::clamp((lost_lift - z_before(iz::FZ)) / params_.hoverThrust(), -0.5, 0.5) * (1.0 - flightBlend());
  if (ratio == 0.0) return;
  z_.segment<5>(ix::VX).noalias() +=
      (dt * ratio) * (A_.block<5, 1>(ix::VX, ix::THETA) * z_before(ix::THETA) +
                      A_.block<5, 1>(ix::VX, ix::PHI) * z_before(ix::PHI));
}

void SwingEstimator::cablePullCorrection(double dt, const AugState& z_before) noexcept {
  const double excess = tension_ratio_ - 1.0;
  if (excess == 0.0) return;
  // The hover model's pull on the UAV is m_l·g·(−θ_l, φ_l); the rest of the tension pulls the
  // same way, and enters the UAV and the swing as any force on the UAV does (force_matrix_).
  const double w_l = params_.payload_mass * params_.gravity;
  const double fx = -excess * w_l * z_before(ix::THETA_L);
  const double fy = excess * w_l * z_before(ix::PHI_L);
  z_.head<ix::N>().noalias() += dt * (force_matrix_.col(0) * fx + force_matrix_.col(1) * fy);
}

void SwingEstimator::learnCableTension(double t, double f_z, double roll, double pitch) noexcept {
  if (!settings_.cable_tension_from_accelerometer) return;
  // The UAV's vertical balance: m_uav·f_z = F·n_z − T·cos φ_l·cos θ_l, with the thrust held
  // (the command: the rotors' lag and the noise average out over the time constant).
  const double n_z = std::cos(roll) * std::cos(pitch);
  const double hang = std::max(std::cos(z_(ix::THETA_L)) * std::cos(z_(ix::PHI_L)), 0.3);
  const double tension = (u_(iu::F) * n_z - params_.uav_mass * f_z) / hang;
  const double ratio = std::clamp(tension / (params_.payload_mass * params_.gravity),
                                  kTensionRatioMin, kTensionRatioMax);
  if (has_tension_) {
    const double a = std::min(1.0, (t - t_tension_) / settings_.cable_tension_time_constant);
    tension_ratio_ += a * (ratio - tension_ratio_);
  }
  has_tension_ = true;
  t_tension_ = t;
}

Eigen::Vector3d SwingEstimator::totalForce() const noexcept {
  Eigen::Vector3d f = force();
  f.head<2>() += offsetForceMatrix() * attitudeOffset();
  return f;
}

double SwingEstimator::flightBlend() const noexcept {
  // Without the accelerometer the position fixes carry the swing alone: trusting them less there
  // slows the convergence after a knock more than twofold.
  if (!accelerometerInUse()) return 1.0;
  const double v = std::hypot(z_(ix::VX), z_(ix::VY)), v0 = settings_.hover_speed;
  return std::clamp((v - v0) / v0, 0.0, 1.0);
}

void SwingEstimator::resetSwingAndVelocity() noexcept {
  // After a gap the open-loop prediction is meaningless: forget velocities and swing, keep the
  // last position, attitude and disturbance estimates as the mean, and start the covariance over.
  z_.segment<2>(ix::PHI_L).setZero();
  z_.segment<3>(ix::VX).setZero();
  z_.segment<2>(ix::DPHI_L).setZero();
  P_ = P0_;
}

EstimatorStatus SwingEstimator::advance(double t) noexcept {
  if (!has_time_) {
    t_ = t;
    has_time_ = true;
    return EstimatorStatus::Ok;
  }
  const double dt = t - t_;
  if (dt <= 0.0) return EstimatorStatus::Ok;
  t_ = t;
  if (dt > settings_.max_gap) {
    resetSwingAndVelocity();
    kicks_.clear();
    return EstimatorStatus::GapReset;
  }
  discretiseFor(dt);
  setOffsetColumns();
  tmp_.col(0) = z_;  // z⁺ = Φ z + Γ u + c_d, via a temporary to avoid aliasing
  z_.noalias() = step_.A.lazyProduct(tmp_.col(0));
  z_.noalias() += step_.B * heldInput(tmp_.col(0));  // the tilt at the step's start, as Φ's
  z_ += step_.c;
  thrustTiltCorrection(dt, tmp_.col(0));
  cablePullCorrection(dt, tmp_.col(0));
  const double blend = flightBlend();  // at the predicted speed
  tmp_.noalias() = step_.A.lazyProduct(P_);
  P_.noalias() = tmp_.lazyProduct(step_.A.transpose());
  // Q_d is linear in Q_c, so blending the two discretised noises blends the tunings exactly.
  if (blend >= 1.0) {
    P_ += Qd_;
  } else {
    P_ += Qd_hover_;
    if (blend > 0.0) P_ += blend * (Qd_ - Qd_hover_);
  }
  if (force_scale2_ > 1.0) P_ += (force_scale2_ - 1.0) * Qd_force_;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  if (!covarianceHealthy()) {
    return resetCovariance();
  }
  if (watchingForKicks()) {
    kicks_.propagate(step_.A);
    kicks_.open(t_, settings_.kick_window / kKickHypotheses);
  }
  return EstimatorStatus::Ok;
}

EstimatorStatus SwingEstimator::resetCovariance() noexcept {
  P_ = P0_;
  if (!z_.allFinite()) z_.setZero();
  kicks_.clear();  // the hypotheses followed the covariance just dropped
  force_scale2_ = 1.0;  // it was learned on the innovations of the covariance just dropped
  return EstimatorStatus::CovarianceReset;
}

bool SwingEstimator::covarianceHealthy() const noexcept {
  if (!P_.allFinite() || !z_.allFinite()) return false;
  for (int i = 0; i < kNumStates; ++i)
    if (P0_(i, i) > 0.0 && !(P_(i, i) > 0.0)) return false;
  return true;
}

template <int M>
bool SwingEstimator::fuse(const Eigen::Matrix<double, M, 1>& innovation,
                          const Eigen::Matrix<double, M, kNumStates>& H,
                          const Eigen::Matrix<double, M, 1>& r_diag,
                          Eigen::Matrix<double, M, M>* S_out) noexcept {
  const Eigen::Matrix<double, kNumStates, M> PHt = P_.lazyProduct(H.transpose());
  Eigen::Matrix<double, M, M> S = H.lazyProduct(PHt);
  S.diagonal() += r_diag;
  if (S_out) *S_out = S;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return false;
  // K = P Hᵀ S⁻¹ (S symmetric): solve S Kᵀ = H P.
  const Eigen::Matrix<double, kNumStates, M> K = llt.solve(PHt.transpose()).transpose();
  if (watchingForKicks()) kicks_.observe<M>(innovation, H, K, llt);
  z_.noalias() += K * innovation;
  // Joseph form P = (I − K H) P (I − K H)ᵀ + K R Kᵀ: stays PSD even with rounding in K. I − KH
  // differs from I by rank M, so it is applied as two rank-M updates (M·n² multiply-adds each,
  // not n³): T = P − K (H P), P = T − (T Hᵀ) Kᵀ + K R Kᵀ, with H P = (P Hᵀ)ᵀ as P is symmetric.
  // Fixed-size products throughout: Eigen's coefficient-based kernel, no packing.
  tmp_ = P_;
  tmp_.noalias() -= K.lazyProduct(PHt.transpose());
  const Eigen::Matrix<double, kNumStates, M> THt = tmp_.lazyProduct(H.transpose());
  P_ = tmp_;
  P_.noalias() -= THt.lazyProduct(K.transpose());
  P_.noalias() += (K * r_diag.asDiagonal()).lazyProduct(K.transpose());
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  checkForKick();
  return true;
}

EstimatorStatus SwingEstimator::predict(double t, const model::Input& u) noexcept {
  if (!std::isfinite(t) || !u.allFinite()) return count(EstimatorStatus::RejectedNonFinite);
  if (has_time_ && t < t_) return count(EstimatorStatus::RejectedTimeBackwards);
  const EstimatorStatus s = advance(t);
  u_ = u;
  return count(s);
}

EstimatorStatus SwingEstimator::predict(double t) noexcept {
  if (!std::isfinite(t)) return count(EstimatorStatus::RejectedNonFinite);
  if (has_time_ && t < t_) return count(EstimatorStatus::RejectedTimeBackwards);
  return count(advance(t));
}

EstimatorStatus SwingEstimator::updatePosition(double t, const Eigen::Vector3d& p) noexcept {
  if (!std::isfinite(t) || !p.allFinite()) return count(EstimatorStatus::RejectedNonFinite);
  if (position_seen_ && t == t_position_) return count(EstimatorStatus::RepeatedTimestamp);
  if (has_time_ && t < t_) return count(EstimatorStatus::RejectedTimeBackwards);
  EstimatorStatus s = advance(t);
  position_seen_ = true;
  t_position_ = t;
  if (!position_init_) {
    // First fix: take it as the position (with the fix's own variance), uncorrelated.
    z_.segment<3>(ix::X) = p - Hp_.block<3, 3>(0, ix::VX) * z_.segment<3>(ix::VX);
    P_.middleRows<3>(ix::X).setZero();
    P_.middleCols<3>(ix::X).setZero();
    P_.diagonal().segment<3>(ix::X) = r_position_;
    position_init_ = true;
    markReady();
    return count(s == EstimatorStatus::Ok ? EstimatorStatus::Initialised : s);
  }
  const Eigen::Vector3d innovation = p - Hp_ * z_;
  const double blend = flightBlend();
  const Eigen::Vector3d r =
      blend >= 1.0 ? r_position_ : Eigen::Vector3d(r_position_hover_ + blend * (r_position_ - r_position_hover_));
  if (!fuse<3>(innovation, Hp_, r) || !covarianceHealthy()) {
    return count(resetCovariance());
  }
  return count(s);
}

EstimatorStatus SwingEstimator::updateAttitude(double t, double roll, double pitch, double yaw) noexcept {
  if (!std::isfinite(t) || !std::isfinite(roll) || !std::isfinite(pitch) || !std::isfinite(yaw))
    return count(EstimatorStatus::RejectedNonFinite);
  if (attitude_seen_ && t == t_attitude_) return count(EstimatorStatus::RepeatedTimestamp);
  if (has_time_ && t < t_) return count(EstimatorStatus::RejectedTimeBackwards);
  EstimatorStatus s = advance(t);
  attitude_seen_ = true;
  t_attitude_ = t;
  yaw_ = yaw;
  const Eigen::Vector2d y = worldTiltFromBody(roll, pitch, yaw);  // (θ_W, φ_W)
  if (!attitude_init_) {
    z_(ix::THETA) = y(0) - z_(iz::B_THETA);
    z_(ix::PHI) = y(1) - z_(iz::B_PHI);
    for (int i : {static_cast<int>(ix::THETA), static_cast<int>(ix::PHI)}) {
      P_.row(i).setZero();
      P_.col(i).setZero();
    }
    P_(ix::THETA, ix::THETA) = r_attitude_(0);
    P_(ix::PHI, ix::PHI) = r_attitude_(1);
    // The force prior: the one the first tilt holds at rest (f = M_t·g·(−θ, φ), the cable hanging
    // along the thrust). A vehicle leaning into the wind, or flying on an attitude offset, starts
    // with that force known instead of learning it from the drift it causes (its covariance stays
    // the initial one, so a vehicle not at rest corrects it).
    if (settings_.estimate_force) {
      const double w = params_.totalMass() * params_.gravity;
      z_(iz::FX) = -w * z_(ix::THETA);
      z_(iz::FY) = w * z_(ix::PHI);
    }
    attitude_init_ = true;
    markReady();
    return count(s == EstimatorStatus::Ok ? EstimatorStatus::Initialised : s);
  }
  const Eigen::Vector2d innovation = y - Ha_ * z_;
  if (!fuse<2>(innovation, Ha_, r_attitude_) || !covarianceHealthy()) {
    return count(resetCovariance());
  }
  return count(s);
}

EstimatorStatus SwingEstimator::updateSpecificForce(double t, const Eigen::Vector3d& f_body, double roll,
                                                   double pitch, double yaw) noexcept {
  if (!std::isfinite(t) || !f_body.allFinite() || !std::isfinite(roll) || !std::isfinite(pitch) ||
      !std::isfinite(yaw))
    return count(EstimatorStatus::RejectedNonFinite);
  if (specific_force_seen_ && t == t_specific_force_) return count(EstimatorStatus::RepeatedTimestamp);
  if (has_time_ && t < t_) return count(EstimatorStatus::RejectedTimeBackwards);
  const EstimatorStatus s = advance(t);
  specific_force_seen_ = true;
  t_specific_force_ = t;
  if (!ready()) return count(s);
  const double tilt = std::max(std::abs(z_(ix::THETA)), std::abs(z_(ix::PHI)));
  if (tilt > settings_.specific_force_max_tilt) return count(s);
  // R = Rz(ψ)·Ry(θ)·Rx(φ): body → W.
  const Eigen::Matrix3d R = model::rotationFromEuler({roll, pitch, yaw});
  // The acceleration in W: specific force plus gravity (0, 0, −g).
  Eigen::Vector3d y = R * f_body;
  y.z() -= params_.gravity;
  setOffsetColumns();  // the heading may have changed since the last time update
  learnCableTension(t, y.z() + params_.gravity, roll, pitch);
  // The cable pulls the UAV with its tension, which the hover model takes as the told payload
  // weight m_l·g: scale the swing's columns by what the cable is seen to carry.
  Eigen::Matrix<double, 3, kNumStates> H = Hf_;
  H(0, ix::THETA_L) *= tension_ratio_;
  H(1, ix::PHI_L) *= tension_ratio_;
  Eigen::Vector3d predicted = H * z_ + Df_ * heldInput(z_) + cf_;
  // The hover model tilts the hover thrust; the thrust actually held tilts by the same angle
  // (the time update has the same term, thrustTiltCorrection).
  const double thrust_ratio = u_(iu::F) / params_.hoverThrust() - 1.0;
  predicted(0) += thrust_ratio * Hf_(0, ix::THETA) * z_(ix::THETA);
  predicted(1) += thrust_ratio * Hf_(1, ix::PHI) * z_(ix::PHI);
  const Eigen::Vector3d innovation = y - predicted;
  // Horizontally from specific_force_start_delay after ready (default at once: the at-rest start
  // keeps the swing covariance small; a wide start lets the fixes narrow it first, or a sample
  // taken in a hard manoeuvre throws the swing estimate far). Vertically from the start: the
  // vertical channel has no swing in it.
  const bool horizontal = t - t_ready_ >= settings_.specific_force_start_delay;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  const bool fused = horizontal ? fuse<3>(innovation, H, r_specific_force_, &S)
                                : fuse<1>(innovation.tail<1>(), H.bottomRows<1>(), r_specific_force_.tail<1>());
  if (!fused || !covarianceHealthy()) {
    return count(resetCovariance());
  }
  if (horizontal && accelerometerInUse())
    adaptForceNoise(innovation.head<2>(), S.topLeftCorner<2, 2>(), t - t_specific_force_fused_);
  t_specific_force_fused_ = t;
  return count(s);
}

void SwingEstimator::adaptForceNoise(const Eigen::Vector2d& nu, const Eigen::Matrix2d& S_h, double dt) noexcept {
  if (!settings_.estimate_force || settings_.force_adapt_max_scale <= 1.0) return;
  const Eigen::LLT<Eigen::Matrix2d> llt(S_h);
  if (llt.info() != Eigen::Success) return;
  const double nis = nu.dot(llt.solve(nu));  // χ²(2), mean 2, when the filter models its world
  if (!std::isfinite(nis)) return;
  // ≥ −1 by construction (nis ≥ 0); capped above so that a knock's few samples move it little.
  const double step = std::min(0.5 * (nis - 2.0), 4.0) * dt / settings_.force_adapt_time;
  const double max2 = settings_.force_adapt_max_scale * settings_.force_adapt_max_scale;
  force_scale2_ = std::clamp(force_scale2_ * std::exp(step), 1.0, max2);
}

model::Input SwingEstimator::heldInput(const AugState& z) const noexcept {
  // The hover model's F lifts straight up; the rotors' collective thrust lifts by its vertical
  // component F·cos θ·cos φ at the tilt held (the controller's command is tilt-compensated, so
  // that is the vertical thrust it planned). Without it the force estimate carried the banked
  // thrust's lost lift, which moves at the manoeuvre's pace and not the force's.
  model::Input u = u_;
  u(iu::F) *= liftShare(z);
  return u;
}

model::Input SwingEstimator::commandToInput(double roll_d, double pitch_d, double thrust) const noexcept {
  return inputFromCommand(roll_d, pitch_d, yaw_, thrust);
}

Eigen::Vector2d SwingEstimator::equivalentAttitudeOffset() const noexcept {
  const double w = params_.hoverThrust();
  const Eigen::Vector3d f = totalForce();
  return {-f.x() / w, f.y() / w};
}

}  // namespace slung::estimation
