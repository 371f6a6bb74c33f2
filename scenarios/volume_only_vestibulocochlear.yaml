# The anatomy comes from the label volume only: tissue colliders are extracted from its objects
# (no meshes), and the untouchable nerves are named through its label table.
# Lengths in metres, angles in radians. Keys: docs/scenarios.md.
world:
  robot:
    urdf: ../models/robot/microsurgery_arm.urdf
    tool_link: tool_link
    base: {xyz: [-0.227, 0.0035, -0.043]}
    tool_frame: {xyz: [0, 0, 0.045], rpy: [3.141592653589793, 0, 0]}
  tool: {shape: cylinder, radius: 0.001, length: 0.045}
  anatomy:
    volume:
      file: ../models/anatomy/cpa_labels.nrrd
      label_table: ../models/anatomy/cpa_labels.yaml
cameras:
  # The surgical microscope: 45 mm from the nerves, its axis tilted 13 degrees from the vertical
  # toward -y, so the facial, vestibulocochlear and trigeminal nerves, the vessel's loop and the
  # tumour are in view (0.075 mm per pixel at the nerves). Keys: docs/scenarios.md "cameras".
  - name: microscope
    width: 640
    height: 480
    fx: 600
    fy: 600
    look_at: {eye: [0.016, -0.008, 0.047], target: [0.016, 0.002, 0.003], up: [0, 1, 0]}
    near: 0.01
    far: 0.2
untouchable:
  labels: [facial_nerve, vestibulocochlear_nerve]
haptics:
  layout: cube26
  aura: 0.002
trajectory:
  kind: approach
  from: [0.020, -0.0008, 0.0090]
  to: [0.020, -0.0008, 0.0025]
  speed: 0.005
run: {seed: 1}
