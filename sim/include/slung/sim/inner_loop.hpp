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

struct InnerLoopParams {
  double rate_hz = 500.0;  ///< loop rate [Hz], 250–1000 like PX4's rate loop
  Eigen::Vector3d attitude_p{6.5, 6.5, 2.8};  ///< angle error → rate set-point [1/s] (PX4 MC_*_P)
  Eigen::Vector3d max_rate{3.8, 3.8, 3.5};    ///< rate set-point limit [rad/s] (≈ 220°/s)
  /// Rate PID on angular acceleration: α = Kp·e + Ki·∫e − Kd·ω̇; torque = J·α + ω×Jω.
  Eigen::Vector3d rate_p{20.0, 20.0, 10.0};  ///< [1/s]
  Eigen::Vector3d rate_i{10.0, 10.0, 5.0};   ///< [1/s²]
  Eigen::Vector3d rate_d{0.02, 0.02, 0.0};   ///< [-]
  Eigen::Vector3d integrator_limit{3.0, 3.0, 2.0};  ///< |Ki·∫e| limit [rad/s²]
  double derivative_cutoff_hz = 40.0;  ///< low-pass on the D term [Hz]
  /// Throws std::invalid_argument naming the field, value and allowed range.
  void validate() const;
};

class InnerLoop {
 public:
  /// `airframe` supplies the inertia and the rotor layout the flight controller is tuned for.
  InnerLoop(const InnerLoopParams& params, const PlantParams& airframe);

  /// Clears integrators and filters.
  void reset();

  /// One tick of period 1/rate_hz: attitude estimate R_WB (the flight controller's, offsets
  /// included), gyro body rates [rad/s], command → rotor thrusts [N]. A non-finite command is
  /// replaced by the last finite one (a flight controller ignores a bad set-point).
  std::array<double, 4> update(const control::Command& command, const Eigen::Quaterniond& attitude,
                               const Eigen::Vector3d& body_rates);

  double dt() const { return dt_; }
  const InnerLoopParams& params() const { return params_; }

 private:
  InnerLoopParams params_;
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
