#pragma once
// The simulated plant: MuJoCo rigid-body physics of UAV, cable and payload, plus the parts MuJoCo
// does not model — rotor speed dynamics with saturation and quadratic air drag in the wind.
#include "slung/sim/plant_params.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>

struct mjModel_;
struct mjData_;

namespace slung::sim {

/// Ground truth of the plant at one instant (world frame W, z up; SI units).
struct TruthState {
  double t = 0.0;                                          ///< [s]
  Eigen::Vector3d uav_position = Eigen::Vector3d::Zero();  ///< centre of mass [m]
  Eigen::Vector3d uav_velocity = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Quaterniond uav_orientation = Eigen::Quaterniond::Identity();  ///< R_WB
  Eigen::Vector3d uav_attitude = Eigen::Vector3d::Zero();  ///< (φ, θ, ψ) [rad], R = Rz·Ry·Rx
  Eigen::Vector3d uav_body_rates = Eigen::Vector3d::Zero();  ///< (p, q, r) in the body frame [rad/s]
  Eigen::Vector3d payload_position = Eigen::Vector3d::Zero();  ///< [m] (NaN-free zeros if none)
  Eigen::Vector3d payload_velocity = Eigen::Vector3d::Zero();  ///< [m/s]
  /// Cable angles (φ_l, θ_l) [rad] of the attachment→payload direction, docs/conventions.md convention:
  /// s_l − s_a = d·(−sin θ_l, sin φ_l·cos θ_l, −cos φ_l·cos θ_l).
  Eigen::Vector2d payload_angles = Eigen::Vector2d::Zero();
  Eigen::Vector2d payload_angle_rates = Eigen::Vector2d::Zero();  ///< (φ̇_l, θ̇_l) [rad/s]
  double cable_distance = 0.0;  ///< straight distance attachment → payload [m]
  double cable_tension = 0.0;   ///< force of the length limit(s) of the first segment [N], ≥ 0
  bool cable_taut = false;      ///< the first segment's length limit is active
  std::array<double, 4> rotor_thrust{};  ///< actual thrust of each rotor [N]
};

/// The vehicle at rest in a steady wind: nothing moves, every force balances.
struct RestingState {
  /// Cable angles (φ_l, θ_l) [rad]: the payload's gravity and drag ½ρC_dA|w|w along the cable.
  Eigen::Vector2d payload_angles = Eigen::Vector2d::Zero();
  /// UAV (roll φ, pitch θ) [rad] at the given heading: the thrust axis against gravity and the
  /// drag on UAV and payload together.
  Eigen::Vector2d uav_tilt = Eigen::Vector2d::Zero();
};
/// The resting state in the wind `wind` [m/s] in W at heading `yaw` [rad], with the drag the
/// plant applies (UAV and payload, by airspeed). Level and hanging straight down in still air.
RestingState restingState(const PlantParams& params, const Eigen::Vector3d& wind, double yaw);

class Plant {
 public:
  /// Validates the params, generates the MJCF and loads it. Throws std::invalid_argument on bad
  /// params and std::runtime_error if MuJoCo rejects the model.
  explicit Plant(const PlantParams& params);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Puts the UAV at rest at `position` with heading `yaw` [rad] and tilt (roll, pitch) [rad],
  /// the cable straight at full length at the angles (φ_l, θ_l) [rad] (0: hanging straight
  /// down), everything at rest, the rotors spinning at the speed that carries the whole weight
  /// at that tilt, time 0.
  void reset(const Eigen::Vector3d& position, double yaw = 0.0,
             const Eigen::Vector2d& payload_angles = Eigen::Vector2d::Zero(),
             const Eigen::Vector2d& tilt = Eigen::Vector2d::Zero());

  /// Commanded thrust of each rotor [N] (PX4 quad-X order); saturated to the rotor's range and
  /// followed with the first-order motor response.
  void setRotorCommands(const std::array<double, 4>& thrust);
  /// Wind velocity at the UAV and at the payload [m/s] in W (drag uses the airspeed).
  void setWind(const Eigen::Vector3d& at_uav, const Eigen::Vector3d& at_payload);
  /// Extra scripted forces in W [N] at the centres of mass, held until changed.
  void setExternalForces(const Eigen::Vector3d& on_uav, const Eigen::Vector3d& on_payload);

  /// Advances one physics step of params().timestep.
  void step();

  double time() const;
  TruthState truth() const;
  /// Orientation R_WB and body rates (p, q, r) [rad/s], cheap accessors for the inner loop.
  Eigen::Quaterniond orientation() const;
  Eigen::Vector3d bodyRates() const;
  bool hasPayload() const { return payload_body_ >= 0; }
  /// MuJoCo's warning counters summed (non-zero: the physics met a bad state).
  int warningCount() const;
  const PlantParams& params() const { return params_; }

  const mjModel_* model() const { return model_; }
  mjData_* data() const { return data_; }

 private:
  void applyAerodynamics();

  PlantParams params_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  int uav_body_ = -1, payload_body_ = -1;
  int uav_qpos_ = 0, uav_qvel_ = 0, payload_qpos_ = -1, payload_qvel_ = -1;
  int attach_site_ = -1, payload_site_ = -1, cable0_ = -1;
  std::array<double, 4> rotor_speed_{};  ///< [rad/s]
  std::array<double, 4> rotor_speed_cmd_{};
  Eigen::Vector3d wind_uav_ = Eigen::Vector3d::Zero(), wind_payload_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_uav_ = Eigen::Vector3d::Zero(), force_payload_ = Eigen::Vector3d::Zero();
};

}  // namespace slung::sim
