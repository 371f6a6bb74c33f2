// The three hard cases of docs/design.md §4, each with its defined behaviour.

#include <gtest/gtest.h>

#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/connected_objects.h"
#include "haptics/label_volume.h"
#include "haptics/voxel_distance_field.h"
#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

// --- Opposed contacts: the tool lowered into the gap between two nerves -----------------------

// Swept across the gap at the nerves' height, the sum of satellite forces passes through zero at
// the centre. The paper's max|f_i|·Σf/|Σf| would flip at full magnitude there; hapnav's rule
// limits the magnitude to |Σf|, so the force passes continuously through the centre, points back
// to the centre on either side, and the case is flagged.
TEST(OpposedContacts, ForceFadesThroughTheCentreOfTheGapAndIsFlagged) {
  for (bool voxelised : {false, true}) {
    const Region gap = MakeTestRegion(RegionShape::kGap, voxelised);
    // Rings cover the shaft's side where it passes between the nerves (cube26 has no point there).
    HapticsConfig config = PaperConfig();
    config.layout.kind = LayoutKind::kRings;
    config.layout.rings = 10;
    config.layout.per_ring = 8;
    ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, config);
    const double step = 0.005 * mm;
    const double z_tip = -2.5 * mm;  // the shaft's side faces both nerves (axes at z = −1 mm)
    Vec3 previous = Vec3::Zero();
    bool flagged_at_centre = false;
    double worst_jump = 0.0;
    for (int i = -60; i <= 60; ++i) {
      const double y = i * step;
      const ForceResult r = model.Evaluate(TipAt(Vec3(0, y, z_tip)), *gap.field);
      EXPECT_LE(r.force_W.norm(), r.net_force_N + 1e-12);
      EXPECT_LE(r.force_W.y() * y, 1e-15) << "pushes away from the centre at y = " << y;
      if (i == 0) {
        // The two sides mirror each other up to float rounding (1e-9 N) and, on voxels, one
        // fixed-point step of each contact's φ (k·q) and of its gradient (a unit normal moves by
        // ≤ 2√3 steps), times the contacts.
        const FieldSteps q = StepsOf(gap);
        flagged_at_centre = r.opposed;
        EXPECT_LT(std::abs(r.force_W.y()),
                  1e-9 + r.contacts * (kStiffness * q.phi_m + kStiffness * 3 * mm * 2 * std::sqrt(3.0) * q.gradient));
      }
      if (i > -60) worst_jump = std::max(worst_jump, (r.force_W - previous).norm() / (step / mm));
      previous = r.force_W;
    }
    EXPECT_TRUE(flagged_at_centre);
    // Continuity bound: each contact's force changes at most k per mm of motion in depth and
    // turns at most 1/h per mm (gradients blend over one voxel), times the number of satellites;
    // the net-limited magnitude at most doubles that (|Δ min(M, |S|)·Ŝ| ≤ 2|ΔS| + |ΔM|).
    const double f_max = kStiffness * 3 * mm;
    const double n_sat = static_cast<double>(model.satellites().points.size());
    EXPECT_LE(worst_jump, 3 * n_sat * (kStiffness * mm + f_max / (kVoxel / mm))) << (voxelised ? "voxels" : "analytic");
  }
}

// --- Thin structures: a 1 mm-radius nerve, thinner than the 2 mm aura -------------------------

// Lowered through the nerve head-on (and off-centre), no model's force ever points into the
// nerve from the tool's side, and the paper's model keeps growing while the tool pushes on:
// the satellites that cross the nerve's medial axis or pass right through it are read from
// their stalks.
TEST(ThinStructures, NoForcePullsTheToolIntoTheNerve) {
  for (bool voxelised : {false, true}) {
    const Region nerve = MakeTestRegion(RegionShape::kCylinder, voxelised);
    for (double offset : {0.0, 0.4 * mm}) {
      for (ForceModelKind kind : AllForceModels()) {
        ForceModel model = MakeForceModel(kind, PaperConfig());
        double previous = 0.0;
        int crossed = 0;
        for (int i = 0; i <= 1300; ++i) {
          const Vec3 tip(0, offset, 6 * mm - i * 0.005 * mm);
          const ForceResult r = model.Evaluate(TipAt(tip), *nerve.field);
          crossed += r.crossed;
          // From the tool axis (x, offset, ·) the nerve axis lies toward −z and −offset·ŷ.
          const Vec3 toward_nerve = Vec3(0, -offset, -1 * mm - tip.z()).normalized();
          EXPECT_LE(r.force_W.dot(toward_nerve), 1e-12) << ToString(kind) << " at tip z " << tip.z();
          if (kind == ForceModelKind::kMaxNormal && offset == 0.0) {
            // Head-on, monotone up to the voxel error of one reading against the next. (Off the
            // nerve's centre line the deepest stalk's tangent plane turns as the tool sinks in, so
            // only the direction is asserted there.)
            EXPECT_GE(r.force_W.norm(), previous - (voxelised ? kStiffness * kVoxelError : 1e-12))
                << "at tip z " << tip.z();
            previous = r.force_W.norm();
          }
        }
        if (kind == ForceModelKind::kMaxNormal) {
          EXPECT_GT(crossed, 0) << "the rule was not exercised";
        }
      }
    }
  }
}

// --- Leaving a field's bounds --------------------------------------------------------------------

// A voxel sphere whose field reaches only 1 mm out, less than the 2 mm aura: on the way in,
// satellites that the culling bound cannot rule out read the field's lower bound, cross its
// border and then touch. The lower bound is ≥ the padding (> m = 0) there, so they read no force,
// and nothing jumps at the border.
TEST(LeavingTheField, NoForceJumpsWhereSatellitesCrossTheFieldBorder) {
  const double h = kVoxel;
  const double radius = 2 * mm;
  const Index3 dims(24, 24, 24);
  LabelVolume volume(dims, Vec3::Constant(-(dims.x() - 1) * h / 2), Vec3::Constant(h));
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i)
        if (volume.IndexToWorld(Vec3(i, j, k)).norm() < radius) volume.set({i, j, k}, 1);
  const ObjectMap objects = FindObjects(volume);
  VoxelFieldConfig options;
  options.padding_m = 1.0 * mm;
  const VoxelDistanceField field = VoxelDistanceField::FromObject(volume, objects, 1, options);

  ForceModel model = MakeForceModel(ForceModelKind::kMaxNormal, PaperConfig());
  const SphereField exact(Vec3::Zero(), radius);
  const double step = 0.005 * mm;
  Vec3 previous = Vec3::Zero();
  int outside_readings = 0;
  for (int i = 0; i <= 1600; ++i) {
    const Vec3 tip(0.3 * mm, 0.2 * mm, radius + 8 * mm - i * step);
    const ForceResult r = model.Evaluate(TipAt(tip), field);
    outside_readings += r.out_of_bounds;
    for (const SatelliteState& s : model.satellite_states()) {
      if (s.in_bounds) continue;
      EXPECT_EQ(s.penetration_m, 0.0);                                                    // no force from a lower bound
      EXPECT_LE(field.Evaluate(s.p_W).phi_m, exact.Evaluate(s.p_W).phi_m + kVoxelError);  // a lower bound
    }
    // Same bound as the head-on approach: k per mm, plus turning of the normal over one voxel.
    EXPECT_LE((r.force_W - previous).norm() / (step / mm), 26 * (kStiffness * mm + r.force_W.norm() / (h / mm)));
    previous = r.force_W;
  }
  EXPECT_GT(outside_readings, 0);
}

}  // namespace
}  // namespace hapnav::haptics::stability
