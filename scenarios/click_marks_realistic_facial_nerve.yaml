# The realistic view of click_marks_facial_nerve.yaml (issue 16): the same anatomy, camera, clicks
# and run, drawn as through a surgical microscope — whitish-yellow nerves on pinkish-grey brainstem,
# a dark red vessel and a greyish tumour (close, low-chroma colours), wet highlights, the lamp's
# falloff with distance and sensor noise. The labeller separates them by CIELAB colour difference
# and depth (perception/region_labeler.h), so one click still marks the facial nerve; `hapnav click`
# on this file says what each click marks. Pixels are (column, row) of the 640x480 view.
# Lengths in metres, angles in radians. Keys: docs/scenarios.md.
world:
  robot:
    urdf: ../models/robot/microsurgery_arm.urdf
    tool_link: tool_link
    # The arm reaches a 60 mm cube centred 0.25 m ahead of and 0.05 m above its base with the tool
    # pointing down: the base sits so that the trajectory's midpoint is that centre.
    base: {xyz: [-0.227, 0.0035, -0.0429]}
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
view:
  palette: realistic   # sim/scenario/scenario_view.h RealisticTissueLook
  light: 1.0
  falloff: 0.035       # the lamp gives `light` at 35 mm, the nearest tissue (brainstem, trigeminal nerve): nothing is overexposed
  sensor_noise: 2      # sigma, 8-bit levels
  noise_seed: 1
untouchable:
  camera: microscope
  clicks:
    - [400, 216]                # the facial nerve, above the tool path: marked
    - {at: [400, 216], t: 0.95}  # the same nerve again: released
    - {at: [480, 210], t: 1.05}  # another pixel of it, nearer its end: marked again
haptics:
  layout: cube26
  aura: 0.002
  margin: 0
  mapping: {kind: linear, stiffness: 350}
  models: [max_normal, sum, vps10, mean, surface_sum, surface_mean, tip_probe, continuous_aura]
trajectory:
  kind: approach
  # Over the facial nerve at x = 23 mm (its top at z = 4.25 mm): from 6.25 mm above it to 0.75 mm
  # above it; the tool's surface enters the aura at t = 0.85 s and holds 0.75 mm off the nerve.
  from: [0.023, 0.0035, 0.0105]
  to: [0.023, 0.0035, 0.005]
  speed: 0.005
  tool_axis: [0, 0, 1]
run: {seed: 1, rate: 1000}
output: {dir: out/click_marks_realistic_facial_nerve}
