// LoadLabelVolume: formats (NIfTI-2 through nifticlib too), integer types, units, orientation
// (LPS, metres) and bad files.

// ITK 5.2 bundles an Eigen 3.3 under the system Eigen's include guards: use the system one.
#define ITK_USE_SYSTEM_EIGEN
#include "sim/io/volume_loader.h"

#include "sim/io/nifti2_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>

#include <fmt/format.h>

#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkMetaImageIO.h"
#include "itkNiftiImageIO.h"
#include "itkNrrdImageIO.h"
#include "tests/support/loader_fuzz.h"

// nifticlib (NIfTI-2 files for the loader's nifticlib path) after ITK and gtest: its headers
// define short macros (DT_*, LSB_FIRST, …).
#include <nifti2_io.h>
#include <zlib.h>

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::Vec3;

// Geometry written into every test file: anisotropic spacing, non-zero origin, a rotation with
// negative entries (orthonormal, as NIfTI's qform requires).
constexpr double kSpacingMm[3] = {0.8, 1.25, 2.5};
constexpr double kOriginMm[3] = {12.5, -30.25, 7.0};
const itk::Size<3> kSize = {{5, 4, 3}};

itk::Matrix<double, 3, 3> TestDirection() {
  const double a = 2.0943951023931953;  // 120° about z, then 20° about x
  const double b = 0.3490658503988659;
  Eigen::Matrix3d r = (Eigen::AngleAxisd(b, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()))
                          .toRotationMatrix();
  itk::Matrix<double, 3, 3> d;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d(i, j) = r(i, j);
  return d;
}

// Label at voxel (i, j, k), within every tested type's range.
int Pattern(int i, int j, int k) { return (i + 2 * j + 3 * k) % 7 + (i == 4 ? 100 : 0); }

template <typename T>
typename itk::Image<T, 3>::Pointer MakeImage() {
  using Image = itk::Image<T, 3>;
  auto image = Image::New();
  image->SetRegions(typename Image::RegionType(kSize));
  image->Allocate();
  typename Image::SpacingType spacing;
  typename Image::PointType origin;
  for (int a = 0; a < 3; ++a) {
    spacing[a] = kSpacingMm[a];
    origin[a] = kOriginMm[a];
  }
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(TestDirection());
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) image->SetPixel({{i, j, k}}, static_cast<T>(Pattern(i, j, k)));
  return image;
}

template <typename Image>
void WriteImage(const typename Image::Pointer& image, const fs::path& path, itk::ImageIOBase* io, bool compress) {
  auto writer = itk::ImageFileWriter<Image>::New();
  writer->SetImageIO(io);
  writer->SetFileName(path.string());
  writer->SetUseCompression(compress);
  writer->SetInput(image);
  writer->Update();
}

class VolumeLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hapnav_volume_loader_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path WriteText(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  // The loader throws VolumeLoadError whose message names the file and contains `reason`.
  static void ExpectLoadError(const fs::path& path, const std::string& reason) {
    try {
      LoadLabelVolume(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const VolumeLoadError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

// Checks labels, geometry and the orientation round trip of a file written from MakeImage<T>().
template <typename T>
void CheckRoundTrip(const fs::path& path, const std::string& format, const std::string& pixel_type) {
  SCOPED_TRACE(path.string());
  const LoadedVolume loaded = LoadLabelVolume(path);
  const haptics::LabelVolume& v = loaded.volume;
  EXPECT_EQ(loaded.format, format);
  EXPECT_EQ(loaded.pixel_type, pixel_type);
  EXPECT_TRUE(loaded.labels.entries().empty());
  ASSERT_EQ(v.dims(), haptics::Index3(5, 4, 3));
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) ASSERT_EQ(v.at({i, j, k}), Pattern(i, j, k)) << i << "," << j << "," << k;

  // Against the geometry written. Tolerance from float storage of header fields (NIfTI keeps
  // pixdim, quaternion and offset as float32; MetaImage/NRRD print ≥ 6 digits): relative error
  // ≤ ~1e-6 of |p| ≤ 50 mm → 5e-8 m; 1e-7 m bounds it with margin.
  const double tol_m = 1e-7;
  const auto direction = TestDirection();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(v.spacing()[a], kSpacingMm[a] * 1e-3, tol_m);
    EXPECT_NEAR(v.origin()[a], kOriginMm[a] * 1e-3, tol_m);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(v.direction()(r, a), direction(r, a), 1e-6);
  }
  // Orientation round trip: voxel (3, 2, 1) in hapnav (X_WV = identity) vs the physical point ITK
  // itself reports for the same index of the same file, × 1e-3. Both evaluate origin + D·S·ijk
  // in double from the same header numbers: agreement to rounding, 1e-12 m.
  using Image = itk::Image<T, 3>;
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetFileName(path.string());
  if (format == "nrrd") reader->SetImageIO(itk::NrrdImageIO::New());
  if (format == "nifti") reader->SetImageIO(itk::NiftiImageIO::New());
  if (format == "metaimage") reader->SetImageIO(itk::MetaImageIO::New());
  reader->Update();
  typename Image::PointType p_itk;
  reader->GetOutput()->TransformIndexToPhysicalPoint({{3, 2, 1}}, p_itk);
  const Vec3 p_W = v.IndexToWorld(Vec3(3, 2, 1));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p_W[a], p_itk[a] * 1e-3, 1e-12) << "axis " << a;
  // And vs the written geometry (float tolerance as above).
  auto written = MakeImage<T>();
  written->TransformIndexToPhysicalPoint({{3, 2, 1}}, p_itk);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p_W[a], p_itk[a] * 1e-3, tol_m) << "axis " << a;
}

TEST_F(VolumeLoaderTest, NrrdRawUint8) {
  WriteImage<itk::Image<std::uint8_t, 3>>(MakeImage<std::uint8_t>(), dir_ / "a.nrrd", itk::NrrdImageIO::New(), false);
  CheckRoundTrip<std::uint8_t>(dir_ / "a.nrrd", "nrrd", "unsigned_char");
}

TEST_F(VolumeLoaderTest, NrrdGzipInt16) {
  WriteImage<itk::Image<std::int16_t, 3>>(MakeImage<std::int16_t>(), dir_ / "a.nrrd", itk::NrrdImageIO::New(), true);
  CheckRoundTrip<std::int16_t>(dir_ / "a.nrrd", "nrrd", "short");
}

TEST_F(VolumeLoaderTest, NiftiUint16) {
  WriteImage<itk::Image<std::uint16_t, 3>>(MakeImage<std::uint16_t>(), dir_ / "a.nii", itk::NiftiImageIO::New(), false);
  CheckRoundTrip<std::uint16_t>(dir_ / "a.nii", "nifti", "unsigned_short");
}

TEST_F(VolumeLoaderTest, NiftiGzipInt32) {
  WriteImage<itk::Image<std::int32_t, 3>>(MakeImage<std::int32_t>(), dir_ / "a.nii.gz", itk::NiftiImageIO::New(), true);
  CheckRoundTrip<std::int32_t>(dir_ / "a.nii.gz", "nifti", "int");
}

TEST_F(VolumeLoaderTest, MetaImageMhaInt16) {
  WriteImage<itk::Image<std::int16_t, 3>>(MakeImage<std::int16_t>(), dir_ / "a.mha", itk::MetaImageIO::New(), false);
  CheckRoundTrip<std::int16_t>(dir_ / "a.mha", "metaimage", "short");
}

TEST_F(VolumeLoaderTest, MetaImageMhdWithRawUint8) {
  WriteImage<itk::Image<std::uint8_t, 3>>(MakeImage<std::uint8_t>(), dir_ / "a.mhd", itk::MetaImageIO::New(), false);
  ASSERT_TRUE(fs::exists(dir_ / "a.raw"));
  CheckRoundTrip<std::uint8_t>(dir_ / "a.mhd", "metaimage", "unsigned_char");
}

TEST_F(VolumeLoaderTest, NiftiInMetresHonoursXyztUnits) {
  // Same file with xyzt_units (header byte 123) set to metre|second: every length in the
  // header is now in metres, so spacing 0.8 m and origin 12.5 m (ITK scales only the spacing).
  WriteImage<itk::Image<std::uint8_t, 3>>(MakeImage<std::uint8_t>(), dir_ / "m.nii", itk::NiftiImageIO::New(), false);
  {
    std::fstream f(dir_ / "m.nii", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(123);
    f.put(static_cast<char>(1 | 8));  // NIFTI_UNITS_METER | NIFTI_UNITS_SEC
  }
  const haptics::LabelVolume v = LoadLabelVolume(dir_ / "m.nii").volume;
  // Float storage of pixdim/qoffset: relative 1e-6.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(v.spacing()[a], kSpacingMm[a], 1e-6 * kSpacingMm[a]);
    EXPECT_NEAR(v.origin()[a], kOriginMm[a], 1e-6 * std::abs(kOriginMm[a]));
  }
}

TEST_F(VolumeLoaderTest, NrrdRasHeaderIsConvertedToLps) {
  // ITK's physical space is LPS: x and y of origin and directions flip; spacing is unchanged.
  std::string text =
      "NRRD0004\ntype: short\ndimension: 3\nspace: right-anterior-superior\nsizes: 2 3 4\n"
      "space directions: (1.5,0,0) (0,2,0) (0,0,3)\nspace origin: (10,20,30)\nendian: little\n"
      "encoding: ascii\n\n";
  for (int v = 0; v < 24; ++v) text += std::to_string(v) + " ";
  const LoadedVolume loaded = LoadLabelVolume(WriteText("ras.nhdr", text));
  const haptics::LabelVolume& v = loaded.volume;
  // Header numbers are short decimals: exact in double up to the ×1e-3, so 1e-15 m.
  EXPECT_TRUE(v.origin().isApprox(Vec3(-0.010, -0.020, 0.030), 1e-12));
  EXPECT_TRUE(v.spacing().isApprox(Vec3(1.5e-3, 2e-3, 3e-3), 1e-12));
  EXPECT_TRUE(v.direction().isApprox(Vec3(-1, -1, 1).asDiagonal().toDenseMatrix(), 1e-12));
  EXPECT_EQ(v.at({1, 0, 0}), 1);  // x-fastest
  EXPECT_EQ(v.at({0, 1, 0}), 2);
  EXPECT_EQ(v.at({1, 2, 3}), 23);
  EXPECT_TRUE(v.IndexToWorld(Vec3(1, 1, 1)).isApprox(Vec3(-0.0115, -0.022, 0.033), 1e-12));
}

TEST_F(VolumeLoaderTest, NrrdSpaceUnitsMetresAreHonoured) {
  const fs::path p = WriteText("m.nrrd",
                               "NRRD0004\ntype: uchar\ndimension: 3\nspace: left-posterior-superior\nsizes: 2 2 2\n"
                               "space directions: (0.001,0,0) (0,0.001,0) (0,0,0.002)\nspace units: \"m\" \"m\" \"m\"\n"
                               "space origin: (0.01,0.02,0.03)\nencoding: ascii\n\n1 2 3 4 5 6 7 8\n");
  const haptics::LabelVolume v = LoadLabelVolume(p).volume;
  EXPECT_TRUE(v.spacing().isApprox(Vec3(0.001, 0.001, 0.002), 1e-12));
  EXPECT_TRUE(v.origin().isApprox(Vec3(0.01, 0.02, 0.03), 1e-12));
  ExpectLoadError(WriteText("bad_unit.nrrd",
                            "NRRD0004\ntype: uchar\ndimension: 3\nspace: left-posterior-superior\n"
                            "sizes: 1 1 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                            "space units: \"s\" \"s\" \"s\"\nencoding: ascii\n\n1\n"),
                  "not a length unit");
}

std::string SegHeader(const std::string& layer1) {
  return "NRRD0004\ntype: uchar\ndimension: 3\nspace: left-posterior-superior\nsizes: 2 2 1\n"
         "space directions: (1,0,0) (0,1,0) (0,0,1)\nencoding: ascii\n"
         "Segment0_Color:=1 0.5 0\nSegment0_ID:=Segment_1\nSegment0_LabelValue:=3\nSegment0_Layer:=0\n"
         "Segment0_Name:=Tumour\nSegment1_Color:=0 0 1\nSegment1_LabelValue:=7\nSegment1_Layer:=" +
         layer1 + "\nSegment1_Name:=Nerve\n\n0 3 7 3\n";
}

TEST_F(VolumeLoaderTest, SegNrrdSegmentsBecomeLabelTable) {
  const LoadedVolume loaded = LoadLabelVolume(WriteText("s.seg.nrrd", SegHeader("0")));
  ASSERT_EQ(loaded.labels.entries().size(), 2u);
  const haptics::LabelInfo* tumour = loaded.labels.Find(3);
  ASSERT_NE(tumour, nullptr);
  EXPECT_EQ(tumour->name, "Tumour");
  // 0.5 · 255 = 127.5 rounds to 128.
  EXPECT_EQ(tumour->rgb, (std::array<std::uint8_t, 3>{255, 128, 0}));
  ASSERT_NE(loaded.labels.FindByName("Nerve"), nullptr);
  EXPECT_EQ(loaded.labels.FindByName("Nerve")->id, 7);
  EXPECT_EQ(loaded.volume.at({1, 0, 0}), 3);
  EXPECT_EQ(loaded.volume.at({0, 1, 0}), 7);
  ExpectLoadError(WriteText("layers.seg.nrrd", SegHeader("1")), "layers");
}

TEST_F(VolumeLoaderTest, BadFilesNameTheFile) {
  ExpectLoadError(dir_ / "missing.nrrd", "no such file");
  ExpectLoadError(WriteText("empty.nrrd", ""), "empty");
  ExpectLoadError(WriteText("notes.txt", "just some text\n"), "not a volume");

  // Truncated raw data: header promises 5·4·3 bytes, half are there.
  WriteImage<itk::Image<std::uint8_t, 3>>(MakeImage<std::uint8_t>(), dir_ / "t.nrrd", itk::NrrdImageIO::New(), false);
  fs::resize_file(dir_ / "t.nrrd", fs::file_size(dir_ / "t.nrrd") - 30);
  ExpectLoadError(dir_ / "t.nrrd", "voxel data");

  // Corrupt gzip: overwrite the compressed stream after the header's blank line.
  WriteImage<itk::Image<std::int32_t, 3>>(MakeImage<std::int32_t>(), dir_ / "z.nrrd", itk::NrrdImageIO::New(), true);
  {
    std::string bytes;
    {
      std::ifstream in(dir_ / "z.nrrd", std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::size_t data = bytes.find("\n\n") + 2;
    ASSERT_LT(data + 12, bytes.size());
    for (std::size_t b = data + 2; b < bytes.size(); ++b) bytes[b] = static_cast<char>(0x5A ^ b);
    std::ofstream(dir_ / "z.nrrd", std::ios::binary) << bytes;
  }
  ExpectLoadError(dir_ / "z.nrrd", "voxel data");

  WriteImage<itk::Image<float, 3>>(MakeImage<float>(), dir_ / "f.mha", itk::MetaImageIO::New(), false);
  ExpectLoadError(dir_ / "f.mha", "labels must be integers");

  auto flat = itk::Image<std::uint8_t, 2>::New();
  flat->SetRegions(itk::Image<std::uint8_t, 2>::RegionType(itk::Size<2>{{4, 3}}));
  flat->Allocate(true);
  WriteImage<itk::Image<std::uint8_t, 2>>(flat, dir_ / "flat.nrrd", itk::NrrdImageIO::New(), false);
  ExpectLoadError(dir_ / "flat.nrrd", "2 dimensions");

  auto big = MakeImage<std::int64_t>();
  big->SetPixel({{1, 1, 1}}, std::int64_t{1} << 40);
  WriteImage<itk::Image<std::int64_t, 3>>(big, dir_ / "big.nrrd", itk::NrrdImageIO::New(), false);
  ExpectLoadError(dir_ / "big.nrrd", "does not fit in int32");
}

TEST(VolumeLoaderRealDataTest, Brain1LabelMap) {
  const fs::path path = fs::path(HAPNAV_REAL_DATA_DIR) / "brain1" / "brain1_label.nrrd";
  if (!fs::exists(path)) GTEST_SKIP() << "real data not present: " << path << " (see ../shared/data/real/SOURCES.md)";
  const LoadedVolume loaded = LoadLabelVolume(path);
  const haptics::LabelVolume& v = loaded.volume;
  std::printf("brain1_label.nrrd: %s %s, dims %d x %d x %d, spacing %.6g x %.6g x %.6g m\n", loaded.format.c_str(),
              loaded.pixel_type.c_str(), v.dims().x(), v.dims().y(), v.dims().z(), v.spacing().x(), v.spacing().y(),
              v.spacing().z());
  EXPECT_EQ(loaded.format, "nrrd");
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(v.dims()[a], 1);
    EXPECT_GT(v.spacing()[a], 0.0);
    EXPECT_LT(v.spacing()[a], 0.01);  // a clinical scan: sub-centimetre voxels
  }
  // The direction matrix is a rotation or reflection: orthonormal columns.
  EXPECT_TRUE((v.direction().transpose() * v.direction()).isIdentity(1e-6));
  const std::set<haptics::Label> distinct(v.labels().begin(), v.labels().end());
  EXPECT_GE(distinct.size(), 2u);
  EXPECT_TRUE(distinct.count(0));
}

// ---------------------------------------------------------------------------------------------
// NIfTI-2 (the loader's nifticlib path; ITK 5.2 reads only NIfTI-1).

using haptics::Mat3;
using Affine = Eigen::Matrix<double, 3, 4>;  // index (i, j, k, 1) → world, as NIfTI's srow rows

// A volume's geometry in hapnav's terms: LPS, in the file's length unit.
struct Geometry {
  Vec3 spacing;
  Vec3 origin;
  Mat3 direction;
};

// The geometry of MakeImage(): what the ITK-written NIfTI-1 files of the tests above hold.
Geometry TestGeometry() {
  Geometry g{Vec3(kSpacingMm[0], kSpacingMm[1], kSpacingMm[2]), Vec3(kOriginMm[0], kOriginMm[1], kOriginMm[2]),
             Mat3::Zero()};
  const auto d = TestDirection();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.direction(r, c) = d(r, c);
  return g;
}

// A second geometry, a reflection (det −1, so qfac = −1 in the qform) with negative entries.
Geometry ReflectedGeometry() {
  Geometry g = TestGeometry();
  g.direction = Eigen::AngleAxisd(-0.7, Vec3(1, 2, -2).normalized()).toRotationMatrix() * Vec3(1, -1, 1).asDiagonal();
  g.origin = Vec3(-4.5, 17.25, -60.0);
  return g;
}

// NIfTI's index-to-world affine for `g`: RAS, so the LPS rows x and y are negated.
Affine RasAffine(const Geometry& g) {
  const Mat3 flip = Vec3(-1, -1, 1).asDiagonal();
  Affine a;
  a.leftCols<3>() = flip * g.direction * g.spacing.asDiagonal();
  a.col(3) = flip * g.origin;
  return a;
}

nifti_dmat44 ToNifti(const Affine& a) {
  nifti_dmat44 m{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = a(r, c);
  m.m[3][3] = 1.0;
  return m;
}

// Label written at voxel (i, j, k) for a NIfTI datatype: Pattern() spread over every byte of the
// type (so that a byte-order mistake shows), within int32 and ≥ 0 (a label map holds no
// negative value; the loader refuses one, see NegativeVoxelsAreRefused).
std::int64_t WideLabel(int datatype, int i, int j, int k) {
  const std::int64_t p = Pattern(i, j, k);  // 0 … 106
  switch (datatype) {
    case NIFTI_TYPE_INT8:
      return p;
    case NIFTI_TYPE_INT16:
    case NIFTI_TYPE_UINT16:
      return p * 257;
    case NIFTI_TYPE_INT32:
    case NIFTI_TYPE_INT64:
    case NIFTI_TYPE_UINT32:
    case NIFTI_TYPE_UINT64:
      return p * 16777259;
    default:
      return p;
  }
}

// What a NIfTI-2 test file holds.
struct Nifti2File {
  int datatype = NIFTI_TYPE_INT16;
  std::array<std::int64_t, 8> dim = {3, 5, 4, 3, 1, 1, 1, 1};
  Affine qform = RasAffine(TestGeometry());  // also sets pixdim (its column lengths) and qfac
  Affine sform = RasAffine(TestGeometry());
  int qform_code = NIFTI_XFORM_SCANNER_ANAT;
  int sform_code = NIFTI_XFORM_SCANNER_ANAT;
  int xyz_units = NIFTI_UNITS_MM;
  double scl_slope = 0.0;
  double scl_inter = 0.0;
  bool big_endian = false;
  bool gzip = false;
  bool pair = false;                                 // a .hdr (the path) and .img pair instead of one .nii
  std::function<std::int64_t(int, int, int)> label;  // default: WideLabel for the datatype
};

template <typename T>
void FillVoxels(nifti_image* image, const std::function<std::int64_t(int, int, int)>& label) {
  T* data = static_cast<T*>(image->data);
  // Dimensions past ndim may be 0 in a new image: count them as 1.
  const std::int64_t nx = std::max<std::int64_t>(image->nx, 1);
  const std::int64_t ny = std::max<std::int64_t>(image->ny, 1);
  const std::int64_t nz = std::max<std::int64_t>(image->nz, 1);
  for (std::int64_t v = 0; v < image->nvox; ++v) {
    const int i = static_cast<int>(v % nx);
    const int j = static_cast<int>((v / nx) % ny);
    const int k = static_cast<int>(v / (nx * ny) % nz);
    data[v] = static_cast<T>(label(i, j, k));
  }
}

// nifticlib's image for `spec`: voxels, pixdim and quaternion from the qform affine
// (nifti_dmat44_to_quatern), the sform as given.
nifti_image* MakeNiftiImage(const Nifti2File& spec) {
  nifti_image* image = nifti_make_new_nim(spec.dim.data(), spec.datatype, /*data_fill=*/1);
  const auto label = spec.label ? spec.label : [&](int i, int j, int k) { return WideLabel(spec.datatype, i, j, k); };
  switch (spec.datatype) {
    case NIFTI_TYPE_INT8:
      FillVoxels<std::int8_t>(image, label);
      break;
    case NIFTI_TYPE_UINT8:
      FillVoxels<std::uint8_t>(image, label);
      break;
    case NIFTI_TYPE_INT16:
      FillVoxels<std::int16_t>(image, label);
      break;
    case NIFTI_TYPE_UINT16:
      FillVoxels<std::uint16_t>(image, label);
      break;
    case NIFTI_TYPE_INT32:
      FillVoxels<std::int32_t>(image, label);
      break;
    case NIFTI_TYPE_UINT32:
      FillVoxels<std::uint32_t>(image, label);
      break;
    case NIFTI_TYPE_INT64:
      FillVoxels<std::int64_t>(image, label);
      break;
    case NIFTI_TYPE_UINT64:
      FillVoxels<std::uint64_t>(image, label);
      break;
    case NIFTI_TYPE_FLOAT32:
      FillVoxels<float>(image, label);
      break;
    case NIFTI_TYPE_FLOAT64:
      FillVoxels<double>(image, label);
      break;
    default:
      ADD_FAILURE() << "no test data for datatype " << spec.datatype;
  }
  double qb, qc, qd, qx, qy, qz, dx, dy, dz, qfac;
  nifti_dmat44_to_quatern(ToNifti(spec.qform), &qb, &qc, &qd, &qx, &qy, &qz, &dx, &dy, &dz, &qfac);
  image->quatern_b = qb;
  image->quatern_c = qc;
  image->quatern_d = qd;
  image->qoffset_x = qx;
  image->qoffset_y = qy;
  image->qoffset_z = qz;
  image->qfac = qfac;
  image->dx = image->pixdim[1] = dx;
  image->dy = image->pixdim[2] = dy;
  image->dz = image->pixdim[3] = dz;
  image->qform_code = spec.qform_code;
  image->sform_code = spec.sform_code;
  image->sto_xyz = ToNifti(spec.sform);
  image->xyz_units = spec.xyz_units;
  image->scl_slope = spec.scl_slope;
  image->scl_inter = spec.scl_inter;
  return image;
}

// Reverses `count` elements of `size` bytes each, from byte `offset` on.
void SwapBytes(std::string& bytes, std::size_t offset, std::size_t size, std::size_t count) {
  for (std::size_t e = 0; e < count; ++e) {
    char* p = bytes.data() + offset + e * size;
    std::reverse(p, p + size);
  }
}

// Every numeric field of a NIfTI-2 header in the file bytes, swapped by the layout of nifti2.h
// (not by nifticlib's own swap routine, which the loader's reader uses).
void SwapNifti2Header(std::string& bytes) {
  using H = nifti_2_header;
  SwapBytes(bytes, offsetof(H, sizeof_hdr), 4, 1);
  SwapBytes(bytes, offsetof(H, datatype), 2, 2);  // datatype, bitpix
  SwapBytes(bytes, offsetof(H, dim), 8, 8);
  SwapBytes(bytes, offsetof(H, intent_p1), 8, 3);
  SwapBytes(bytes, offsetof(H, pixdim), 8, 8);
  SwapBytes(bytes, offsetof(H, vox_offset), 8, 1);
  SwapBytes(bytes, offsetof(H, scl_slope), 8, 6);  // scl_slope … toffset
  SwapBytes(bytes, offsetof(H, slice_start), 8, 2);
  SwapBytes(bytes, offsetof(H, qform_code), 4, 2);
  SwapBytes(bytes, offsetof(H, quatern_b), 8, 6);   // quatern_b … qoffset_z
  SwapBytes(bytes, offsetof(H, srow_x), 8, 12);     // srow_x, srow_y, srow_z
  SwapBytes(bytes, offsetof(H, slice_code), 4, 3);  // slice_code, xyzt_units, intent_code
}

void WriteBytes(const std::string& bytes, const fs::path& path, bool gzip) {
  if (gzip) {
    gzFile out = gzopen(path.c_str(), "wb");
    ASSERT_NE(out, nullptr);
    ASSERT_EQ(gzwrite(out, bytes.data(), static_cast<unsigned>(bytes.size())), static_cast<int>(bytes.size()));
    ASSERT_EQ(gzclose(out), Z_OK);
  } else {
    std::ofstream(path, std::ios::binary) << bytes;
  }
}

// Writes `spec` as NIfTI-2: one .nii (540-byte header, 4-byte extender, voxels at 544) or a
// .hdr/.img pair (magic "ni2", voxels at 0 of the .img). The header comes from nifticlib
// (nifti_convert_nim2n2hdr); the bytes are written here because nifticlib 3.0.1's
// nifti_image_write writes NIfTI-1 unless the image does not fit it, and for nifti_type NIFTI2_1
// writes no header at all (offset 0). `edit` may change the header first.
void WriteNifti2(const Nifti2File& spec, const fs::path& path, const std::function<void(nifti_2_header&)>& edit = {}) {
  nifti_image* image = MakeNiftiImage(spec);
  image->nifti_type = spec.pair ? NIFTI_FTYPE_NIFTI2_2 : NIFTI_FTYPE_NIFTI2_1;
  nifti_2_header header;
  ASSERT_EQ(nifti_convert_nim2n2hdr(image, &header), 0);
  // The whole 8-byte signature (nifticlib 3.0.1 writes only "n+2\0").
  std::memcpy(header.magic, spec.pair ? "ni2\0\r\n\032\n" : "n+2\0\r\n\032\n", 8);
  header.vox_offset = spec.pair ? 0 : 544;
  if (edit) edit(header);
  std::string bytes(reinterpret_cast<const char*>(&header), sizeof header);
  if (!spec.pair) bytes.append(4, '\0');  // extender: no extensions
  std::string voxels(static_cast<const char*>(image->data), static_cast<std::size_t>(image->nvox) * image->nbyper);
  if (spec.big_endian) {
    SwapNifti2Header(bytes);
    SwapBytes(voxels, 0, static_cast<std::size_t>(image->nbyper), static_cast<std::size_t>(image->nvox));
  }
  nifti_image_free(image);
  if (spec.pair) {
    WriteBytes(bytes, path, spec.gzip);
    WriteBytes(voxels, fs::path(path).replace_extension(".img"), spec.gzip);
  } else {
    WriteBytes(bytes + voxels, path, spec.gzip);
  }
}

// Writes `spec` as NIfTI-1 through nifticlib's own writer (floats in the header).
void WriteNifti1WithNifticlib(const Nifti2File& spec, const fs::path& path) {
  nifti_image* image = MakeNiftiImage(spec);
  nifti_set_filenames(image, path.c_str(), /*check=*/0, /*set_byte_order=*/1);
  image->nifti_type = NIFTI_FTYPE_NIFTI1_1;
  nifti_image_write(image);
  nifti_image_free(image);
}

void ExpectGeometry(const haptics::LabelVolume& v, const Geometry& g, double m_per_unit, double tol_m, double tol_dir) {
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(v.spacing()[a], g.spacing[a] * m_per_unit, tol_m) << "spacing " << a;
    EXPECT_NEAR(v.origin()[a], g.origin[a] * m_per_unit, tol_m) << "origin " << a;
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(v.direction()(r, a), g.direction(r, a), tol_dir) << "direction " << r << a;
  }
}

// Tolerances for a NIfTI-2 header, which stores doubles: srow and qoffset come back bit for bit;
// the qform's rotation goes matrix → quaternion → matrix in double (≈ 1e-15), and the spacing is
// a column length (a few ulp of 2.5 mm). 1e-12 (m, or unit vector components) is ≥ 1000× that.
constexpr double kNifti2TolM = 1e-12;
constexpr double kNifti2TolDir = 1e-12;

TEST_F(VolumeLoaderTest, Nifti2EveryIntegerTypeBothByteOrdersRawAndGzip) {
  const std::pair<int, const char*> types[] = {
      {NIFTI_TYPE_INT8, "char"},   {NIFTI_TYPE_UINT8, "unsigned_char"},
      {NIFTI_TYPE_INT16, "short"}, {NIFTI_TYPE_UINT16, "unsigned_short"},
      {NIFTI_TYPE_INT32, "int"},   {NIFTI_TYPE_UINT32, "unsigned_int"},
      {NIFTI_TYPE_INT64, "long"},  {NIFTI_TYPE_UINT64, "unsigned_long"},
  };
  for (const auto& [datatype, itk_name] : types) {
    for (const bool big_endian : {false, true}) {
      for (const bool gzip : {false, true}) {
        Nifti2File spec;
        spec.datatype = datatype;
        spec.big_endian = big_endian;
        spec.gzip = gzip;
        const fs::path path = dir_ / (std::string(nifti_datatype_string(datatype)) + (big_endian ? "_be" : "_le") +
                                      (gzip ? ".nii.gz" : ".nii"));
        WriteNifti2(spec, path);
        SCOPED_TRACE(path.string());
        EXPECT_TRUE(IsNifti2File(path));
        const LoadedVolume loaded = LoadLabelVolume(path);
        EXPECT_EQ(loaded.format, "nifti");
        EXPECT_EQ(loaded.pixel_type, itk_name);  // ITK's name for the same NIfTI-1 datatype
        EXPECT_TRUE(loaded.labels.entries().empty());
        const haptics::LabelVolume& v = loaded.volume;
        ASSERT_EQ(v.dims(), haptics::Index3(5, 4, 3));
        for (int k = 0; k < 3; ++k)
          for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 5; ++i)
              ASSERT_EQ(v.at({i, j, k}), WideLabel(datatype, i, j, k)) << i << "," << j << "," << k;
        ExpectGeometry(v, TestGeometry(), 1e-3, kNifti2TolM, kNifti2TolDir);
      }
    }
  }
}

// The NIfTI-2 reader (nifticlib) under seeded mutations of a valid file, little and big endian,
// raw and gzip (tests/support/loader_fuzz.h; the ITK formats are in loader_fuzz_test.cc): each
// mutation loads or is refused with an error naming the file.
TEST_F(VolumeLoaderTest, Nifti2SurvivesMutations) {
  unsigned seed = 50;
  for (bool big_endian : {false, true}) {
    for (bool gzip : {false, true}) {
      Nifti2File spec;
      spec.big_endian = big_endian;
      spec.gzip = gzip;
      const fs::path valid = dir_ / (gzip ? "valid.nii.gz" : "valid.nii");
      WriteNifti2(spec, valid);
      test::FuzzLoader(test::ReadFile(valid), dir_ / (gzip ? "m.nii.gz" : "m.nii"), 150, seed++,
                       [](const fs::path& p) { LoadLabelVolume(p); });
    }
  }
}

TEST_F(VolumeLoaderTest, Nifti2HeaderAndImagePair) {
  Nifti2File spec;
  spec.datatype = NIFTI_TYPE_UINT16;
  spec.pair = true;
  spec.big_endian = true;
  WriteNifti2(spec, dir_ / "pair.hdr");
  ASSERT_TRUE(fs::exists(dir_ / "pair.img"));
  const LoadedVolume loaded = LoadLabelVolume(dir_ / "pair.hdr");
  EXPECT_EQ(loaded.pixel_type, "unsigned_short");
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) ASSERT_EQ(loaded.volume.at({i, j, k}), WideLabel(spec.datatype, i, j, k));
  ExpectGeometry(loaded.volume, TestGeometry(), 1e-3, kNifti2TolM, kNifti2TolDir);
}

TEST_F(VolumeLoaderTest, Nifti2IsDetectedByContentNotByName) {
  WriteImage<itk::Image<std::uint8_t, 3>>(MakeImage<std::uint8_t>(), dir_ / "one.nii", itk::NiftiImageIO::New(), false);
  WriteImage<itk::Image<std::uint8_t, 3>>(MakeImage<std::uint8_t>(), dir_ / "one.nii.gz", itk::NiftiImageIO::New(),
                                          true);
  WriteImage<itk::Image<std::uint8_t, 3>>(MakeImage<std::uint8_t>(), dir_ / "a.nrrd", itk::NrrdImageIO::New(), false);
  EXPECT_FALSE(IsNifti2File(dir_ / "one.nii"));  // sizeof_hdr 348
  EXPECT_FALSE(IsNifti2File(dir_ / "one.nii.gz"));
  EXPECT_FALSE(IsNifti2File(dir_ / "a.nrrd"));
  EXPECT_FALSE(IsNifti2File(WriteText("short.nii", "n+")));
  EXPECT_FALSE(IsNifti2File(dir_ / "missing.nii"));
  Nifti2File spec;
  spec.big_endian = true;
  spec.gzip = true;
  WriteNifti2(spec, dir_ / "two.nii.gz");
  EXPECT_TRUE(IsNifti2File(dir_ / "two.nii.gz"));
  // Uncompressed NIfTI-2 bytes under a .nii.gz name: zlib (and nifticlib through it) read them as
  // they are, so the name's promise of gzip does not matter.
  spec.gzip = false;
  WriteNifti2(spec, dir_ / "raw_named_gz.nii.gz");
  EXPECT_TRUE(IsNifti2File(dir_ / "raw_named_gz.nii.gz"));
  const haptics::LabelVolume v = LoadLabelVolume(dir_ / "raw_named_gz.nii.gz").volume;
  EXPECT_EQ(v.at({4, 3, 2}), WideLabel(spec.datatype, 4, 3, 2));
  // NIfTI-1 stays with ITK, whatever the name: a NIfTI-1 file named like anything else loads.
  fs::copy_file(dir_ / "one.nii", dir_ / "one_renamed.nii");
  EXPECT_EQ(LoadLabelVolume(dir_ / "one_renamed.nii").format, "nifti");
}

TEST_F(VolumeLoaderTest, Nifti2MatchesTheSameVolumeWrittenAsNifti1ByItk) {
  // MakeImage<T>() written by ITK as NIfTI-1 (qform and sform, both SCANNER_ANAT) and the same
  // volume as NIfTI-2 with the same labels: the two load to the same geometry and labels.
  // Tolerance: NIfTI-1 holds float32 (relative 6e-8 of |values| ≤ 60 mm, and a float quaternion
  // whose rotation is good to ~1e-7), so 1e-7 m and 1e-6 per direction component, as above.
  for (const bool gzip : {false, true}) {
    const std::string ext = gzip ? ".nii.gz" : ".nii";
    WriteImage<itk::Image<std::int16_t, 3>>(MakeImage<std::int16_t>(), dir_ / ("v1" + ext), itk::NiftiImageIO::New(),
                                            gzip);
    Nifti2File spec;
    spec.datatype = NIFTI_TYPE_INT16;
    spec.gzip = gzip;
    spec.label = [](int i, int j, int k) { return std::int64_t{Pattern(i, j, k)}; };
    WriteNifti2(spec, dir_ / ("v2" + ext));
    SCOPED_TRACE(ext);
    ASSERT_FALSE(IsNifti2File(dir_ / ("v1" + ext)));
    ASSERT_TRUE(IsNifti2File(dir_ / ("v2" + ext)));
    const LoadedVolume one = LoadLabelVolume(dir_ / ("v1" + ext));
    const LoadedVolume two = LoadLabelVolume(dir_ / ("v2" + ext));
    EXPECT_EQ(one.format, two.format);
    EXPECT_EQ(one.pixel_type, two.pixel_type);
    EXPECT_EQ(one.volume.dims(), two.volume.dims());
    EXPECT_EQ(one.volume.labels(), two.volume.labels());
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(one.volume.spacing()[a], two.volume.spacing()[a], 1e-7);
      EXPECT_NEAR(one.volume.origin()[a], two.volume.origin()[a], 1e-7);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(one.volume.direction()(r, a), two.volume.direction()(r, a), 1e-6);
    }
    // And a voxel centre, in the world (X_WV = identity), end to end.
    const Vec3 p1 = one.volume.IndexToWorld(Vec3(4, 3, 2));
    const Vec3 p2 = two.volume.IndexToWorld(Vec3(4, 3, 2));
    EXPECT_LT((p1 - p2).norm(), 1e-7);
    // The NIfTI-2 file against the geometry written, at double precision.
    ExpectGeometry(two.volume, TestGeometry(), 1e-3, kNifti2TolM, kNifti2TolDir);
  }
}

TEST_F(VolumeLoaderTest, Nifti2ChoosesSformOrQformAsItkDoesForNifti1) {
  // The same header as NIfTI-1 (nifticlib's writer; loaded by ITK 5.2) and as NIfTI-2 (loaded by
  // nifticlib): every case of the sform/qform choice gives the same geometry, and the expected one.
  const Geometry q = ReflectedGeometry();  // qfac −1
  Geometry s = TestGeometry();             // a different rotation and origin, the same spacing
  s.direction = Eigen::AngleAxisd(0.5, Vec3::UnitX()).toRotationMatrix() * s.direction;
  s.origin = Vec3(1.0, -2.0, 3.5);
  const Geometry none{q.spacing, Vec3::Zero(), Mat3::Identity()};
  struct Case {
    const char* name;
    int qform_code;
    int sform_code;
    const Geometry* expected;
  };
  const Case cases[] = {
      {"qform_only", NIFTI_XFORM_SCANNER_ANAT, 0, &q},
      {"sform_only", 0, NIFTI_XFORM_ALIGNED_ANAT, &s},
      {"sform_scanner_anat_wins", NIFTI_XFORM_SCANNER_ANAT, NIFTI_XFORM_SCANNER_ANAT, &s},
      {"qform_wins_over_aligned_sform", NIFTI_XFORM_SCANNER_ANAT, NIFTI_XFORM_ALIGNED_ANAT, &q},
      {"qform_wins_over_mni_sform", NIFTI_XFORM_ALIGNED_ANAT, NIFTI_XFORM_MNI_152, &q},
      {"neither", 0, 0, &none},
  };
  for (const Case& c : cases) {
    Nifti2File spec;
    spec.datatype = NIFTI_TYPE_UINT8;
    spec.qform = RasAffine(q);
    spec.sform = RasAffine(s);
    spec.qform_code = c.qform_code;
    spec.sform_code = c.sform_code;
    const fs::path one = dir_ / (std::string(c.name) + "_1.nii");
    const fs::path two = dir_ / (std::string(c.name) + "_2.nii");
    WriteNifti1WithNifticlib(spec, one);
    WriteNifti2(spec, two);
    SCOPED_TRACE(c.name);
    ASSERT_FALSE(IsNifti2File(one));
    ASSERT_TRUE(IsNifti2File(two));
    const haptics::LabelVolume v1 = LoadLabelVolume(one).volume;
    const haptics::LabelVolume v2 = LoadLabelVolume(two).volume;
    ExpectGeometry(v1, *c.expected, 1e-3, 1e-7, 1e-6);  // float32 header, as above
    ExpectGeometry(v2, *c.expected, 1e-3, kNifti2TolM, kNifti2TolDir);
    EXPECT_EQ(v1.labels(), v2.labels());
  }
}

TEST_F(VolumeLoaderTest, Nifti2HonoursXyztUnits) {
  // The same header numbers in micron, metre and unknown (= mm): every length scales, the
  // origin as well as the spacing. Relative tolerance: double storage, 1e-12.
  const std::pair<int, double> units[] = {
      {NIFTI_UNITS_MICRON, 1e-6}, {NIFTI_UNITS_METER, 1.0}, {NIFTI_UNITS_MM, 1e-3}, {NIFTI_UNITS_UNKNOWN, 1e-3}};
  for (const auto& [code, m_per_unit] : units) {
    Nifti2File spec;
    spec.xyz_units = code;
    const fs::path path = dir_ / ("units" + std::to_string(code) + ".nii");
    WriteNifti2(spec, path);
    SCOPED_TRACE(path.string());
    const haptics::LabelVolume v = LoadLabelVolume(path).volume;
    ExpectGeometry(v, TestGeometry(), m_per_unit, 1e-12 * 60.0 * m_per_unit, kNifti2TolDir);
  }
}

TEST_F(VolumeLoaderTest, Nifti2BadFilesNameTheFileAndTheReason) {
  Nifti2File good;
  WriteNifti2(good, dir_ / "good.nii");
  const std::uintmax_t size = fs::file_size(dir_ / "good.nii");
  ASSERT_EQ(size, 544u + 60u * 2u);

  fs::copy_file(dir_ / "good.nii", dir_ / "short_header.nii");
  fs::resize_file(dir_ / "short_header.nii", 300);
  ExpectLoadError(dir_ / "short_header.nii", "truncated NIfTI-2 header: 300 of 540 bytes");

  fs::copy_file(dir_ / "good.nii", dir_ / "short_data.nii");
  fs::resize_file(dir_ / "short_data.nii", 544 + 30);
  ExpectLoadError(dir_ / "short_data.nii", "voxel data");

  // A gzip stream cut short inside the voxels.
  good.gzip = true;
  WriteNifti2(good, dir_ / "cut.nii.gz");
  good.gzip = false;
  fs::resize_file(dir_ / "cut.nii.gz", fs::file_size(dir_ / "cut.nii.gz") - 20);
  ExpectLoadError(dir_ / "cut.nii.gz", "voxel data");

  Nifti2File floats;
  floats.datatype = NIFTI_TYPE_FLOAT32;
  WriteNifti2(floats, dir_ / "float32.nii");
  ExpectLoadError(dir_ / "float32.nii", "datatype FLOAT32 (code 16) is not an integer type: labels must be integers");
  floats.datatype = NIFTI_TYPE_FLOAT64;
  floats.big_endian = true;
  WriteNifti2(floats, dir_ / "float64_be.nii");
  ExpectLoadError(dir_ / "float64_be.nii", "datatype FLOAT64");

  Nifti2File scaled;
  scaled.scl_slope = 2.0;
  WriteNifti2(scaled, dir_ / "scaled.nii");
  ExpectLoadError(dir_ / "scaled.nii", "INT16 is scaled (scl_slope 2, scl_inter 0): labels must be integers");
  scaled.scl_slope = 1.0;  // the identity scaling is no scaling
  WriteNifti2(scaled, dir_ / "identity_scaling.nii");
  EXPECT_EQ(LoadLabelVolume(dir_ / "identity_scaling.nii").volume.at({4, 0, 0}), WideLabel(scaled.datatype, 4, 0, 0));

  WriteNifti2(good, dir_ / "magic.nii", [](nifti_2_header& h) { std::memcpy(h.magic, "n+1\0", 4); });
  ExpectLoadError(dir_ / "magic.nii", "magic");

  Nifti2File series;
  series.dim = {4, 5, 4, 3, 2, 1, 1, 1};
  WriteNifti2(series, dir_ / "series.nii");
  ExpectLoadError(dir_ / "series.nii", "image has 4 dimensions (5 x 4 x 3 x 2)");
  series.dim = {4, 5, 4, 3, 1, 1, 1, 1};  // a trailing singleton dimension is still 3D, as in ITK
  WriteNifti2(series, dir_ / "singleton.nii");
  EXPECT_EQ(LoadLabelVolume(dir_ / "singleton.nii").volume.dims(), haptics::Index3(5, 4, 3));
  Nifti2File flat;
  flat.dim = {2, 5, 4, 1, 1, 1, 1, 1};
  WriteNifti2(flat, dir_ / "flat.nii");
  ExpectLoadError(dir_ / "flat.nii", "image has 2 dimensions");

  WriteNifti2(good, dir_ / "units.nii", [](nifti_2_header& h) { h.xyzt_units = 5; });
  ExpectLoadError(dir_ / "units.nii", "xyzt_units spatial code 5");

  // An sform that is not a rotation times pixdim, and no qform: ITK 5.2 refuses it for NIfTI-1.
  Nifti2File skew;
  skew.qform_code = 0;
  skew.sform(0, 1) += 0.3;
  WriteNifti2(skew, dir_ / "skew.nii");
  ExpectLoadError(dir_ / "skew.nii", "not a rotation times pixdim");
  WriteNifti1WithNifticlib(skew, dir_ / "skew1.nii");
  ExpectLoadError(dir_ / "skew1.nii", "cannot read the header");  // ITK's refusal, for comparison
  // With a qform beside it, the qform serves (ITK does the same).
  skew.qform_code = NIFTI_XFORM_SCANNER_ANAT;
  WriteNifti2(skew, dir_ / "skew_with_qform.nii");
  ExpectGeometry(LoadLabelVolume(dir_ / "skew_with_qform.nii").volume, TestGeometry(), 1e-3, kNifti2TolM,
                 kNifti2TolDir);

  // NIfTI-2 content under a name nifticlib cannot open (it finds files by extension).
  fs::copy_file(dir_ / "good.nii", dir_ / "volume.dat");
  ExpectLoadError(dir_ / "volume.dat", "not named .nii, .nii.gz or .hdr");
}

// Label maps hold 0 and positive labels; a CT's negative Hounsfield units and an image's
// fractional floats are refused as intensity images, naming the voxel.
TEST_F(VolumeLoaderTest, IntensityImagesAreRefused) {
  auto ct = MakeImage<std::int16_t>();
  ct->SetPixel({{2, 1, 1}}, -1000);  // air in Hounsfield units
  WriteImage<itk::Image<std::int16_t, 3>>(ct, dir_ / "ct.nrrd", itk::NrrdImageIO::New(), true);
  ExpectLoadError(dir_ / "ct.nrrd", "voxel (2, 1, 1) holds -1000");
  ExpectLoadError(dir_ / "ct.nrrd", "this looks like an intensity image (CT/MRI), not a label map");

  auto mri = MakeImage<float>();
  mri->SetPixel({{4, 3, 2}}, 17.25f);
  WriteImage<itk::Image<float, 3>>(mri, dir_ / "mri.nrrd", itk::NrrdImageIO::New(), false);
  ExpectLoadError(dir_ / "mri.nrrd", "float voxels with non-integer values (17.25 at voxel (4, 3, 2))");
  ExpectLoadError(dir_ / "mri.nrrd", "intensity image");

  // Whole numbers in floats: a label map saved with the wrong type.
  WriteImage<itk::Image<float, 3>>(MakeImage<float>(), dir_ / "whole.nrrd", itk::NrrdImageIO::New(), false);
  ExpectLoadError(dir_ / "whole.nrrd", "holds whole numbers only, but labels must be integers");
}

// More distinct values than a label map holds, unless a label table names them.
TEST_F(VolumeLoaderTest, TooManyUnnamedLabelsAreRefused) {
  using Image = itk::Image<std::int32_t, 3>;
  auto image = Image::New();
  image->SetRegions(Image::RegionType(itk::Size<3>{{16, 16, 2}}));  // 512 voxels
  image->Allocate();
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) image->SetPixel({{i, j, k}}, 1 + i + 16 * j + 256 * k);  // 512 values
  WriteImage<Image>(image, dir_ / "many.nrrd", itk::NrrdImageIO::New(), false);
  LoadedVolume v = LoadLabelVolume(dir_ / "many.nrrd");  // the loader reads it; the count is checked after
  try {
    CheckLabelMap(v, dir_ / "many.nrrd");
    ADD_FAILURE() << "512 unnamed labels accepted";
  } catch (const VolumeLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 255 distinct label values"), std::string::npos) << e.what();
  }
  // Naming all but kMaxUnnamedLabels of them makes it a label map.
  for (int id = 1; id <= 512 - kMaxUnnamedLabels; ++id) v.labels.Add({id, fmt::format("l{}", id), {1, 2, 3}});
  EXPECT_NO_THROW(CheckLabelMap(v, dir_ / "many.nrrd"));
  v.labels = {};
  for (int id = 1; id <= 512 - kMaxUnnamedLabels - 1; ++id) v.labels.Add({id, fmt::format("l{}", id), {1, 2, 3}});
  EXPECT_THROW(CheckLabelMap(v, dir_ / "many.nrrd"), VolumeLoadError);
}

// A header claiming more voxels than the memory budget is refused before its data are read: the
// 1 KB file below claims 1290³ int64 voxels (17 GB) and holds none.
TEST_F(VolumeLoaderTest, HeaderPastTheMemoryBudgetIsRefusedBeforeReading) {
  std::string text =
      "NRRD0004\ntype: int64\ndimension: 3\nsizes: 1290 1290 1290\nencoding: raw\n"
      "endian: little\nspace: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
      "space origin: (0,0,0)\n\n";
  text.append(1000, '\0');
  const fs::path p = WriteText("huge.nrrd", text);
  ExpectLoadError(p,
                  "the volume's 1290 x 1290 x 1290 voxels of long_long (8 bytes each, its header) would need about "
                  "32 GiB, more than the memory budget of 4 GiB");
}

}  // namespace
}  // namespace hapnav::sim
