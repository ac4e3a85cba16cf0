# The flight envelope slung claims (issue 11), as a Monte-Carlo sweep: every case draws a vehicle
# (cable 0.5-3 m, payload 0.1-1.0 kg under the 2 kg F450), a plant that differs from what the
# controller is told (cable length +-30 %, payload mass +-50 %), wind 0-7 m/s from any direction
# with gusts up to 1 m/s, RTK- or mocap-grade position, attitude offsets up to 3 degrees and a
# seed; each group then flies one kind of manoeuvre. Every case is flown by the MPC stack and by
# the SE(3) baseline on the same plant and seed. Criteria: the defaults (docs/sweep.md).
#   slung sweep sweeps/envelope.yaml --jobs 2     (about 600 runs; figures in docs/sweep.md)
name: envelope
description: cable, payload, mismatch, wind, sensors and offsets over steps, timed moves, figure-8s and hovers
base: envelope_base.yaml
controllers: [mpc, se3]
seed: 2024
vary:
  cable_length: {uniform: [0.5, 3.0]}                 # [m], told and (before the mismatch) true
  payload_mass: {uniform: [0.1, 1.0]}                 # [kg]
  plant.cable_length_scale: {uniform: [0.7, 1.3]}     # true / told
  plant.payload_mass_scale: {uniform: [0.5, 1.5]}
  disturbances.wind.speed: {uniform: [0, 7]}          # [m/s]
  disturbances.wind.direction: {uniform: [-3.14159, 3.14159]}   # [rad], towards
  gusts:                                              # gust std [m/s], half of it vertically
    uniform: [0, 1]
    keys: {disturbances.wind.gust_std.0: {}, disturbances.wind.gust_std.1: {}, disturbances.wind.gust_std.2: {scale: 0.5}}
  position_grade:
    pick:
      rtk: {sensors.position: {rate: 10, noise_std: 0.01, latency: 0.05},
            estimator.position_std: [0.01, 0.01, 0.01], estimator.position_latency: 0.05}
      mocap: {sensors.position: {rate: 100, noise_std: 0.001, latency: 0},
              estimator.position_std: [0.001, 0.001, 0.001], estimator.position_latency: 0}
  sensors.attitude.offset.0: {uniform: [-0.0524, 0.0524]}   # roll offset [rad] (3 degrees)
  sensors.attitude.offset.1: {uniform: [-0.0524, 0.0524]}   # pitch offset [rad]
  seed: {integers: [1, 1000000]}                      # wind gusts and sensor noise
groups:
  - name: step                   # 1-30 m, with (the step known 2 s ahead) and without preview
    samples: 100
    set:
      duration: 35
      reference: {type: step, from: [0, 0, 5], to: [10, 0, 5], time: 0}
    vary:
      reference.to.0: {uniform: [1, 30]}             # [m]
      reference.time: {pick: [0, 2]}                 # [s]: 0 = no preview
  - name: timed_move             # hold 2 s, then arrive d metres away T seconds later, heading psi
    samples: 80
    set:
      reference:
        type: waypoints
        points:
          - {t: 0, position: [0, 0, 5], yaw: 0}
          - {t: 2, position: [0, 0, 5], yaw: 0}
          - {t: 8, position: [10, 0, 5], yaw: 0}
    vary:
      reference.points.2.position.0: {uniform: [2, 15]}          # d [m]
      move_time:                                                 # T [s]; the run lasts 15 s after
        uniform: [3, 10]
        keys: {reference.points.2.t: {offset: 2}, duration: {offset: 17}}
      reference.points.2.yaw: {uniform: [-3.14159, 3.14159]}     # psi [rad]
  - name: figure8                # the thesis's figure-8 (10 x 5 m, 2 laps, 3 s ramps), period P
    samples: 60
    set:
      reference: {type: figure8, centre: [0, 0, 5], amplitude: [10, 5], laps: 2, ramp: 3, start: 2}
    vary:
      period:                                                    # P [s]; the run lasts 15 s after
        uniform: [14, 30]
        keys: {reference.period: {}, duration: {scale: 2, offset: 20}}
  - name: hover                  # hold position in the wind
    samples: 60
    set:
      duration: 30
plots:
  - {x: cable_length, y: payload_mass}
  - {x: disturbances.wind.speed, y: payload_mass}
