#include "sim/io/volume_writer.h"

#include <algorithm>
#include <stdexcept>

// ITK bundles its own Eigen under the same include guards; use the system one (see volume_loader.cc).
#define ITK_USE_SYSTEM_EIGEN
#include "itkImage.h"
#include "itkImageFileWriter.h"
#include "itkMetaImageIO.h"
#include "itkNiftiImageIO.h"
#include "itkNrrdImageIO.h"

namespace hapnav::sim {
namespace {

// The IO object by extension (hapnav registers no ITK factories).
itk::ImageIOBase::Pointer IoFor(const std::filesystem::path& file) {
  const std::string name = file.filename().string();
  auto ends = [&](const std::string& suffix) {
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends(".nrrd") || ends(".nhdr")) return itk::NrrdImageIO::New().GetPointer();
  if (ends(".nii") || ends(".nii.gz")) return itk::NiftiImageIO::New().GetPointer();
  if (ends(".mha") || ends(".mhd")) return itk::MetaImageIO::New().GetPointer();
  throw std::runtime_error("WriteLabelVolume: " + file.string() +
                           ": unknown volume format (.nrrd, .nii, .nii.gz, .mha, .mhd)");
}

template <typename Pixel>
void Write(const haptics::LabelVolume& v, const std::filesystem::path& file, bool compress) {
  using Image = itk::Image<Pixel, 3>;
  auto image = Image::New();
  typename Image::SizeType size;
  typename Image::SpacingType spacing;
  typename Image::PointType origin;
  typename Image::DirectionType direction;
  for (int a = 0; a < 3; ++a) {
    size[a] = static_cast<itk::SizeValueType>(v.dims()[a]);
    spacing[a] = v.spacing()[a] * 1e3;
    origin[a] = v.origin()[a] * 1e3;
    for (int b = 0; b < 3; ++b) direction[a][b] = v.direction()(a, b);
  }
  image->SetRegions(typename Image::RegionType(size));
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();
  Pixel* out = image->GetBufferPointer();
  const auto& labels = v.labels();
  for (std::size_t i = 0; i < labels.size(); ++i) out[i] = static_cast<Pixel>(labels[i]);
  auto writer = itk::ImageFileWriter<Image>::New();
  writer->SetFileName(file.string());
  writer->SetImageIO(IoFor(file));
  writer->SetInput(image);
  writer->SetUseCompression(compress);
  try {
    writer->Update();
  } catch (const itk::ExceptionObject& e) {
    throw std::runtime_error("WriteLabelVolume: " + file.string() + ": " + e.GetDescription());
  }
}

}  // namespace

void WriteLabelVolume(const haptics::LabelVolume& volume, const std::filesystem::path& file, bool compress) {
  const auto [lo, hi] = std::minmax_element(volume.labels().begin(), volume.labels().end());
  if (*lo >= 0 && *hi <= 255) {
    Write<std::uint8_t>(volume, file, compress);
  } else {
    Write<std::int32_t>(volume, file, compress);
  }
}

}  // namespace hapnav::sim
