# Thesis 6.4.1: a 30 m step that activates the generator's speed limit (|vx| <= 4 m/s).
# Run: slung plan plans/generator_step_30m.yaml
plan:
  name: generator_step_30m
  start: [0, 0, 2]
  start_time: 0.0
  waypoints:
    - {t: 0.0, position: [30, 0, 2]}
