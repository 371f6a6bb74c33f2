// LoadLabelVolume: formats, integer types, units, orientation (LPS, metres) and bad files.

// ITK 5.2 bundles an Eigen 3.3 under the system Eigen's include guards: use the system one.
#define ITK_USE_SYSTEM_EIGEN
#include "sim/volume_loader.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkMetaImageIO.h"
#include "itkNiftiImageIO.h"
#include "itkNrrdImageIO.h"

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
  ExpectLoadError(WriteText("bad_unit.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nspace: left-posterior-superior\n"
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

}  // namespace
}  // namespace hapnav::sim
