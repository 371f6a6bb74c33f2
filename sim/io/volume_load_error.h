#pragma once
// The error every label-volume reader throws (sim/io/volume_loader.h, sim/io/nifti2_reader.h).

#include <filesystem>
#include <string>

#include "sim/common/input_error.h"

namespace hapnav::sim {

/// Thrown by LoadLabelVolume and the readers it calls; `what()` is
/// "LoadLabelVolume: <file>: <reason>" (bad input: exit status 2).
class VolumeLoadError : public InputError {
 public:
  VolumeLoadError(const std::filesystem::path& file, const std::string& reason);
  const std::filesystem::path& file() const { return place().file; }
};

}  // namespace hapnav::sim
