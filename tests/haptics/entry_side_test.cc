// The entry side of a thin structure (haptics/entry_side.h): its state machine on its own, and
// max_normal pushed through plates one voxel thick — past the middle and out through the far face —
// keeping the force of the face the tool came in through.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "haptics/entry_side.h"
#include "haptics/force_model.h"
#include "haptics/tool_surface_distance.h"
#include "haptics/voxel_distance_field.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;
constexpr double kAura = 2 * mm;
const Vec3 kUp = Vec3::UnitZ();
const Vec3 kDown = -Vec3::UnitZ();

// A root moving down through a plate of thickness h (top face at z = 0) read as an exact field:
// φ = distance to the nearer face, normal towards it; the satellite's s points down.
struct PlateReading {
  double phi;
  Vec3 normal;
};
PlateReading Plate(double z, double h) {
  const double to_top = z, to_bottom = -h - z;  // signed distances outside the faces
  if (z > -h / 2) return {to_top >= 0 ? to_top : std::max(to_top, to_bottom), kUp};
  return {to_bottom >= 0 ? to_bottom : std::max(to_top, to_bottom), kDown};
}

TEST(EntrySide, PastTheMiddleReadsTheDepthBelowTheEntryFaceAlongItsNormal) {
  const double h = 1 * mm, step = 5e-6;
  EntrySide e;
  double last_x = 0.0;
  int replaced_count = 0;
  // 5 µm steps from 0.5 mm above the plate to just short of an aura below its bottom face.
  for (double z = 0.5 * mm; z > -h - kAura + step; z -= step) {
    const PlateReading r = Plate(z, h);
    double x = -1.0;
    Vec3 n = Vec3::Zero();
    const bool replaced = e.Update(Vec3(0, 0, z), r.phi, r.normal, kDown, 0.0, kAura, &x, &n);
    if (r.normal == kUp) {
      EXPECT_FALSE(replaced) << "z " << z / mm << " mm: on the entry side the reading is the field's own";
      continue;
    }
    ASSERT_TRUE(replaced) << "z " << z / mm << " mm";
    ++replaced_count;
    // The depth below the entry face plus the aura, along the entry face's normal. The deepest
    // entry-side reading is that of the last step before the middle, up to one step short of h/2,
    // so the depth is up to two steps short.
    EXPECT_NEAR(x, -z + kAura, 2 * step + 1e-12) << "z " << z / mm << " mm";
    EXPECT_EQ(n, kUp);
    EXPECT_GE(x, last_x);  // grows while the root pushes on
    last_x = x;
  }
  EXPECT_GT(replaced_count, 400);  // from the middle to an aura past the far face: 2.5 mm of 5 µm steps
  // More than an aura past the far face, the memory is gone.
  double x = -1.0;
  Vec3 n;
  const double z = -h - kAura - 10 * step;
  EXPECT_FALSE(e.Update(Vec3(0, 0, z), Plate(z, h).phi, kDown, kDown, 0.0, kAura, &x, &n));
  EXPECT_FALSE(e.active());
  EXPECT_EQ(x, -1.0);
}

TEST(EntrySide, ARootThatRetreatsThroughTheEntryFaceForgets) {
  EntrySide e;
  double x = 0.0;
  Vec3 n;
  EXPECT_FALSE(e.Update(Vec3(0, 0, -0.2 * mm), -0.2 * mm, kUp, kDown, 0.0, kAura, &x, &n));
  EXPECT_TRUE(e.active());
  EXPECT_FALSE(e.Update(Vec3(0, 0, 0.1 * mm), 0.1 * mm, kUp, kDown, 0.0, kAura, &x, &n));
  EXPECT_FALSE(e.active());
}

TEST(EntrySide, AJumpForgets) {
  EntrySide e;
  double x = 0.0;
  Vec3 n;
  e.Update(Vec3(0, 0, -0.4 * mm), -0.4 * mm, kUp, kDown, 0.0, kAura, &x, &n);
  ASSERT_TRUE(e.active());
  // The same reading past the middle, but from a root 1 mm away: read as a first contact.
  x = -1.0;
  EXPECT_FALSE(e.Update(Vec3(1 * mm, 0, -0.6 * mm), -0.4 * mm, kDown, kDown, 0.0, kAura, &x, &n));
  EXPECT_EQ(x, -1.0);
}

TEST(EntrySide, NonFiniteReadingsForgetAndReplaceNothing) {
  EntrySide e;
  double x = 0.0;
  Vec3 n;
  e.Update(Vec3(0, 0, -0.4 * mm), -0.4 * mm, kUp, kDown, 0.0, kAura, &x, &n);
  ASSERT_TRUE(e.active());
  EXPECT_FALSE(e.Update(Vec3(0, 0, -0.4 * mm), std::nan(""), kUp, kDown, 0.0, kAura, &x, &n));
  EXPECT_FALSE(e.active());
}

// max_normal (cube26 and 128 Fibonacci satellites) lowered through plates one voxel thick at
// 0.25, 1 and 2 mm voxels, 5 µm a step, from above to 0.5 mm below the plate's bottom face: while
// the tool's surface is in the plate (depth d by ToolSurfaceDistance) the force is at least
// 0.9·k·(δ + d) — the field guarantee's 10 % — and points out of the entry face within 1°. Without
// the entry side the force dropped from 0.84 to 0.10 N (cube26, 1 mm plate) the step the tip
// passed the middle, and a pierced 0.25 mm plate pulled the tool on through.
TEST(EntrySide, MaxNormalPushesBackThroughTheEntryFaceOfAPiercedPlate) {
  for (LayoutKind layout : {LayoutKind::kCube26, LayoutKind::kFibonacci}) {
    HapticsConfig config;
    config.layout.kind = layout;
    config.layout.count = layout == LayoutKind::kFibonacci ? 128 : 26;
    const double k = 350.0;
    const ToolSurfaceDistance tool_distance(config.tool);
    for (double h : {0.25 * mm, 1 * mm, 2 * mm}) {
      SCOPED_TRACE(std::string(ToString(layout)) + ", plate " + std::to_string(h / mm) + " mm");
      ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
      const int across = static_cast<int>(std::ceil(40 * mm / h));  // the rim out of the normals' smoothing reach
      const Index3 dims(across, across, 3);
      const LabelVolume volume(dims, Vec3::Zero(), Vec3::Constant(h));
      std::vector<std::uint8_t> mask(volume.voxel_count(), 0);
      for (int j = 0; j < across; ++j)
        for (int i = 0; i < across; ++i) mask[static_cast<std::size_t>(i + across * (j + across))] = 1;
      VoxelFieldConfig options;
      options.padding_m = 3 * mm;
      const VoxelDistanceField plate = VoxelDistanceField::FromMask(volume, mask, options);
      const Vec3 top = volume.IndexToWorld(Vec3(0.5 * (across - 1), 0.5 * (across - 1), 1.5));
      int in_contact = 0;
      for (double z = 1 * mm; z > -h - 0.5 * mm; z -= 5e-6) {
        Pose X_WT = Pose::Identity();  // tool axis +z: the body above the tip
        X_WT.translation() = top + z * kUp;
        const ForceResult r = model.Evaluate(X_WT, plate);
        ASSERT_FALSE(r.fault);
        const double d = -tool_distance(X_WT, plate);
        if (d <= 0.0) continue;
        ++in_contact;
        ASSERT_GE(r.force_W.norm(), 0.9 * k * (kAura + d)) << "tip " << z / mm << " mm from the top face";
        ASSERT_GT(r.force_W.normalized().dot(kUp), std::cos(M_PI / 180)) << "tip " << z / mm << " mm from the top face";
      }
      EXPECT_GT(in_contact, 100);
    }
  }
}

}  // namespace
}  // namespace hapnav::haptics
