#pragma once
// A closed loop for the estimator tests: a plant (linear or the nonlinear model), sensors at
// 100 Hz (attitude) and 10 Hz (position) with white noise, a slow PD position hold that flies on
// the filter's estimate, and the filter fed as the observer wrapper feeds it.
#include "slung/estimation/swing_estimator.hpp"
#include "slung/model/dynamics.hpp"
#include "slung/model/helpers.hpp"

#include <Eigen/Geometry>

#include <functional>
#include <random>

namespace slung::test {

struct LoopOptions {
  double duration = 10.0;        ///< [s]
  double dt = 0.01;              ///< controller tick [s]
  double position_noise = 0.01;  ///< [m]
  double attitude_noise = 0.005; ///< [rad]
  bool hold = true;              ///< PD position hold on the estimate (else hover thrust, level)
  unsigned seed = 3;
  /// Accelerometer noise [m/s²] at 100 Hz; negative: no accelerometer (needs Plant::specific_force).
  double accel_noise = -1.0;
};

/// Truth plant: advances over dt with input u. `measured_tilt` returns the attitude (θ, φ) the
/// sensor reports (before noise), `position` the UAV position.
struct Plant {
  std::function<void(double dt, const model::Input& u)> step;
  std::function<Eigen::Vector2d()> measured_tilt;
  std::function<Eigen::Vector3d()> position;
  /// Specific force a + g·e_z of the UAV in W [m/s²] (optional).
  std::function<Eigen::Vector3d()> specific_force = nullptr;
};

/// Runs the loop; calls `each(t)` after every tick.
inline void runLoop(estimation::SwingEstimator& kf, Plant& plant, const LoopOptions& o,
                    const std::function<void(double)>& each) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const model::VehicleParams& p = kf.params();
  const Eigen::Vector3d target = plant.position();
  double t = 0.0;
  int k = 0;
  while (t < o.duration - 1e-9) {
    const Eigen::Vector2d att = plant.measured_tilt();
    kf.updateAttitude(t, att(1) + o.attitude_noise * n(rng), att(0) + o.attitude_noise * n(rng), 0.0);
    if (o.accel_noise >= 0.0 && plant.specific_force) {
      // Body frame of the reported attitude (heading 0): f_b = R(φ, θ)ᵀ f_W.
      const Eigen::Matrix3d R = (Eigen::AngleAxisd(att(0), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(att(1), Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
      Eigen::Vector3d f = R.transpose() * plant.specific_force();
      for (int i = 0; i < 3; ++i) f(i) += o.accel_noise * n(rng);
      kf.updateSpecificForce(t, f, att(1), att(0), 0.0);
    }
    if (k % 10 == 0) {
      Eigen::Vector3d pos = plant.position();
      for (int i = 0; i < 3; ++i) pos(i) += o.position_noise * n(rng);
      kf.updatePosition(t, pos);
    }
    model::Input u = model::hoverInput(p);
    if (o.hold && kf.ready()) {
      const model::State x = kf.state();
      // Slow PD on the estimate, with the estimated force cancelled: enough to stay near hover.
      const Eigen::Vector3d f = kf.force();
      const double w = p.hoverThrust();
      u(model::iu::THETA_D) = 0.15 * (target.x() - x(model::ix::X)) - 0.3 * x(model::ix::VX) - f.x() / w;
      u(model::iu::PHI_D) = -(0.15 * (target.y() - x(model::ix::Y)) - 0.3 * x(model::ix::VY)) + f.y() / w;
      u(model::iu::F) = w + p.totalMass() * (1.0 * (target.z() - x(model::ix::Z)) - 1.5 * x(model::ix::VZ)) - f.z();
    }
    kf.predict(t, u);
    plant.step(o.dt, u);
    t += o.dt;
    ++k;
    each(t);
  }
}

}  // namespace slung::test
