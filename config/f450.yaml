# The thesis's vehicle (Jiroušek 2023, ch. 2 and 6): a 2 kg F450-class quadrotor carrying a
# 0.5 kg payload on a 1 m cable. SI units. Format: docs/file-formats.md and
# io/include/slung/io/vehicle_yaml.hpp. Every key of `vehicle:` is required.
vehicle:
  uav_mass: 2.0          # m_uav [kg]
  payload_mass: 0.5      # m_l [kg]
  cable_length: 1.0      # l [m]
  payload_drag: 0.0      # d [N*s/m], linear drag on the payload (the thesis gives no value)
  gravity: 9.81          # g [m/s^2]
  # Thrust capacity: rotor_count x rotor_max_thrust [N] is the largest collective thrust (here
  # 38 N; the 2.5 kg hover takes 64 % of it). Every thrust limit of the MPC, the generator and
  # its re-timing is derived from it, and the simulator saturates its rotors at the same total.
  rotor_count: 4         # [-]
  rotor_max_thrust: 9.5  # [N] per rotor, at full throttle
  # Closed inner attitude loop G(s) = K/(T*s + 1) (thesis 2.7). The thesis identifies K, T by
  # regression on flight data but prints no values. pitch/roll identified on the simulator's
  # inner loop: slung sim scenarios/figure8.yaml --out out/f8 && slung identify out/f8/log.csv
  pitch: {gain: 1.021, time_constant: 0.163}
  roll: {gain: 1.013, time_constant: 0.154}
  yaw: {gain: 1.0, time_constant: 0.15}
# Swing estimator (Kalman filter) tuning: io/include/slung/io/estimator_yaml.hpp and
# docs/estimation.md. Every key is optional; these are the defaults except the latency.
estimator:
  process_std: [0.001, 0.001, 0.001, 0.001, 0.001, 0.03, 0.03, 0.03, 0.05, 0.05, 0.05, 0.05]
  position_std: [0.01, 0.01, 0.01]   # RTK GPS [m]
  attitude_std: [0.005, 0.005]       # (pitch, roll) [rad]
  position_latency: 0.05             # RTK GPS fix age when it arrives [s]
  estimate_force: true
  force_std: [0.15, 0.15, 0.15]      # [N/sqrt(s)]
  force_adapt_max_scale: 4           # gusts: the horizontal walk up to 4x as fast (1: off)
  force_adapt_time: 3                # [s]
  estimate_attitude_bias: false
  # The offset of the flight controller's attitude estimate (body frame) that its inner loop
  # flies on: a force in W that turns with the UAV, told apart from the wind by a turn.
  estimate_attitude_offset: true
  attitude_offset_std: [0.001, 0.001]   # [rad/sqrt(s)]
  max_gap: 0.5                       # [s]
  # The start: hovering at rest, the payload hanging (false: nothing known, initial_std's).
  start_at_rest: true
  at_rest_std: {velocity: 0.1, swing: 0.05, swing_rate: 0.1}   # [m/s], [rad], [rad/s]
# Tracking MPC (thesis ch. 4, 5.3; Table 5.3 weights, Table 5.4 limits): io/include/slung/io/mpc_yaml.hpp
# and docs/mpc.md. Every key is optional; these are the defaults. Weights are on
# the state [x y z phi_l theta_l vx vy vz dphi_l dtheta_l theta phi] (entries left out: default,
# here 0) and the input (theta_d, phi_d, thrust).
mpc:
  horizon: 100              # N [-], [2, 400]
  step: 0                   # T_d [s]: 0 = thesis rule clamp(2.5*T_l/N, 0.02, 0.15) (50 ms at 1 m)
  tick: 0.01                # controller tick = first stage [s] (100 Hz)
  weights:
    q: {x: 100, y: 100, z: 1000, phi_l: 100, theta_l: 100}   # [1/m^2], [1/rad^2]
    r: {theta_d: 50, phi_d: 50, thrust: 0.01}                # [1/rad^2], [1/N^2]
    terminal_scale: 1.0     # terminal cost = scale * DARE cost-to-go [-]
  limits:
    tilt_max: 0.5           # soft |theta_d|, |phi_d| [rad]
    speed_max: 5.0          # soft |vx|, |vy| in the heading frame [m/s]
    thrust_min_ratio: 0.3   # hard F >= ratio * M_t * g [-]
    thrust_max_ratio: 1.5   # hard F <= ratio * M_t * g [-]
    tilt_reserve: 0.3       # tilt kept when the thrust limit cannot lift at the plan's tilt [rad], [0, 1.2]
    soft_quadratic: 1000    # l2 penalty on a soft-limit slack
    soft_linear: 1000       # l1 (exact) penalty on a soft-limit slack
  use_disturbance: true     # filter's force estimate in the prediction (offset-free)
  warm_start: true          # start from the last tick's solution, moved to this tick's grid
  max_iterations: 30        # QP iterations per tick
  # time_limit: 0.008       # QP wall-time budget per tick [s]; left unset so that the
  #                         # simulator keeps none (a run then depends on its seed only)
  tolerance: 1.0e-6         # QP KKT tolerances
  fallback_max_age: 0.5     # shifted previous plan used for at most this long, then hover [s]
# Sway-free trajectory generator (thesis 5.3.2, 5.3.5, 5.3.7, 5.3.8; Table 5.3 weights):
# io/include/slung/io/mpc_yaml.hpp and docs/mpc.md. Every key is
# optional; these are the defaults.
generator:
  horizon: 250              # N [-]
  step: 0.1                 # T [s]: 0 = automatic in [step_min, step_max] (N*T covers the waypoints)
  step_min: 0.04            # [s]
  step_max: 0.2             # [s]
  q: {x: 1, y: 1, z: 100, phi_l: 100, theta_l: 100}   # [1/m^2], [1/rad^2]
  r: {theta_d: 0.01, phi_d: 0.01, thrust: 0.001}      # on (theta_d, phi_d, F - M_t*g)
  terminal_scale: 10        # Q_N = scale * Q + terminal_rate_weight on the rates [-]
  terminal_rate_weight: 100 # the plan ends at rest
  arrival_weight: 30        # on the position at each waypoint's arrival [1/m^2]
  arrival_ramp: 2           # a sampled path's arrival costs ramp in over this many pendulum periods of its entry from rest [-]
  tilt_rate_weight: 1       # on (theta_d - theta)^2 + (phi_d - phi)^2: smooth tilt commands [1/rad^2]
  hold_weight: 300          # on position and payload offset while the path holds before a move [1/m^2]
  start_radius: 0.1         # a first waypoint this close to the vehicle counts as reached [m]
  tilt_max: 0.3             # hard |theta_d|, |phi_d|, soft |theta|, |phi| [rad]
  speed_max: 4.0            # soft |vx|, |vy| [m/s]
  swing_max: 0.3            # soft |phi_l|, |theta_l| [rad]
  thrust_min_ratio: 0.5     # hard F >= ratio * M_t * g [-]
  thrust_max_ratio: 1.5     # hard F <= ratio * M_t * g [-]
  soft_linear: 1000         # l1 penalty on a soft-limit slack
  soft_quadratic: 100       # l2 penalty on a soft-limit slack
  retime_accel: 0.5         # fraction of g*tan(tilt_max) assumed when re-timing waypoints [-]
  retime_settle: 0.5        # swing settling margin when re-timing [pendulum periods T_l]
  vz_nominal: 1.5           # vertical speed assumed when re-timing [m/s]
  yaw_rate_max: 1.0         # heading reference rate limit [rad/s]
  max_waypoints: 10000
  max_iterations: 100       # interior-point iterations per plan
  discretization: zoh       # or euler
  planner:
    # mode: threaded        # threaded | synchronous; left unset so that the simulator keeps
    #                       # its synchronous planner (deterministic)
    replan_period: 1.0      # receding re-plan from the current estimate [s] (0: only on new waypoints)
    latency: 0.0            # synchronous mode: simulated planning delay [s]
# slung fly: the autopilot it talks to and how that reads thrust (docs/mavlink.md). Keys left
# out take the defaults shown here.
autopilot:
  type: px4                 # px4 | ardupilot
  mode: offboard            # px4: offboard; ardupilot: guided_nogps (default) | guided
  takeover: request         # request: slung asks for the mode; wait: the pilot selects it
  system_id: 1              # the autopilot's MAVLink ids (frames from others are ignored)
  component_id: 1
  position_rate_hz: 50      # requested with MAV_CMD_SET_MESSAGE_INTERVAL (0: leave as is)
  attitude_rate_hz: 100
  imu_rate_hz: 100          # HIGHRES_IMU (0: none)
  position_timeout: 0.5     # position older than this -> hover fallback [s] (autopilot's stamps)
  attitude_timeout: 0.1     # attitude older than this -> hover fallback [s] (autopilot's stamps)
  link_timeout: 0.3         # no telemetry at all for this long -> hover fallback [s]
  fallback_time: 0.5        # hover fallback this long, then streaming stops [s]
  setpoint_warmup: 1.0      # set-points streamed before asking for the mode [s] (PX4: >= 1)
thrust_model:
  hover_throttle: 0.645     # normalised thrust at hover of uav + payload: here M_t*g / (4 x 9.5 N)
  curve: 0.0                # k of F ~ (1-k)u + k u^2 left after the autopilot's linearisation
  min: 0.05                 # clamp of the thrust sent [-]
  max: 0.95
  estimate_hover: true      # refine hover_throttle from the vertical acceleration
  hover_min: 0.15
  hover_max: 0.85
  hover_time_constant: 2.0  # [s]
