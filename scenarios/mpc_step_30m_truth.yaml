# The 30 m step of thesis 6.4.1 flown by the MPC stack (ground truth state): the generator's 4 m/s and the
# MPC's 5 m/s soft speed limits are active for most of the flight.
name: mpc_step_30m_truth
vehicle: ../config/f450.yaml
controller: mpc_truth
duration: 25
seed: 4
reference:
  type: step
  from: [0, 0, 2]
  to: [30, 0, 2]
  time: 1
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005}
