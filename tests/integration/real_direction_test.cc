// Force models on a real label volume (issue 12's real-data suite): the tumour of
// ../shared/data/real/brain1/brain1_label.nrrd (256 × 256 × 25 voxels of 0.78 × 0.78 × 6.5 mm, LPS,
// a negative y direction), as `hapnav run` builds its field (3 mm padding, the default smoothing),
// approached from 14 directions (the six axes of the world and the eight diagonals) through the
// tumour's centroid, tool axis along the approach, from 6 mm outside to 0.5 mm past the first
// crossing of its surface, in 5 µm steps (the curve command's 5 mm/s).
//
// Asserted, for max_normal: no fault; the tumour is felt, its peak at least k·δ (the aura's full
// force at contact); and the force never pulls the tool in along its approach (F·u > 0 wherever it
// is felt, u the approach's outward direction).
// Asserted, for continuous_aura (one reading of the field's φ and normal near the tool surface's
// closest point, so its steadiness is the field's own): the same, and the direction bound
// (jitter ≤ 20 °/mm) with a magnitude jump bound derived below.
// Printed, not asserted: max_normal's jitter and jump, which on these 6.5 mm slices exceed those
// bounds — its stalk marches and entry sides (the thin-structure rule) switch where a ray meets the
// slices' steps; docs/force-models.md gives the figures.
// Skips with a message when ../shared/data/real is absent (a user's clone).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <vector>

#include "haptics/connected_objects.h"
#include "haptics/force_model.h"
#include "haptics/stability_metrics.h"
#include "haptics/voxel_distance_field.h"
#include "sim/io/volume_loader.h"

namespace hapnav {
namespace {

namespace fs = std::filesystem;
using haptics::Vec3;

constexpr double kStiffness_N_per_m = 350.0;  // the paper's y = 0.35 x [N, mm]

std::vector<Vec3> ApproachDirections() {
  std::vector<Vec3> out;
  for (int a = 0; a < 3; ++a)
    for (double sign : {-1.0, 1.0}) out.push_back(sign * Vec3::Unit(a));
  for (int c = 0; c < 8; ++c) out.push_back(Vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1).normalized());
  return out;
}

TEST(RealVolumeForce, Brain1sTumourIsFeltAndPushesOutFromEveryDirectionWithTheFieldsDirectionSteady) {
  const fs::path path = fs::path(HAPNAV_REAL_DATA_DIR) / "brain1" / "brain1_label.nrrd";
  if (!fs::exists(path)) GTEST_SKIP() << "real data not present: " << path << " (see ../shared/data/real/SOURCES.md)";
  const sim::LoadedVolume loaded = sim::LoadLabelVolume(path);
  const haptics::ObjectMap objects = haptics::FindObjects(loaded.volume);
  ASSERT_GE(objects.objects.size(), 1u);
  // The largest object: the tumour.
  int tumour = 1;
  for (std::size_t id = 1; id <= objects.objects.size(); ++id) {
    if (objects.object(static_cast<int>(id)).voxel_count > objects.object(tumour).voxel_count)
      tumour = static_cast<int>(id);
  }
  haptics::VoxelFieldConfig options;
  options.padding_m = 3e-3;
  options.smoothing_passes = haptics::kDefaultFieldSmoothingPasses;
  const haptics::VoxelDistanceField field =
      haptics::VoxelDistanceField::FromObject(loaded.volume, objects, tumour, options);

  Vec3 centroid = Vec3::Zero();
  double voxels = 0.0;
  const std::vector<int>& ids = objects.layer_objects(0);
  const haptics::Index3 d = loaded.volume.dims();
  std::size_t v = 0;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i, ++v) {
        if (ids[v] != tumour) continue;
        centroid += loaded.volume.IndexToWorld(Vec3(i, j, k));
        voxels += 1.0;
      }
  centroid /= voxels;
  ASSERT_LT(field.Phi(centroid), 0.0) << "the centroid should lie in the tumour";

  const haptics::HapticsConfig config;  // cube26 on a 2 mm aura, k = 350 N/m
  const double k_N_per_mm = kStiffness_N_per_m * 1e-3;
  for (const Vec3& u : ApproachDirections()) {
    SCOPED_TRACE(testing::Message() << "approach along " << (-u).transpose());
    // The first crossing of the surface going out from the centroid, to 0.01 mm.
    double t = 0.0;
    while (field.Phi(centroid + t * u) < 0.0) t += 1e-5;
    const Vec3 surface = centroid + t * u;
    const haptics::Mat3 R_WT = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), u).toRotationMatrix();
    for (const haptics::ForceModelKind kind :
         {haptics::ForceModelKind::kMaxNormal, haptics::ForceModelKind::kContinuousAura}) {
      SCOPED_TRACE(haptics::ToString(kind));
      haptics::ForceModel model = haptics::MakeForceModel(kind, config);
      std::vector<haptics::RunSample> samples;
      const Vec3 from = surface + 6e-3 * u, to = surface - 0.5e-3 * u;
      const int steps = static_cast<int>(std::ceil((to - from).norm() / 5e-6));
      for (int s = 0; s <= steps; ++s) {
        const Vec3 tip = from + (to - from) * (double(s) / steps);
        haptics::Pose X_WT = haptics::Pose::Identity();
        X_WT.linear() = R_WT;
        X_WT.translation() = tip;
        const haptics::ForceResult r = model.Evaluate(X_WT, field);
        ASSERT_FALSE(r.fault);
        samples.push_back(haptics::RunSample{double(s) * 1e-3, tip, r.force_W, 0.0, R_WT});
      }
      const haptics::RunMetrics m = haptics::ComputeRunMetrics(samples);
      std::cout << haptics::ToString(kind) << ", approach along " << (-u).transpose() << ": jitter "
                << m.jitter_deg_per_mm << " deg/mm, jump " << m.jump_N_per_mm << " N/mm, peak " << m.peak_N << " N\n";
      EXPECT_GE(m.peak_N, kStiffness_N_per_m * config.layout.aura_m * (1.0 - 1e-9));
      for (const haptics::RunSample& r : samples) {
        if (r.force_W.norm() > 1e-3) {
          ASSERT_GT(r.force_W.dot(u), 0.0) << "at tip " << r.p_WTo.transpose();
        }
      }
      if (kind != haptics::ForceModelKind::kContinuousAura) continue;
      // The direction bound, where the force is above the metric's onset threshold.
      EXPECT_LE(m.jitter_deg_per_mm, 20.0);
      // The jump: the magnitude is g(m + δ − min φ over the tool surface's points), the least of
      // L-Lipschitz functions of the tip's position (L the field's bound; the tool only
      // translates), so it changes by at most k·L per mm; the direction turns by at most the
      // jitter, so |ΔF| ≤ k·L·Δx + |F|·Δθ ≤ (k·L + peak·jitter[rad/mm])·Δx.
      const double jump_bound =
          k_N_per_mm * field.lipschitz_bound() + m.peak_N * m.jitter_deg_per_mm * std::numbers::pi / 180.0;
      EXPECT_LE(m.jump_N_per_mm, jump_bound * (1.0 + 1e-9));
    }
  }
}

}  // namespace
}  // namespace hapnav
