# hapnav label table: id, name, display colour (0..255)
labels:
  - {id: 1, name: brainstem, color: [222, 184, 160]}
  - {id: 2, name: facial_nerve, color: [255, 220, 40]}
  - {id: 3, name: vestibulocochlear_nerve, color: [250, 170, 30]}
  - {id: 4, name: trigeminal_nerve, color: [240, 240, 120]}
  - {id: 5, name: vessel, color: [200, 40, 40]}
  - {id: 6, name: tumour, color: [150, 110, 170]}
