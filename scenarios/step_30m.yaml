# A 30 m step (thesis 6.4.1): long enough that the velocity limit (4 m/s in the generator,
# the baseline's own shaper here) is active for a while.
name: step_30m
vehicle: ../config/f450.yaml
controller: se3
duration: 30
seed: 4
reference:
  type: step
  from: [0, 0, 2]
  to: [30, 0, 2]
  time: 1
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005}
