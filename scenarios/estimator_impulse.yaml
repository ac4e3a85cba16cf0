# The Kalman filter after an impulse on the payload at hover (thesis 6.2.2): the kick at 3 s is
# not modelled; metrics.json's est_converge_time is the time, in pendulum periods T_l, until the
# angle error stays below 10 % of the peak true swing (the thesis: about 1.5 T_l).
name: estimator_impulse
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
  accelerometer: {rate: 100, noise_std: 0.2}
estimator: {}
