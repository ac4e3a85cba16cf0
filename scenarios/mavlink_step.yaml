# A 5 m step flown over MAVLink: `slung sim` serves this plant as a PX4 vehicle
# (--serve-mavlink) and `slung fly` flies it with the same waypoints (--mission this file), times
# counted from the take-over. Run on its own (`slung sim scenarios/mavlink_step.yaml`) it is the
# same step without the link, for comparison (docs/mavlink.md).
name: mavlink_step
vehicle: ../config/f450.yaml
controller: mpc
duration: 20
seed: 4
reference:
  type: waypoints
  points:
    - {t: 0, position: [0, 0, 2]}
    - {t: 1, position: [5, 0, 2]}
sensors:
  position: {rate: 30, noise_std: 0.01, latency: 0.05}   # PX4's LOCAL_POSITION_NED from RTK
  attitude: {rate: 100, noise_std: 0.005}
