#pragma once
// The flight controller's inner loop, after PX4's mc_att_control / mc_rate_control: attitude
// error → body-rate set-point (P), body-rate PID → torque, mixer → rotor thrusts. It tracks the
// commanded attitude (φ_d, θ_d, ψ_d) and passes the collective thrust through. Its closed-loop
// pitch/roll response is close to the first-order model θ̇ = (K·θ_d − θ)/T (thesis 2.7, 5.1).
#include "slung/control/controller.hpp"
#include "slung/sim/mixer.hpp"
#include "slung/sim/plant_params.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace slung::sim {

/// Gains of the simulated flight controller (PX4 parameter names in brackets).
struct InnerLoopSettings {
  double rate_hz = 500.0;  ///< loop rate [Hz], in [250, 1000] like PX4's rate loop; default 500
  /// Angle error → rate set-point [1/s] (MC_*_P), each > 0; default (6.5, 6.5, 2.8).
  Eigen::Vector3d attitude_p{6.5, 6.5, 2.8};
  /// Rate set-point limit [rad/s], each > 0; default (3.8, 3.8, 3.5) (≈ 220°/s).
  Eigen::Vector3d max_rate{3.8, 3.8, 3.5};
  /// Rate PID on angular acceleration: α = Kp·e + Ki·∫e − Kd·ω̇; torque = J·α + ω×Jω.
  Eigen::Vector3d rate_p{20.0, 20.0, 10.0};  ///< Kp [1/s], each > 0; default (20, 20, 10)
  Eigen::Vector3d rate_i{10.0, 10.0, 5.0};   ///< Ki [1/s²], each ≥ 0; default (10, 10, 5)
  Eigen::Vector3d rate_d{0.02, 0.02, 0.0};   ///< Kd [-], each ≥ 0; default (0.02, 0.02, 0)
  /// |Ki·∫e| limit [rad/s²], each ≥ 0; default (3, 3, 2).
  Eigen::Vector3d integrator_limit{3.0, 3.0, 2.0};
  double derivative_cutoff_hz = 40.0;  ///< low-pass on the D term [Hz], > 0; default 40
};

/// Every setting outside its range (slung/common/validation.hpp); empty when valid.
FieldErrors validate(const InnerLoopSettings& s);
/// Throws ValidationError when validate(s) is not empty; returns s.
const InnerLoopSettings& requireValid(const InnerLoopSettings& s);

class InnerLoop {
 public:
  /// `airframe` supplies the inertia and the rotor layout the flight controller is tuned for.
  InnerLoop(const InnerLoopSettings& settings, const PlantParams& airframe);

  /// Clears integrators and filters.
  void reset();

  /// One tick of period 1/rate_hz: attitude estimate R_WB (the flight controller's, offsets
  /// included), gyro body rates [rad/s], command → rotor thrusts [N]. A non-finite command is
  /// replaced by the last finite one (a flight controller ignores a bad set-point).
  std::array<double, 4> update(const control::Command& command, const Eigen::Quaterniond& attitude,
                               const Eigen::Vector3d& body_rates);

  double dt() const { return dt_; }
  const InnerLoopSettings& settings() const { return settings_; }

 private:
  InnerLoopSettings settings_;
  Mixer mixer_;
  Eigen::Vector3d inertia_;
  double dt_;
  double thrust_max_total_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prev_rates_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d d_filtered_ = Eigen::Vector3d::Zero();
  bool first_ = true;
  control::Command last_good_{};
};

}  // namespace slung::sim
