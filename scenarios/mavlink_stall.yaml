# The position stream stalls for good 10 s into the run: `slung fly` must go to its hover
# fallback within autopilot.position_timeout, stop streaming, and the served PX4 vehicle must
# leave offboard for AUTO.LOITER within COM_OF_LOSS_T (tests/bridge/e2e_test.cpp).
name: mavlink_stall
vehicle: ../config/f450.yaml
controller: mpc
duration: 16
seed: 5
reference:
  type: waypoints
  points:
    - {t: 0, position: [0, 0, 2]}
sensors:
  position: {rate: 30, noise_std: 0.01, latency: 0.05, outages: [{from: 10, to: 3600}]}
  attitude: {rate: 100, noise_std: 0.005}
