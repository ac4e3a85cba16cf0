# The comparison of thesis 6.5.2: an infeasible step with a 2.5 m cable and no preview (the
# target jumps at t = 0). The general-purpose baseline reaches the target fast but leaves the
# payload swinging.
name: long_cable_step
vehicle: ../config/f450.yaml
cable_length: 2.5        # [m]
controller: se3
duration: 25
seed: 5
reference:
  type: step
  from: [0, 0, 4]
  to: [5, 0, 4]
  time: 0                # no preview: the vehicle starts at `from`, the target is `to` at once
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005}
