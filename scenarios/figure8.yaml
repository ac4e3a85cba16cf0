# The figure-8 of the thesis (6.5.1, Table 6.1): x = 10*sin(2*pi*t/20), y = 5*sin(4*pi*t/20) m at
# constant height, two laps, 0.5 kg on a 1 m cable. The MPC is judged on this one; `slung` with
# no arguments runs it. Format: docs/file-formats.md.
name: figure8
vehicle: ../config/f450.yaml
payload_mass: 0.5        # [kg]
cable_length: 1.0        # [m]
controller: se3
duration: 50             # [s]: two 20 s laps, then 10 s holding the centre
seed: 1
reference:
  type: figure8
  centre: [0, 0, 2]      # [m]
  amplitude: [10, 5]     # [m]
  period: 20             # [s] per lap
  laps: 2
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}      # RTK GPS
  attitude: {rate: 100, noise_std: 0.005, offset: [0, 0, 0]} # flight controller estimate
