# The thesis's vehicle (Jiroušek 2023, ch. 2 and 6): a 2 kg F450-class quadrotor carrying a
# 0.5 kg payload on a 1 m cable. SI units. Format: io/include/slung/io/vehicle_yaml.hpp and the
# README's "Model" section. Every key of `vehicle:` is required.
vehicle:
  uav_mass: 2.0          # m_uav [kg]
  payload_mass: 0.5      # m_l [kg]
  cable_length: 1.0      # l [m]
  payload_drag: 0.0      # d [N*s/m], linear drag on the payload (the thesis gives no value)
  gravity: 9.81          # g [m/s^2]
  # Closed inner attitude loop G(s) = K/(T*s + 1) (thesis 2.7). The thesis identifies K, T by
  # regression on flight data but prints no values. pitch/roll identified on the simulator's
  # inner loop: slung sim scenarios/figure8.yaml --out out/f8 && slung identify out/f8/log.csv
  pitch: {gain: 1.021, time_constant: 0.163}
  roll: {gain: 1.013, time_constant: 0.154}
  yaw: {gain: 1.0, time_constant: 0.15}
# Swing estimator (Kalman filter) tuning: io/include/slung/io/estimator_yaml.hpp and the README's
# "State estimation" section. Every key is optional; these are the defaults except the latency.
estimator:
  process_std: [0.001, 0.001, 0.001, 0.001, 0.001, 0.1, 0.1, 0.1, 0.1, 0.1, 0.05, 0.05]
  position_std: [0.01, 0.01, 0.01]   # RTK GPS [m]
  attitude_std: [0.005, 0.005]       # (pitch, roll) [rad]
  position_latency: 0.05             # RTK GPS fix age when it arrives [s]
  estimate_force: true
  force_std: [0.05, 0.05, 0.05]      # [N/sqrt(s)]
  estimate_attitude_bias: false
  max_gap: 0.5                       # [s]
