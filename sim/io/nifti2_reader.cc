#include "sim/io/nifti2_reader.h"

#include <zlib.h>

#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "sim/common/memory_budget.h"
#include "sim/io/volume_load_error.h"

// nifticlib last: its headers define short macros (DT_*, LSB_FIRST, …).
#include <nifti2_io.h>

namespace hapnav::sim {
namespace {

using haptics::Mat3;
using haptics::Vec3;
using Affine = Eigen::Matrix<double, 3, 4>;  // index (i, j, k, 1) → world, the top 3 rows of a NIfTI xform

constexpr std::uint32_t kNifti2HeaderBytes = 540;  // sizeof(nifti_2_header); NIfTI-1's is 348

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& reason) {
  throw VolumeLoadError(path, reason);
}

template <typename... T>
std::string Str(const T&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}

// Up to `n` leading bytes of the file, inflated when it is gzip (zlib passes other files through).
std::string LeadingBytes(const std::filesystem::path& path, unsigned n) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) return {};
  std::string bytes(n, '\0');
  const int got = gzread(file, bytes.data(), n);
  gzclose(file);
  bytes.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  return bytes;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

struct NiftiImageFree {
  void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using NiftiImagePtr = std::unique_ptr<nifti_image, NiftiImageFree>;

// NIfTI's floating-point datatypes (real; complex types are refused as what they are).
bool FloatingDatatype(int datatype) {
  return datatype == NIFTI_TYPE_FLOAT32 || datatype == NIFTI_TYPE_FLOAT64 || datatype == NIFTI_TYPE_FLOAT128;
}

std::optional<Nifti2Volume::Component> IntegerComponent(int datatype) {
  using C = Nifti2Volume::Component;
  switch (datatype) {
    case NIFTI_TYPE_INT8:
      return C::kInt8;
    case NIFTI_TYPE_UINT8:
      return C::kUInt8;
    case NIFTI_TYPE_INT16:
      return C::kInt16;
    case NIFTI_TYPE_UINT16:
      return C::kUInt16;
    case NIFTI_TYPE_INT32:
      return C::kInt32;
    case NIFTI_TYPE_UINT32:
      return C::kUInt32;
    case NIFTI_TYPE_INT64:
      return C::kInt64;
    case NIFTI_TYPE_UINT64:
      return C::kUInt64;
    default:
      return std::nullopt;
  }
}

// Metres per unit of the header's lengths (pixdim, qoffset, srow).
double MetresPerUnit(const nifti_image& image, const std::filesystem::path& path) {
  switch (image.xyz_units) {
    case NIFTI_UNITS_METER:
      return 1.0;
    case NIFTI_UNITS_MM:
      return 1e-3;
    case NIFTI_UNITS_MICRON:
      return 1e-6;
    case NIFTI_UNITS_UNKNOWN:
      return 1e-3;  // unset: the medical convention, mm (ITK does the same)
    default:
      Fail(path, Str("xyzt_units spatial code ", image.xyz_units,
                     " is not a NIfTI length unit (0 unknown = mm, 1 metre, 2 mm, 3 micron)"));
  }
}

Affine TopRows(const nifti_dmat44& m) {
  Affine a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a(r, c) = m.m[r][c];
  return a;
}

// ITK 5.2's condition for using an sform: its columns are pixdim long (within 1e-3 in the file's
// unit) and orthonormal once made unit length (within 1e-4).
bool IsRotationTimesPixdim(const Affine& sform, const Vec3& pixdim) {
  if (!sform.allFinite()) return false;
  Mat3 unit;
  for (int j = 0; j < 3; ++j) {
    const double length = sform.col(j).norm();
    if (!(length > 0.0) || !(std::abs(length - pixdim[j]) <= 1e-3)) return false;
    unit.col(j) = sform.col(j) / length;
  }
  return ((unit.transpose() * unit - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-4);
}

// The RAS index-to-world affine the file means (see the header for the rule), or nullopt when
// both xform codes are 0.
std::optional<Affine> ChosenAffine(const nifti_image& image, const Vec3& pixdim, const std::filesystem::path& path) {
  const bool has_qform = image.qform_code > NIFTI_XFORM_UNKNOWN;
  const bool has_sform = image.sform_code > NIFTI_XFORM_UNKNOWN;
  if (has_sform) {
    const Affine sform = TopRows(image.sto_xyz);
    const bool usable = IsRotationTimesPixdim(sform, pixdim);
    if (usable && (!has_qform || image.sform_code == NIFTI_XFORM_SCANNER_ANAT)) return sform;
    if (!has_qform) {
      Fail(path,
           "the sform (the only transform: qform_code 0) is not a rotation times pixdim[1..3] "
           "(column lengths within 1e-3 of pixdim, orthonormal within 1e-4); ITK 5.2 refuses such "
           "NIfTI-1 files too");
    }
  }
  if (has_qform) return TopRows(image.qto_xyz);
  return std::nullopt;
}

// The header fields nifticlib 3.0.1 trusts before it checks them: with dim[0] outside 1..7 or a
// non-positive extent nifti_convert_n2hdr2nim reads and writes past its arrays (a crash found by
// tests/sim/io/volume_loader_test.cc's mutations). Checked here on the raw bytes, in the file's
// byte order (`swapped` when sizeof_hdr reads backwards).
void CheckRawHeader(const std::string& head, bool swapped, const std::filesystem::path& path) {
  auto int64_at = [&](std::size_t offset) {
    std::uint64_t u = 0;
    std::memcpy(&u, head.data() + offset, 8);
    if (swapped) u = __builtin_bswap64(u);
    return static_cast<std::int64_t>(u);
  };
  auto int16_at = [&](std::size_t offset) {
    std::uint16_t u = 0;
    std::memcpy(&u, head.data() + offset, 2);
    if (swapped) u = __builtin_bswap16(u);
    return static_cast<std::int16_t>(u);
  };
  const std::size_t dim_at = offsetof(nifti_2_header, dim);
  const std::int64_t ndim = int64_at(dim_at);
  if (ndim < 1 || ndim > 7) Fail(path, Str("dim[0] = ", ndim, " is not a dimension count in 1..7"));
  for (std::int64_t d = 1; d <= ndim; ++d) {
    const std::int64_t n = int64_at(dim_at + 8 * static_cast<std::size_t>(d));
    if (n < 1) Fail(path, Str("dim[", d, "] = ", n, " must be >= 1"));
  }
  const int datatype = int16_at(offsetof(nifti_2_header, datatype));
  if (!IntegerComponent(datatype)) {
    Fail(path, Str("datatype ", nifti_datatype_string(datatype), " (code ", datatype,
                   ") is not an integer type: labels must be integers, one per voxel",
                   FloatingDatatype(datatype) ? "; float voxels are what an intensity image (CT/MRI) holds, not a "
                                                "label map"
                                              : ""));
  }
  const std::int64_t vox_offset = int64_at(offsetof(nifti_2_header, vox_offset));
  if (vox_offset < 0) Fail(path, Str("vox_offset = ", vox_offset, " must be >= 0"));
}

}  // namespace

bool IsNifti2File(const std::filesystem::path& path) {
  const std::string head = LeadingBytes(path, 4);
  if (head.size() < 4) return false;
  std::uint32_t sizeof_hdr = 0;
  std::memcpy(&sizeof_hdr, head.data(), 4);
  return sizeof_hdr == kNifti2HeaderBytes || __builtin_bswap32(sizeof_hdr) == kNifti2HeaderBytes;
}

Nifti2Volume ReadNifti2Volume(const std::filesystem::path& path) {
  const std::string head = LeadingBytes(path, kNifti2HeaderBytes);
  if (head.size() < kNifti2HeaderBytes) {
    Fail(path, Str("truncated NIfTI-2 header: ", head.size(), " of ", kNifti2HeaderBytes, " bytes"));
  }
  // Bytes 4..7 of the 8-byte magic "n+2\0\r\n\032\n" (one file) or "ni2\0…" (.hdr/.img pair).
  if (std::memcmp(head.data() + 4, "n+2", 4) != 0 && std::memcmp(head.data() + 4, "ni2", 4) != 0) {
    Fail(path, "sizeof_hdr is 540 (NIfTI-2) but the magic is not \"n+2\" or \"ni2\"");
  }
  const std::string name = path.filename().string();
  if (!EndsWith(name, ".nii") && !EndsWith(name, ".nii.gz") && !EndsWith(name, ".hdr")) {
    Fail(path, "is a NIfTI-2 file but not named .nii, .nii.gz or .hdr (nifticlib opens NIfTI files by extension)");
  }

  std::uint32_t sizeof_hdr = 0;
  std::memcpy(&sizeof_hdr, head.data(), 4);
  CheckRawHeader(head, sizeof_hdr != kNifti2HeaderBytes, path);

  nifti_set_debug_level(0);  // nifticlib's messages to stderr; the reasons are ours, below
  const NiftiImagePtr image(nifti_image_read(path.c_str(), /*read_data=*/0));
  if (!image) Fail(path, "nifticlib cannot read the NIfTI-2 header (bad datatype, dimensions or vox_offset?)");

  const std::optional<Nifti2Volume::Component> component = IntegerComponent(image->datatype);
  if (!component) {
    Fail(path,
         Str("datatype ", nifti_datatype_string(image->datatype), " (code ", image->datatype,
             ") is not an integer type: labels must be integers, one per voxel",
             FloatingDatatype(image->datatype) ? "; float voxels are what an intensity image (CT/MRI) holds, not a "
                                                 "label map"
                                               : ""));
  }
  // ITK's test for rescaling (NiftiImageIO::MustRescale), under which it reports float.
  const double eps = std::numeric_limits<double>::epsilon();
  const bool scaled =
      std::abs(image->scl_slope) > eps && (std::abs(image->scl_slope - 1.0) > eps || std::abs(image->scl_inter) > eps);
  if (scaled) {
    Fail(path, Str("datatype ", nifti_datatype_string(image->datatype), " is scaled (scl_slope ", image->scl_slope,
                   ", scl_inter ", image->scl_inter, "): labels must be integers, unscaled"));
  }

  if (image->ndim < 3) Fail(path, Str("image has ", image->ndim, " dimensions; a label volume must be 3D"));
  std::int64_t ndim = image->ndim;
  while (ndim > 3 && image->dim[ndim] == 1) --ndim;  // trailing singleton dimensions, as ITK drops them
  if (ndim > 3) {
    std::ostringstream dims;
    for (std::int64_t d = 1; d <= image->ndim; ++d) dims << (d > 1 ? " x " : "") << image->dim[d];
    Fail(path,
         Str("image has ", ndim, " dimensions (", dims.str(), "); a label volume must be 3D, one label per voxel"));
  }
  Nifti2Volume volume;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = image->dim[a + 1];
    if (n < 1 || n > INT_MAX) Fail(path, Str("axis ", a, " has ", n, " voxels"));
    volume.dims[a] = static_cast<int>(n);
  }
  const std::size_t voxels = static_cast<std::size_t>(volume.dims.x()) * volume.dims.y() * volume.dims.z();
  if (voxels > (std::size_t{1} << 31)) Fail(path, Str("volume has ", voxels, " voxels (limit 2^31)"));

  // Geometry, in the file's unit and RAS until the end.
  const Vec3 pixdim(image->dx, image->dy, image->dz);
  if (!pixdim.allFinite() || (pixdim.array() <= 0.0).any()) {
    Fail(path, Str("pixdim[1..3] = ", pixdim.x(), ", ", pixdim.y(), ", ", pixdim.z(), " must be positive"));
  }
  const double m_per_unit = MetresPerUnit(*image, path);
  if (const std::optional<Affine> ras = ChosenAffine(*image, pixdim, path)) {
    const Affine lps = Vec3(-1.0, -1.0, 1.0).asDiagonal() * *ras;
    for (int j = 0; j < 3; ++j) {
      const double length = lps.col(j).norm();
      volume.spacing_m[j] = length * m_per_unit;
      volume.direction.col(j) = lps.col(j) / length;
    }
    volume.origin_m = lps.col(3) * m_per_unit;
  } else {
    volume.origin_m.setZero();
    volume.direction.setIdentity();
    volume.spacing_m = pixdim * m_per_unit;
  }

  volume.component = *component;
  // nifti_image_load plus the copy below hold the voxels twice, and the loader converts them to
  // int32 labels: refuse what would not fit in the memory budget before anything is read.
  if (const auto over = OverMemoryBudget(LabelVolumeBytes(static_cast<double>(voxels), 2.0 * image->nbyper),
                                         Str("the volume's ", volume.dims.x(), " x ", volume.dims.y(), " x ",
                                             volume.dims.z(), " voxels of ", image->nbyper, " bytes (its header)"))) {
    Fail(path, *over);
  }
  if (nifti_image_load(image.get()) != 0 || image->data == nullptr) {
    Fail(path, "cannot read the voxel data (truncated or corrupt?)");
  }
  const std::size_t bytes = voxels * static_cast<std::size_t>(image->nbyper);
  const char* data = static_cast<const char*>(image->data);
  volume.voxels.assign(data, data + bytes);
  return volume;
}

}  // namespace hapnav::sim
