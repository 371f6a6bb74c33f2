#include "sim/io/volume_load_error.h"

namespace hapnav::sim {

VolumeLoadError::VolumeLoadError(const std::filesystem::path& file, const std::string& reason)
    : InputError(InputPlace{file, 0, 0, ""}, reason, "LoadLabelVolume") {}

}  // namespace hapnav::sim
