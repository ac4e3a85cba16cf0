# Hover, then an impulse on the payload along x (thesis 6.2.2, 6.4.2): the payload is kicked
# while the system is at rest; the closed loop has to damp the swing.
name: hover_impulse
vehicle: ../config/f450.yaml
controller: se3
duration: 15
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
