# As estimator_noise_offset.yaml, with the disturbance states OFF (estimate_force: false).
# The Kalman filter with realistic sensor trouble: twice the default noise, a mis-mounted IMU
# (attitude offset 0.03 rad pitch, -0.02 rad roll: the flight controller flies on it) and 5 m/s
# of wind with gusts, on the common-flight step. The disturbance states are on (the vehicle
# file's tuning); estimator_noise_offset_no_dist.yaml is the same run with them off.
name: estimator_noise_offset_no_dist
vehicle: ../config/f450.yaml
controller: se3
duration: 15
seed: 3
reference:
  type: step
  from: [0, 0, 2]
  to: [0.5, 0, 2]
  time: 1                # [s]
disturbances:
  wind: {mean: [5, 0, 0], gust_std: [0.5, 0.5, 0.2], gust_time_constant: 2}   # [m/s]
sensors:
  position: {rate: 10, noise_std: 0.02, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.01, offset: [-0.02, 0.03, 0]}   # (roll, pitch, yaw) [rad]
  accelerometer: {rate: 100, noise_std: 0.3}
estimator:
  position_std: [0.02, 0.02, 0.02]
  attitude_std: [0.01, 0.01]
  specific_force_std: [0.3, 0.3]         # (x, y) [m/s^2]
  estimate_force: false
