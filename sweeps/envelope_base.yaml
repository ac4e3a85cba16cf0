# The base scenario of sweeps/envelope.yaml and sweeps/smoke.yaml (a scenario file: `slung sim`
# runs it as it is): the thesis's F450 hovering at 5 m at rest in the wind (tilted against it, the
# payload at its resting angle),
# RTK-grade position. Each group of a sweep sets its own reference; the sweep varies the rest.
name: envelope_base
vehicle: ../config/f450.yaml
controller: mpc
duration: 30
seed: 1
initial: {at_rest: true}
reference:
  type: waypoints
  points:
    - {t: 0, position: [0, 0, 5]}
disturbances:
  wind: {speed: 0, direction: 0, gust_std: [0, 0, 0], gust_time_constant: 2}
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}       # RTK GPS
  attitude: {rate: 100, noise_std: 0.005, offset: [0, 0, 0]}
estimator: {position_std: [0.01, 0.01, 0.01], position_latency: 0.05}
