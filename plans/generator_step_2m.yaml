# Thesis 6.3, case 1: the generator meets a short 2 m step at once (no preview).
# Run: slung plan plans/generator_step_2m.yaml
plan:
  name: generator_step_2m
  start: [0, 0, 2]
  start_time: 0.0
  waypoints:
    - {t: 0.0, position: [2, 0, 2]}   # the step, effective now
