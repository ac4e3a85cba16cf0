# Thesis 6.3, case 2: the same 2 m step, announced 7.5 s ahead (preview, thesis 5.3.8):
# hold the start until 7.5 s, be at the target at 7.5 s.
# Run: slung plan plans/generator_step_2m_preview.yaml
plan:
  name: generator_step_2m_preview
  start: [0, 0, 2]
  start_time: 0.0
  waypoints:
    - {t: 0.0, position: [0, 0, 2]}   # hold
    - {t: 7.5, position: [2, 0, 2]}   # the step, 7.5 s ahead
