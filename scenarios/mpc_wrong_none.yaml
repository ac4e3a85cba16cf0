# Robustness of the MPC stack (docs/mpc.md): the nominal case (plant as told), the reference for the other three.
# The controller (filter, generator, MPC) is told the vehicle file's 0.5 kg payload on a 1 m cable;
# the `plant:` section sets what MuJoCo really flies. Same 5 m step, sensors and seed in the four
# mpc_wrong_*.yaml files: compare their metrics.json.
name: mpc_wrong_none
vehicle: ../config/f450.yaml
controller: mpc
duration: 15
seed: 6
reference:
  type: step
  from: [0, 0, 2]
  to: [5, 0, 2]
  time: 1
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}
  attitude: {rate: 100, noise_std: 0.005}

