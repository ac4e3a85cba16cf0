# As estimator_impulse.yaml with position (motion capture, 100 Hz, 1 mm) and attitude only.
# The Kalman filter after an impulse on the payload at hover (thesis 6.2.2): the kick at 3 s is
# not modelled; metrics.json's est_converge_time is the time, in pendulum periods T_l, until the
# angle error stays below 10 % of the peak true swing (the thesis: about 1.5 T_l).
name: estimator_impulse_mocap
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
  position: {rate: 100, noise_std: 0.001, latency: 0}   # motion capture
  attitude: {rate: 100, noise_std: 0.005}
  accelerometer: {enabled: false}
estimator: {position_std: [0.001, 0.001, 0.001], position_latency: 0}
