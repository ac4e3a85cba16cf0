# Hover, then an impulse on the payload (thesis 6.4.2 / 6.5.1) with the MPC stack (filter state):
# goal: swing below 10 % of its peak within 2·T_l (4 s at 1 m).
name: mpc_impulse
vehicle: ../config/f450.yaml
controller: mpc
duration: 12
seed: 2
reference:
  type: waypoints
  points:
    - {t: 0, position: [0, 0, 2]}
disturbances:
  forces:
    - {type: impulse, target: payload, time: 3, impulse: [0.5, 0, 0], duration: 0.05}  # [N*s]
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005}
