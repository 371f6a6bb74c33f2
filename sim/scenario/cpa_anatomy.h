#pragma once
// A synthetic cerebellopontine-angle anatomy — the paper's neurosurgery case (Fig. 5): the
// brainstem, the facial (VII), vestibulocochlear (VIII) and trigeminal (V) nerves, a vessel (an
// AICA-like loop) and a vestibular-schwannoma-like tumour pressed against VIII. Schematic, not an
// atlas: sizes are realistic (nerve diameters 1.5, 2.5 and 3 mm), positions are chosen so that the
// tumour touches the nerves and a 1 mm tool has room to work between them.
//
// Frame A (anatomy): metres, origin at the brainstem's centre, +x lateral toward the internal
// auditory canal, +z superior. Deterministic: the same call gives the same meshes and voxels.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "haptics/label_table.h"
#include "haptics/label_volume.h"
#include "haptics/triangle_mesh.h"

namespace hapnav::sim {

struct AnatomyPart {
  haptics::LabelInfo label;    ///< id, name (e.g. "facial_nerve"), display colour
  haptics::TriangleMesh mesh;  ///< closed, outward, in frame A (m)
};

/// The six parts, in label order 1..6: brainstem, facial_nerve, vestibulocochlear_nerve,
/// trigeminal_nerve, vessel, tumour.
std::vector<AnatomyPart> MakeCpaAnatomy();

/// The parts' label table.
haptics::LabelTable AnatomyLabelTable(const std::vector<AnatomyPart>& parts);

/// Voxelises the parts into one axis-aligned label volume (identity direction, X_WV identity)
/// covering their bounds grown by `padding_m`, with voxel size `voxel_size_m`. Parts are written
/// from the largest volume to the smallest, so where meshes overlap the thinner structure wins:
/// the nerves and the vessel stay intact where they enter the brainstem or touch the tumour. Throws
/// std::invalid_argument for a bad voxel size or a mesh that is not watertight.
haptics::LabelVolume VoxelizeAnatomy(const std::vector<AnatomyPart>& parts, double voxel_size_m,
                                     double padding_m = 2e-3);

}  // namespace hapnav::sim
