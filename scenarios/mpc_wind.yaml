# Hover in 5 m/s wind with gusts, with the disturbance estimate in the MPC's prediction
# (offset-free goal: steady-state position error < 5 cm).
name: mpc_wind
vehicle: ../config/f450.yaml
controller: mpc
duration: 30
seed: 7
reference:
  type: waypoints
  points:
    - {t: 0, position: [0, 0, 2]}
disturbances:
  wind: {mean: [5, 0, 0], gust_std: [0.5, 0.5, 0.2], gust_time_constant: 2}
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005}
