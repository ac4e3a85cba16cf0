# The Kalman filter in common flight (thesis 6.2.1): the SE(3) baseline flies the forward step
# that swings the payload to about 0.4 rad; the filter runs beside it (the `estimator:` section)
# and metrics.json reports est_err_mean/std/max against the true payload angles.
name: estimator_common_flight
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
  position: {rate: 10, noise_std: 0.01, latency: 0.05}     # RTK GPS
  attitude: {rate: 100, noise_std: 0.005}                  # flight controller estimate
  accelerometer: {rate: 100, noise_std: 0.2}               # flight controller IMU [m/s^2]
estimator: {}            # the vehicle file's tuning
