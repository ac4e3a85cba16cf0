# Hover with a 3° pitch and 2° roll offset in the flight controller's attitude estimate, with the
# disturbance estimate in the MPC's prediction (offset-free goal: steady-state error < 5 cm).
name: mpc_attitude_offset
vehicle: ../config/f450.yaml
controller: mpc
duration: 30
seed: 3
reference:
  type: waypoints
  points:
    - {t: 0, position: [0, 0, 2]}
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005, offset: [0.035, 0.052, 0]}
