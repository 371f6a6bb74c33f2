#pragma once
// Loads a label volume from a medical image file through ITK's image IO, NIfTI-2 through
// nifticlib (docs/design.md §2, §3, §10).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptics/label_table.h"
#include "haptics/label_volume.h"
#include "sim/io/volume_load_error.h"

namespace hapnav::sim {

/// A label volume as read from a file.
struct LoadedVolume {
  /// The labels (layer 0 of a layered segmentation) and the geometry of every layer.
  haptics::LabelVolume volume;
  /// Names and colours of the labels when the file has them (3D Slicer `.seg.nrrd` segments:
  /// `SegmentN_Name`, `SegmentN_Color` as floats 0..1, `SegmentN_LabelValue`, `SegmentN_Layer`),
  /// else empty. Ids are unique over all layers (see LoadLabelVolume).
  haptics::LabelTable labels;
  std::string format;      ///< "nrrd", "nifti" (NIfTI-1 or -2) or "metaimage"
  std::string pixel_type;  ///< the file's component type as ITK names it, e.g. "unsigned_char"
                           ///< (NIfTI-2: the name ITK gives the same NIfTI-1 datatype)
  /// Layers 1, 2, … of a layered segmentation (overlapping segments), each in `volume`'s geometry
  /// and storage order, holding label ids of `labels`; empty for a volume of one layer.
  std::vector<std::vector<haptics::Label>> upper_layers;
  int layer_count() const { return 1 + static_cast<int>(upper_layers.size()); }
};

/// Reads a 3D integer label image: NRRD (.nrrd, .nhdr, .seg.nrrd; raw or gzip), NIfTI-1 (.nii,
/// .nii.gz; either byte order; qform/sform chosen as ITK 5.2 resolves them), NIfTI-2 (.nii,
/// .nii.gz, .hdr/.img; either byte order) or MetaImage (.mha, .mhd).
///
/// NIfTI-2 is recognised by content, not name: a file (raw or gzip) whose first 4 bytes,
/// sizeof_hdr, are 540 in either byte order goes to nifticlib (ITK 5.2 does not read NIfTI-2);
/// everything else goes to ITK. The NIfTI-2 path gives what the ITK path gives for the same
/// volume stored as NIfTI-1: the same sform/qform choice, RAS → LPS, `xyzt_units`, integer types
/// and their names, and the same refusals (see ReadNifti2Volume in sim/io/nifti2_reader.h). Its
/// header stores doubles where NIfTI-1 stores floats, so its geometry is the more precise.
///
/// Frames: the volume frame V of the result is the file's physical frame as ITK reports it,
/// which is always LPS (x to the patient's left, y posterior, z superior), in metres. RAS files
/// (every NIfTI file, NRRD with `space: right-anterior-superior`) are converted to LPS, by ITK
/// or, for NIfTI-2, by the loader (x and y flipped in origin and direction). The result has
/// X_WV = identity; the scenario (registration) sets X_WV to place V in the world.
///
/// Units: ITK reports millimetres; the loader converts to metres. A file's own unit is honoured:
/// NIfTI `xyzt_units` (metre, mm, micron; ITK 5.2 scales the spacing but not the origin, the
/// loader scales the origin too; for NIfTI-2 the loader scales both) and NRRD `space units`
/// ("m", "cm", "mm", "um"; read with ITK's bundled NrrdIO since ITK's image IO drops it). No
/// unit field (MetaImage, unset): mm.
///
/// Pixels: any integer component type (int8 … uint64) becomes int32 labels (x-fastest storage,
/// as ITK's). A label map holds 0 (background) and positive labels: a negative voxel (a CT's
/// Hounsfield units) is refused as an intensity image, and so are floating-point voxels (the
/// message says whether they hold fractions — an intensity image — or whole numbers, to be saved
/// as an integer type). Before a voxel is read, the voxel count and size the header claims are
/// checked against the memory budget (sim/common/memory_budget.h LabelVolumeBytes): a 1 KB header that
/// claims 17 GB is refused with the estimate. Throws VolumeLoadError (naming the file and the reason) when the path
/// is not a regular file (sim/common/input_file.h: a directory, a FIFO, a link loop; checked before it is opened),
/// the file is empty or unreadable by every reader, the header or data are truncated or corrupt, the image is not 3D,
/// pixels are floating point, scaled (NIfTI scl_slope/scl_inter) or have several components ("labels must be
/// integers"), a value does not fit in int32, a unit is unknown, the geometry is invalid, or its segment metadata are
/// bad.
///
/// Layered segmentations (3D Slicer 5 with overlapping segments): a 4D NRRD whose first axis, of
/// kind "list", holds the layers (ITK reports it as one component per layer) and whose header has
/// `SegmentN_*` keys. Each segment is the voxels of its layer (`SegmentN_Layer`) whose value is
/// its `SegmentN_LabelValue`; a voxel may belong to one segment per layer. Label ids: a segment
/// keeps its LabelValue unless a segment of a lower layer (or of the same layer with a smaller N)
/// already has it; it then takes the next id above the file's largest LabelValue, in order of
/// layer and N. Refused: a segment without `SegmentN_Layer` or naming a layer the file lacks, two
/// segments with one value in one layer, a non-zero voxel value no segment of its layer declares.
/// A 3D `.seg.nrrd` is one layer (every segment's Layer must be 0 or absent). Segment names lose
/// leading and trailing blanks; a segment without a name is "segment_<N>".
LoadedVolume LoadLabelVolume(const std::filesystem::path& path);

/// The most distinct non-zero label values a volume may hold that its label table does not name.
/// 255 non-zero values and the background are every value a uint8 label map can hold; the largest
/// public whole-body and brain atlases (TotalSegmentator's 117 classes, FreeSurfer's aparc+aseg
/// with ~110 values in use) hold fewer, while a CT or an MRI holds thousands of distinct values.
/// Each label value becomes at least one tissue collider, so a count past this is a mistake (an
/// intensity image given as the label volume), not anatomy.
inline constexpr int kMaxUnnamedLabels = 255;

/// Refuses a volume that is not a label map by its number of labels: throws VolumeLoadError at
/// `file` when it holds more than kMaxUnnamedLabels distinct non-zero values that `v.labels` does
/// not name (the message says what was found). Called once the scenario's label table, if any,
/// has replaced the file's (sim/scenario/scenario_files.h LoadScenarioVolume).
void CheckLabelMap(const LoadedVolume& v, const std::filesystem::path& file);

}  // namespace hapnav::sim
