# Forward position step (thesis 6.2.1, the Kalman filter's "common flight"): sized so that the
# payload swings to about 0.4 rad under the SE(3) baseline (its agile shaper makes 0.5 m enough).
name: forward_step
vehicle: ../config/f450.yaml
controller: se3
duration: 15
seed: 3
reference:
  type: step
  from: [0, 0, 2]
  to: [0.5, 0, 2]
  time: 1                # [s]
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005}
