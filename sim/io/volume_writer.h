#pragma once
// Writes label volumes through ITK's image IO (NRRD, NIfTI or MetaImage by the file's extension).

#include <filesystem>

#include "haptics/label_volume.h"

namespace hapnav::sim {

/// Writes `volume` (labels 0..255 as uint8, otherwise int32) with its origin, spacing (converted
/// to mm, the formats' convention) and direction; X_WV is not stored (it is the scenario's
/// registration). `compress` gzips where the format allows. Throws std::runtime_error naming the
/// file on failure.
void WriteLabelVolume(const haptics::LabelVolume& volume, const std::filesystem::path& file, bool compress = true);

}  // namespace hapnav::sim
