# The paper's user study (§4, Tables 1–2) in simulation: 16 virtual operators move the tool from a
# start point above the tumour to six points on its upper surface and back, next to the
# vestibulocochlear nerve, with and without haptic support, in the two counterbalanced groups of
# Table 1. Errors are contacts of the tool with the nerves or the vessel. Keys: docs/study.md.
scenario: cpa_tumour_world.yaml
operators: 16
seed: 1
practice: true
# Each model is the haptic support of a study of its own (the no-support trials are shared).
models: [max_normal, sum, mean]
task:
  start: [0.024, -0.003, 0.012]
  # On the tumour's upper surface at y = -2.7 mm, where the tool's side passes about 1 mm from the
  # vestibulocochlear nerve.
  targets:
    - [0.0210, -0.0027, 0.00300]
    - [0.0250, -0.0027, 0.00402]
    - [0.0225, -0.0027, 0.00388]
    - [0.0270, -0.0027, 0.00300]
    - [0.0240, -0.0027, 0.00412]
    - [0.0215, -0.0027, 0.00340]
  return_to_start: true
  dwell: 0.5
  tool_axis: [0, 0, 1]
  aim_error: 0.0008
  learning: 0.9
  max_duration: 60
  reach_tolerance: 0.001
device: {profile: touch}
teleop: {motion_scale: 0.2, force_scale: 1.0}
population:
  # Operators told to avoid the nerves yield to a light touch (hapnav's choice, docs/study.md).
  reaction_threshold: {mean: 0.25, sd: 0.08, min: 0.05, max: 1.0}
  reaction_full_above_threshold: 0.6
output: {dir: out/cpa_tumour_study}
