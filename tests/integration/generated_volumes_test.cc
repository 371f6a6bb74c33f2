// Issue 12's real-data suite on label volumes the test writes to disk with the properties real
// files have — one voxel thin (plates and a line), coarse (2 mm), anisotropic (0.5 × 0.5 × 3 mm),
// an oblique direction matrix with det −1 (a NIfTI whose qform has qfac −1) — each run through the
// whole path a user's file takes: the loader, the scenario, the world's objects and fields, the
// Bullet arm and the force models, at the default smoothing and without it.
//
// Each run lowers the tool head-on along the structure's world normal n until its tip is 0.5 mm
// past the top face — through the 0.25 mm plate, past the middle of the 1 mm ones — with max_normal
// on 128 Fibonacci satellites (dense enough to leave no gap on the 2 mm aura) and the gap-free
// continuous_aura, and asserts over its ticks:
//  - the tool's surface reached the labelled voxels (contact ticks, by the run's tool_distance);
//  - neither model leaves a contact tick unfelt (haptics/unfelt_contact.h);
//  - on a plate, max_normal's force at contact depth d is at least 0.9·g(m + δ + d) — the field
//    guarantee's "one voxel thick is felt, within 10 %" (docs/force-models.md), carried through the
//    file and the arm — and points along n within 1°, on every tick: the plate's interior is flat,
//    so the field's normal there is n (the plate is 40 mm wide, its rim out of the satellites'
//    reach), and past the plate's middle the satellites read the face their roots came in through
//    (haptics/entry_side.h);
//  - the continuous aura reads the nearest face and keeps no memory: past the middle it pushes
//    out through the far face, so its direction and full force are asserted on the entry side only
//    (the tip more than a tenth of the thickness above the middle).

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "haptics/unfelt_contact.h"
#include "sim/io/volume_loader.h"
#include "sim/io/volume_writer.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_runner.h"

namespace hapnav::sim {
namespace {

namespace fs = std::filesystem;
using haptics::Index3;
using haptics::LabelVolume;
using haptics::Mat3;
using haptics::Vec3;

constexpr double mm = 1e-3;
constexpr double kPlateWidth_m = 40 * mm;  // far wider than the aura's reach (3 mm) around the tip
constexpr double kDepth_m = 0.5 * mm;      // how deep the tip goes past the structure's top face
// The force's direction on the plate's flat interior is n up to rounding; 1° is far below the
// 60° the unfelt rule allows, and far above float noise.
constexpr double kDirectionBound_deg = 1.0;
constexpr double kFeltWithin = 0.9;  // the field guarantee's 10 %
// At the structure's middle the nearest face switches from the entry face to the far one and the
// continuous aura's normal with it: its readings are asserted more than a tenth of the thickness
// above the middle.
constexpr double kMiddleBand = 0.1;

enum class Structure { kPlate, kLine };

struct VolumeCase {
  std::string name;
  std::string file;  // its extension picks the format
  Vec3 spacing_m;
  Mat3 direction = Mat3::Identity();
  Structure structure = Structure::kPlate;
};

// det −1 with negative entries and an oblique plate normal (column 2 is 23° off the vertical),
// as a NIfTI with qfac −1 stores it.
Mat3 ReflectedOblique() {
  return Eigen::AngleAxisd(0.4, Vec3(1, -0.5, 0).normalized()).toRotationMatrix() * Vec3(1, -1, 1).asDiagonal();
}

std::vector<VolumeCase> Cases() {
  return {
      {"plate_0p25mm_nrrd", "plate.nrrd", Vec3::Constant(0.25 * mm)},
      {"plate_1mm_oblique_qfac_minus_1_nifti", "plate.nii", Vec3::Constant(1 * mm), ReflectedOblique()},
      {"plate_2mm_one_slice_nifti_gz", "plate.nii.gz", Vec3::Constant(2 * mm)},
      {"plate_anisotropic_0p5x0p5x3mm_nrrd", "plate.nrrd", Vec3(0.5 * mm, 0.5 * mm, 3 * mm)},
      {"line_1mm_nrrd", "line.nrrd", Vec3::Constant(1 * mm), Mat3::Identity(), Structure::kLine},
  };
}

// A structure one voxel thick across index axis 2 (a plate spanning axes 0 and 1, or a line
// along axis 0), two empty slices either side, in a volume whose origin puts its centre near the
// world point (0.02, 0, 0.005) the bundled arm's placement reaches.
LabelVolume MakeVolume(const VolumeCase& c) {
  const int n0 = static_cast<int>(std::ceil(kPlateWidth_m / c.spacing_m.x()));
  const int n1 = c.structure == Structure::kPlate ? static_cast<int>(std::ceil(kPlateWidth_m / c.spacing_m.y())) : 5;
  const Index3 dims(n0, n1, 5);
  const Vec3 half_extent = c.direction * c.spacing_m.cwiseProduct(Vec3(dims.x() - 1, dims.y() - 1, dims.z() - 1)) / 2;
  LabelVolume v(dims, Vec3(0.02, 0.0, 0.005) - half_extent, c.spacing_m, c.direction);
  for (int j = 0; j < dims.y(); ++j)
    for (int i = 0; i < dims.x(); ++i)
      if (c.structure == Structure::kPlate || j == dims.y() / 2) v.set(Index3(i, j, 2), 1);
  return v;
}

std::string Yaml(const Vec3& v) {
  std::ostringstream o;
  o.precision(17);
  o << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return o.str();
}

// NIfTI-1's qfac is pixdim[0], the float at byte 76 of the header.
float NiftiQfac(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  f.seekg(76);
  float qfac = 0.0f;
  f.read(reinterpret_cast<char*>(&qfac), sizeof qfac);
  return qfac;
}

class GeneratedVolume : public ::testing::TestWithParam<std::tuple<VolumeCase, int>> {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& ch : name)
      if (ch == '/') ch = '_';
    dir_ = fs::temp_directory_path() / ("hapnav_generated_volume_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(GeneratedVolume, EveryContactIsFeltAlongTheStructuresNormal) {
  const auto& [c, smoothing] = GetParam();
  const fs::path file = dir_ / c.file;
  WriteLabelVolume(MakeVolume(c), file, /*compress=*/c.file.ends_with(".gz"));

  // The file as a user's scenario reads it: where its labelled slice lies in the world.
  const LabelVolume loaded = LoadLabelVolume(file).volume;
  ASSERT_NEAR((loaded.direction() - c.direction).norm(), 0.0, 1e-6) << "the file did not keep its direction";
  if (c.file == "plate.nii") {
    ASSERT_EQ(NiftiQfac(file), -1.0f) << "the reflected direction should be stored with qfac -1";
  }
  const Index3 dims = loaded.dims();
  const Vec3 centre = loaded.IndexToWorld(Vec3((dims.x() - 1) / 2.0, dims.y() / 2, 2));
  Vec3 n = (loaded.IndexToWorld(Vec3(0, 0, 1)) - loaded.IndexToWorld(Vec3(0, 0, 0))).normalized();
  if (n.z() < 0) n = -n;  // approach from above
  const double thickness = loaded.spacing().z();
  const double half_thickness = thickness / 2;
  const Vec3 to = centre + n * (half_thickness - kDepth_m);
  const Vec3 from = to + n * 9 * mm;
  // The bundled arm reaches targets 0.247 m ahead of its base and 0.05 m above it.
  const Vec3 base = to - Vec3(0.247, -0.004, 0.047);

  std::ostringstream yaml;
  yaml << "world:\n"
       << "  robot:\n"
       << "    urdf: " << (fs::path(HAPNAV_SOURCE_DIR) / "models/robot/microsurgery_arm.urdf").string() << "\n"
       << "    tool_link: tool_link\n"
       << "    base: {xyz: " << Yaml(base) << "}\n"
       << "    tool_frame: {xyz: [0, 0, 0.045], rpy: [3.141592653589793, 0, 0]}\n"
       << "  tool: {shape: cylinder, radius: 0.001, length: 0.045}\n"
       << "  anatomy:\n"
       << "    volume:\n"
       << "      file: " << file.string() << "\n"
       << "untouchable:\n"
       << "  objects: [1]\n"
       << "haptics:\n"
       << "  layout: fibonacci\n  satellites: 128\n"
       << "  aura: 0.002\n"
       << "  field_smoothing: " << smoothing << "\n"
       << "  models: [max_normal, continuous_aura]\n"
       << "trajectory:\n"
       << "  kind: approach\n"
       << "  from: " << Yaml(from) << "\n"
       << "  to: " << Yaml(to) << "\n"
       << "  speed: 0.005\n"
       << "  tool_axis: " << Yaml(n) << "\n"
       << "run: {seed: 1}\n";
  const fs::path scenario_file = dir_ / "scenario.yaml";
  std::ofstream(scenario_file) << yaml.str();

  const Scenario scenario = LoadScenario(scenario_file);
  const RunOutput r = RunScenario(scenario);
  ASSERT_EQ(r.models.size(), 2u);
  ASSERT_TRUE(r.tracking.followed) << r.tracking.cause;
  ASSERT_EQ(r.models[0].kind, haptics::ForceModelKind::kMaxNormal);
  const haptics::UnfeltContactRule rule =
      haptics::UnfeltContactRule::For(haptics::MakeForceModel(haptics::ForceModelKind::kMaxNormal, scenario.haptics));

  const bool plate = c.structure == Structure::kPlate;
  for (const ModelRun& m : r.models) {
    SCOPED_TRACE(haptics::ToString(m.kind));
    const bool continuous = m.kind == haptics::ForceModelKind::kContinuousAura;
    // The tip goes 0.5 mm past the top face: hundreds of 1 ms ticks at 5 mm/s and in the hold.
    EXPECT_GE(m.unfelt.contact_ticks, 50);
    EXPECT_EQ(m.unfelt.unfelt_ticks, 0) << "deepest unfelt " << m.unfelt.deepest_unfelt_m / mm << " mm";
    if (!plate) continue;
    double worst_deg = 0.0, worst_ratio = 1e9;
    for (std::size_t k = 0; k < r.ticks.size(); ++k) {
      // The continuous aura's direction and full force are asserted on the entry side of the
      // plate's middle only (see the file comment); max_normal's everywhere.
      const bool above_middle = (r.ticks[k].tip_W - centre).dot(n) > kMiddleBand * thickness;
      if (continuous && !above_middle) continue;
      const Vec3& f = m.results[k].force_W;
      const double d = -r.ticks[k].tool_distance_m;
      if (f.norm() > 1e-3)
        worst_deg = std::max(worst_deg, std::acos(std::clamp(f.normalized().dot(n), -1.0, 1.0)) * 180 / M_PI);
      if (d > 0) worst_ratio = std::min(worst_ratio, f.norm() / rule.OwedForce_N(d));
    }
    std::printf(
        "%s, smoothing %d, %s: %ld of %ld contact ticks unfelt; off n by at most %.4f deg; in contact |F| >= %.4f "
        "of g(m + delta + d)\n",
        c.name.c_str(), smoothing, haptics::ToString(m.kind).data(), static_cast<long>(m.unfelt.unfelt_ticks),
        static_cast<long>(m.unfelt.contact_ticks), worst_deg, worst_ratio);
    EXPECT_LE(worst_deg, kDirectionBound_deg);
    EXPECT_GE(worst_ratio, kFeltWithin);
  }
}

INSTANTIATE_TEST_SUITE_P(Files, GeneratedVolume,
                         ::testing::Combine(::testing::ValuesIn(Cases()), ::testing::Values(0, 1)),
                         [](const auto& info) {
                           return std::get<0>(info.param).name + "_smoothing_" +
                                  std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace hapnav::sim
