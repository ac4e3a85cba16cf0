# The MPC stack on the figure-8 of the thesis (6.5.1, Table 6.1): x = 10*sin(2*pi*t/20), y = 5*sin(4*pi*t/20) m at
# constant height, two laps, 0.5 kg on a 1 m cable. The MPC is judged on this one; `slung` with
# no arguments runs it. Format: docs/file-formats.md.
name: mpc_figure8
vehicle: ../config/f450.yaml
payload_mass: 0.5        # [kg]
cable_length: 1.0        # [m]
controller: mpc
duration: 50             # [s]: two 20 s laps + 3 s of ramps, then 7 s holding the centre
seed: 1
reference:
  type: figure8
  centre: [0, 0, 2]      # [m]
  amplitude: [10, 5]     # [m]
  period: 20             # [s] per lap
  laps: 2
  ramp: 3                # [s] speed ramp in and out (raised cosine): entered from hover. Without
                         # it the target starts at 4.4 m/s and the first seconds dominate the
                         # errors (tg_err_mean 0.405 m instead of 0.126 m)
sensors:
  position: {rate: 10, noise_std: 0.01, latency: 0.05}      # RTK GPS
  attitude: {rate: 100, noise_std: 0.005, offset: [0, 0, 0]} # flight controller estimate
