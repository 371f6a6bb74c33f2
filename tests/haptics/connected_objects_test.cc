#include "haptics/connected_objects.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

namespace hapnav::haptics {
namespace {

LabelVolume EmptyVolume(const Index3& dims) { return LabelVolume(dims, Vec3::Zero(), Vec3::Constant(0.25e-3)); }

void FillBox(LabelVolume* volume, const Index3& lo, const Index3& hi, Label label) {
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int i = lo.x(); i <= hi.x(); ++i) volume->set(Index3(i, j, k), label);
    }
  }
}

void ExpectObject(const VolumeObject& object, int id, Label label, std::size_t count, const Index3& lo,
                  const Index3& hi) {
  EXPECT_EQ(object.id, id);
  EXPECT_EQ(object.label, label);
  EXPECT_EQ(object.voxel_count, count);
  EXPECT_EQ(object.min_index, lo);
  EXPECT_EQ(object.max_index, hi);
}

// Reference: repeated min-id relaxation until nothing changes (slow, obviously correct).
std::vector<int> ReferenceComponents(const LabelVolume& volume, Connectivity connectivity) {
  const Index3 d = volume.dims();
  std::vector<int> id(volume.voxel_count(), 0);
  for (std::size_t v = 0; v < id.size(); ++v) id[v] = volume.labels()[v] != 0 ? static_cast<int>(v) + 1 : 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int k = 0; k < d.z(); ++k) {
      for (int j = 0; j < d.y(); ++j) {
        for (int i = 0; i < d.x(); ++i) {
          const Index3 p(i, j, k);
          const std::size_t lp = volume.LinearIndex(p);
          if (id[lp] == 0) continue;
          for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
              for (int dx = -1; dx <= 1; ++dx) {
                const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
                if (n == 0 || (connectivity == Connectivity::k6 && n > 1)) continue;
                const Index3 q = p + Index3(dx, dy, dz);
                if (!volume.Contains(q)) continue;
                const std::size_t lq = volume.LinearIndex(q);
                if (volume.labels()[lq] != volume.labels()[lp] || id[lq] >= id[lp]) continue;
                id[lp] = id[lq];
                changed = true;
              }
            }
          }
        }
      }
    }
  }
  return id;
}

TEST(ConnectedObjectsTest, EmptyVolumeHasNoObjects) {
  const ObjectMap map = FindObjects(EmptyVolume(Index3(4, 5, 6)));
  EXPECT_TRUE(map.objects.empty());
  EXPECT_EQ(map.object_of_voxel, std::vector<int>(120, 0));
}

TEST(ConnectedObjectsTest, SeparateBlobsOfOneLabelAreTwoObjects) {
  LabelVolume volume = EmptyVolume(Index3(10, 8, 6));
  FillBox(&volume, Index3(5, 1, 2), Index3(8, 3, 4), 3);  // first in scan order: voxel (5, 1, 2)
  FillBox(&volume, Index3(0, 4, 3), Index3(1, 7, 5), 3);  // first voxel (0, 4, 3), later in scan order
  for (Connectivity c : {Connectivity::k6, Connectivity::k26}) {
    const ObjectMap map = FindObjects(volume, c);
    ASSERT_EQ(map.objects.size(), 2u);
    ExpectObject(map.object(1), 1, 3, 4 * 3 * 3, Index3(5, 1, 2), Index3(8, 3, 4));
    ExpectObject(map.object(2), 2, 3, 2 * 4 * 3, Index3(0, 4, 3), Index3(1, 7, 5));
    EXPECT_EQ(map.object_of_voxel[volume.LinearIndex(Index3(6, 2, 3))], 1);
    EXPECT_EQ(map.object_of_voxel[volume.LinearIndex(Index3(1, 7, 5))], 2);
    EXPECT_EQ(map.object_of_voxel[volume.LinearIndex(Index3(3, 3, 3))], 0);
  }
}

TEST(ConnectedObjectsTest, TouchingBlobsOfDifferentLabelsStaySeparate) {
  LabelVolume volume = EmptyVolume(Index3(6, 3, 3));
  FillBox(&volume, Index3(0, 0, 0), Index3(2, 2, 2), 1);
  FillBox(&volume, Index3(3, 0, 0), Index3(5, 2, 2), 2);  // shares a full face with label 1
  const ObjectMap map = FindObjects(volume, Connectivity::k26);
  ASSERT_EQ(map.objects.size(), 2u);
  ExpectObject(map.object(1), 1, 1, 27, Index3(0, 0, 0), Index3(2, 2, 2));
  ExpectObject(map.object(2), 2, 2, 27, Index3(3, 0, 0), Index3(5, 2, 2));
}

TEST(ConnectedObjectsTest, DiagonalContactJoinsOnlyWith26Connectivity) {
  // Corner contact (all three indices differ) and edge contact (two differ).
  for (const Index3& step : {Index3(1, 1, 1), Index3(1, 0, 1)}) {
    LabelVolume volume = EmptyVolume(Index3(4, 4, 4));
    volume.set(Index3(1, 1, 1), 5);
    volume.set(Index3(1, 1, 1) + step, 5);
    const ObjectMap k6 = FindObjects(volume, Connectivity::k6);
    ASSERT_EQ(k6.objects.size(), 2u);
    ExpectObject(k6.object(1), 1, 5, 1, Index3(1, 1, 1), Index3(1, 1, 1));
    ExpectObject(k6.object(2), 2, 5, 1, Index3(1, 1, 1) + step, Index3(1, 1, 1) + step);
    const ObjectMap k26 = FindObjects(volume, Connectivity::k26);
    ASSERT_EQ(k26.objects.size(), 1u);
    ExpectObject(k26.object(1), 1, 5, 2, Index3(1, 1, 1), Index3(1, 1, 1) + step);
  }
}

TEST(ConnectedObjectsTest, IdsFollowTheFirstVoxelInScanOrder) {
  // A U whose arms are met first in the scan but join further on; then a single voxel.
  LabelVolume volume = EmptyVolume(Index3(6, 3, 1));
  volume.set(Index3(4, 0, 0), 2);  // first in scan order of label 2, but after (0,0,0)
  for (const Index3& p : {Index3(0, 0, 0), Index3(2, 0, 0), Index3(0, 1, 0), Index3(1, 1, 0), Index3(2, 1, 0)}) {
    volume.set(p, 1);
  }
  const ObjectMap map = FindObjects(volume, Connectivity::k6);
  ASSERT_EQ(map.objects.size(), 2u);
  ExpectObject(map.object(1), 1, 1, 5, Index3(0, 0, 0), Index3(2, 1, 0));
  ExpectObject(map.object(2), 2, 2, 1, Index3(4, 0, 0), Index3(4, 0, 0));
}

TEST(ConnectedObjectsTest, MatchesReferenceOnRandomVolumes) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> pick(0, 5);
  LabelVolume volume = EmptyVolume(Index3(13, 11, 9));
  // ~1/2 background, the rest split over labels 1 and 2: many merges and touching pairs.
  for (Label& l : volume.mutable_labels()) {
    const int r = pick(rng);
    l = r < 3 ? 0 : (r < 5 ? 1 : 2);
  }
  for (Connectivity c : {Connectivity::k6, Connectivity::k26}) {
    const ObjectMap map = FindObjects(volume, c);
    const std::vector<int> reference = ReferenceComponents(volume, c);
    // Same partition: object ids and reference ids (min linear index + 1) correspond one to one,
    // and since both number by first voxel, ids increase with the reference id.
    std::map<int, int> to_object;
    std::vector<std::size_t> counts(map.objects.size() + 1, 0);
    std::vector<Index3> lo(map.objects.size() + 1, volume.dims()), hi(map.objects.size() + 1, Index3::Constant(-1));
    for (std::size_t v = 0; v < reference.size(); ++v) {
      ASSERT_EQ(map.object_of_voxel[v] == 0, reference[v] == 0);
      if (reference[v] == 0) continue;
      auto [it, inserted] = to_object.try_emplace(reference[v], map.object_of_voxel[v]);
      ASSERT_EQ(it->second, map.object_of_voxel[v]) << "voxel " << v;
      const auto o = static_cast<std::size_t>(map.object_of_voxel[v]);
      ++counts[o];
      const Index3 p(static_cast<int>(v % 13), static_cast<int>((v / 13) % 11), static_cast<int>(v / (13 * 11)));
      lo[o] = lo[o].cwiseMin(p);
      hi[o] = hi[o].cwiseMax(p);
      EXPECT_EQ(map.object(map.object_of_voxel[v]).label, volume.labels()[v]);
    }
    ASSERT_EQ(to_object.size(), map.objects.size());
    int expected_id = 1;
    for (const auto& [ref, id] : to_object) EXPECT_EQ(id, expected_id++);
    for (const VolumeObject& o : map.objects) {
      const auto id = static_cast<std::size_t>(o.id);
      EXPECT_EQ(o.voxel_count, counts[id]);
      EXPECT_EQ(o.min_index, lo[id]);
      EXPECT_EQ(o.max_index, hi[id]);
    }
    // Deterministic: a second run is identical.
    EXPECT_EQ(FindObjects(volume, c).object_of_voxel, map.object_of_voxel);
  }
}

// A layered segmentation: each layer's components are objects of their own (ids running on from
// layer 0), a voxel may be in one object per layer, and components never cross layers.
TEST(ConnectedObjects, LayersGiveSeparateObjectsThatMayOverlap) {
  LabelVolume volume = EmptyVolume(Index3(6, 4, 3));
  FillBox(&volume, Index3(0, 0, 0), Index3(2, 3, 2), 1);  // layer 0: one box of label 1
  LabelVolume upper = EmptyVolume(volume.dims());
  FillBox(&upper, Index3(2, 1, 1), Index3(4, 2, 1), 7);  // layer 1: overlaps it at i = 2
  FillBox(&upper, Index3(5, 3, 2), Index3(5, 3, 2), 7);  // and a separate voxel of the same label
  const ObjectMap map = FindObjects(volume, {upper.labels()});
  ASSERT_EQ(map.objects.size(), 3u);
  ASSERT_EQ(map.layer_count(), 2);
  ExpectObject(map.objects[0], 1, 1, 36, Index3(0, 0, 0), Index3(2, 3, 2));
  ExpectObject(map.objects[1], 2, 7, 6, Index3(2, 1, 1), Index3(4, 2, 1));
  ExpectObject(map.objects[2], 3, 7, 1, Index3(5, 3, 2), Index3(5, 3, 2));
  EXPECT_EQ(map.objects[0].layer, 0);
  EXPECT_EQ(map.objects[1].layer, 1);
  const std::size_t overlap = volume.LinearIndex(Index3(2, 1, 1));
  EXPECT_EQ(map.layer_objects(0)[overlap], 1);
  EXPECT_EQ(map.layer_objects(1)[overlap], 2);
  EXPECT_EQ(map.FirstObjectAt(overlap), 1);
  EXPECT_EQ(map.FirstObjectAt(volume.LinearIndex(Index3(4, 1, 1))), 2);
  EXPECT_EQ(map.FirstObjectAt(volume.LinearIndex(Index3(5, 0, 0))), 0);
  // Layer 0 alone is what FindObjects gives without layers.
  EXPECT_EQ(FindObjects(volume).object_of_voxel, map.object_of_voxel);
  // A layer of another size is refused.
  EXPECT_THROW(FindObjects(volume, {std::vector<Label>(5, 0)}), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::haptics
