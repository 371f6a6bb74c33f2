#pragma once
// The pixel size an image file's header claims, read without decoding the image: PNG (IHDR),
// JPEG (the first SOF marker) and TIFF (the first IFD's ImageWidth and ImageLength), so that an
// image whose decoded pixels would not fit the memory budget is refused before OpenCV decodes it
// (sim/common/memory_budget.h). A 2.6 MB PNG can claim 30000 × 30000 pixels.

#include <filesystem>
#include <optional>

namespace hapnav::sim {

struct ImageSize {
  double width = 0;   ///< pixels
  double height = 0;  ///< pixels
};

/// The header's width and height, or empty when the file is none of PNG, JPEG, TIFF or its
/// header is cut short (the decoder then says what is wrong). Reads at most the first 1 MB.
std::optional<ImageSize> ReadImageSize(const std::filesystem::path& file);

}  // namespace hapnav::sim
