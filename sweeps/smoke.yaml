# A few seconds of the envelope for the test suite (tests/sweep): two short steps and two hovers
# in random wind, each flown by the MPC stack and the SE(3) baseline. Format: docs/sweep.md.
name: smoke
description: short steps and hovers in wind, for the test suite
base: envelope_base.yaml
seed: 3
set:
  duration: 8
criteria:
  steady_error: {window: 2, still: 1}   # short runs: the last 2 s, 1 s after the last change
groups:
  - name: step
    set:
      reference: {type: step, from: [0, 0, 5], to: [2, 0, 5], time: 0}
    vary:
      cable_length: [0.5, 1.0]
  - name: hover_wind
    samples: 2
    set:
      duration: 5
    vary:
      disturbances.wind.speed: {uniform: [0, 5]}
      disturbances.wind.direction: {uniform: [-3.14159, 3.14159]}
