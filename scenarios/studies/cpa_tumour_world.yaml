# The world of the bundled study (cpa_tumour_study.yaml): the synthetic cerebellopontine angle with
# the nerves and the vessel untouchable, and the tumour — the study's targets lie on its upper
# surface, next to the vestibulocochlear nerve — touchable. As a scenario on its own it runs the
# tool from the study's start point straight down to the first target. Keys: docs/scenarios.md.
world:
  robot:
    urdf: ../../models/robot/microsurgery_arm.urdf
    tool_link: tool_link
    base: {xyz: [-0.227, 0.0035, -0.0429]}
    tool_frame: {xyz: [0, 0, 0.045], rpy: [3.141592653589793, 0, 0]}
  tool: {shape: cylinder, radius: 0.001, length: 0.045}
  anatomy:
    meshes:
      - {file: ../../models/anatomy/brainstem.obj, label: brainstem}
      - {file: ../../models/anatomy/facial_nerve.obj, label: facial_nerve}
      - {file: ../../models/anatomy/vestibulocochlear_nerve.obj, label: vestibulocochlear_nerve}
      - {file: ../../models/anatomy/trigeminal_nerve.obj, label: trigeminal_nerve}
      - {file: ../../models/anatomy/vessel.obj, label: vessel}
      - {file: ../../models/anatomy/tumour.obj, label: tumour}
    volume:
      file: ../../models/anatomy/cpa_labels.nrrd
      label_table: ../../models/anatomy/cpa_labels.yaml
untouchable:
  labels: [facial_nerve, vestibulocochlear_nerve, trigeminal_nerve, vessel]
haptics:
  # 128 satellites over the aura: the paper's 26 leave gaps wide enough for the 2.5 mm
  # vestibulocochlear nerve to touch the tool with no satellite reading it (docs/study.md).
  layout: fibonacci
  satellites: 128
  aura: 0.002
  margin: 0
  mapping: {kind: linear, stiffness: 350}
  models: [max_normal, sum, mean]
trajectory:
  kind: approach
  from: [0.024, -0.003, 0.012]
  to: [0.021, -0.0027, 0.003]
  speed: 0.005
  tool_axis: [0, 0, 1]
run: {seed: 1, rate: 1000}
output: {dir: out/cpa_tumour_world}
