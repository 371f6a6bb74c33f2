# The tool, tilted 30° about x, slides 8 mm along the facial nerve at about constant height,
# its aura reaching into the nerve: the sliding case of the ripple metric (docs/design.md §7).
# Lengths in metres, angles in radians. Keys: docs/scenarios.md.
world:
  robot:
    urdf: ../models/robot/microsurgery_arm.urdf
    tool_link: tool_link
    base: {xyz: [-0.227, 0.0035, -0.043]}
    # The tip is the far end of the 45 mm tool link; hapnav's tool frame points back up the shaft.
    tool_frame: {xyz: [0, 0, 0.045], rpy: [3.141592653589793, 0, 0]}
  tool: {shape: cylinder, radius: 0.001, length: 0.045}
  anatomy:
    meshes:
      - {file: ../models/anatomy/brainstem.obj, label: brainstem}
      - {file: ../models/anatomy/facial_nerve.obj, label: facial_nerve}
      - {file: ../models/anatomy/vestibulocochlear_nerve.obj, label: vestibulocochlear_nerve}
      - {file: ../models/anatomy/trigeminal_nerve.obj, label: trigeminal_nerve}
      - {file: ../models/anatomy/vessel.obj, label: vessel}
      - {file: ../models/anatomy/tumour.obj, label: tumour}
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
  labels: [facial_nerve, vestibulocochlear_nerve, trigeminal_nerve, vessel]
haptics:
  layout: cube26
  aura: 0.002
  mapping: {kind: linear, stiffness: 350}
trajectory:
  kind: waypoints
  tool_axis: [0, -0.5, 0.8660254037844386]
  points:
    - {t: 0.0, tip: [0.018, 0.0035, 0.0060]}
    - {t: 0.5, tip: [0.018, 0.0035, 0.0053]}
    - {t: 2.1, tip: [0.026, 0.0038, 0.0058]}
run: {seed: 1}
