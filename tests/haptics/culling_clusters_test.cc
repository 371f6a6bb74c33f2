#include "haptics/culling_clusters.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "haptics/force_model.h"
#include "haptics/region_library.h"

namespace hapnav::haptics {
namespace {

SatelliteSet Fibonacci(int count) {
  LayoutConfig options;
  options.kind = LayoutKind::kFibonacci;
  options.count = count;
  return MakeLayout(ToolShape{}, options);
}

TEST(CullingClusters, PartitionTheSatellitesIntoBallsThatHoldTheirStalks) {
  const SatelliteSet set = Fibonacci(1000);
  const CullingClusters clusters = CullingClusters::Build(set, 16);
  ASSERT_GT(clusters.size(), 1000u / 16);
  ASSERT_EQ(clusters.begin.size(), clusters.size() + 1);
  ASSERT_EQ(clusters.begin.back(), set.points.size());
  std::vector<int> seen(set.points.size(), 0);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    ASSERT_LE(clusters.begin[c + 1] - clusters.begin[c], 16u);
    ASSERT_GT(clusters.begin[c + 1], clusters.begin[c]);
    for (std::size_t k = clusters.begin[c]; k < clusters.begin[c + 1]; ++k) {
      const Satellite& s = set.points[clusters.order[k]];
      ++seen[clusters.order[k]];
      // The stalk is the segment root–p; a ball holding both ends holds it.
      EXPECT_LE((s.p_T - clusters.centres_T[c]).norm(), clusters.radii_m[c]);
      EXPECT_LE((s.root_T - clusters.centres_T[c]).norm(), clusters.radii_m[c]);
    }
  }
  for (int n : seen) EXPECT_EQ(n, 1);
  // Built from the layout alone: the same layout gives the same clusters.
  const CullingClusters again = CullingClusters::Build(set, 16);
  EXPECT_EQ(again.order, clusters.order);
  EXPECT_EQ(again.radii_m, clusters.radii_m);
  EXPECT_THROW(CullingClusters::Build(set, 0), std::invalid_argument);
}

// The clusters may only skip satellites whose reading would add nothing. A model of 386
// satellites (clustered) against models of 32-satellite chunks of the same layout (below the
// clustering threshold, culled by the axis references alone): every satellite's reading must
// agree bit for bit, since a satellite's reading depends on nothing but its own position.
TEST(CullingClusters, SkipNoSatelliteThatReads) {
  RegionConfig nerve_options;
  nerve_options.shape = RegionShape::kCylinder;
  const Region nerve = MakeRegion(nerve_options);
  HapticsConfig config;
  config.layout.kind = LayoutKind::kFibonacci;
  config.layout.count = 386;
  config.margin_m = 0.1e-3;
  ForceModel whole = MakeForceModel(ForceModelKind::kSum, config);
  ASSERT_GE(whole.satellites().points.size(), 64u);  // clustered

  const SatelliteSet& all = whole.satellites();
  std::vector<ForceModel> chunks;
  std::vector<std::size_t> chunk_start;
  for (std::size_t start = 0; start < all.points.size(); start += 32) {
    SatelliteSet part = all;
    part.points.assign(all.points.begin() + static_cast<std::ptrdiff_t>(start),
                       all.points.begin() + static_cast<std::ptrdiff_t>(std::min(start + 32, all.points.size())));
    chunks.emplace_back(ForceModelKind::kSum, part, config.mapping, config.margin_m);
    chunk_start.push_back(start);
  }

  // Clusters like the model's (16 satellites each), to check that the sweep rules some out.
  const CullingClusters clusters = CullingClusters::Build(all, 16);
  const double lipschitz = nerve.field->lipschitz_bound();
  int contacts = 0, ruled_out = 0;
  for (int step = 0; step <= 60; ++step) {
    // From 4 mm above the nerve to 2 mm into it, tilted, so that the stalk rule runs too.
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(0.4, Vec3(1, 0.3, 0).normalized()).toRotationMatrix();
    X.translation() = Vec3(0.1e-3, 0.05e-3, 4e-3 - step * 0.1e-3);
    const ForceResult r = whole.Evaluate(X, *nerve.field);
    contacts += r.contacts;
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      ruled_out +=
          nerve.field->Phi(X * clusters.centres_T[c]) - lipschitz * clusters.radii_m[c] >= config.margin_m + all.aura_m;
    }
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      chunks[c].Evaluate(X, *nerve.field);
      for (std::size_t k = 0; k < chunks[c].satellite_states().size(); ++k) {
        const SatelliteState& a = whole.satellite_states()[chunk_start[c] + k];
        const SatelliteState& b = chunks[c].satellite_states()[k];
        ASSERT_EQ(a.penetration_m, b.penetration_m) << "satellite " << chunk_start[c] + k << ", step " << step;
        ASSERT_EQ(a.force_W, b.force_W) << "satellite " << chunk_start[c] + k << ", step " << step;
        ASSERT_EQ(a.crossed, b.crossed) << "satellite " << chunk_start[c] + k << ", step " << step;
      }
    }
  }
  EXPECT_GT(contacts, 0);   // the sweep reaches the nerve
  EXPECT_GT(ruled_out, 0);  // and clusters are ruled out on the way
}

}  // namespace
}  // namespace hapnav::haptics
