// hapnav's exact EDT (haptics/distance_transform.h) agrees with ITK's reference distance map,
// SignedMaurerDistanceMapImageFilter (docs/design.md §9: "same result within 1e-4 voxel").
//
// What ITK computes (UseImageSpacing on, SquaredDistance off, InsideIsPositive off): it finds the
// object's contour (object voxels with one of their 26 neighbours in the background) and stores the
// distance between voxel centres to the nearest contour voxel, negative inside the object.
//  - outside voxel: the nearest object voxel is always a contour voxel (one step from it toward
//    the query along a differing axis lands in the background), so value = +sqrt(EDT(object)).
//  - inside voxel: value = −(distance to the nearest contour voxel), 0 on the contour itself.
//    By the same argument, ITK run on the complement mask gives +sqrt(EDT(background)) there.

// ITK 5.2 bundles an Eigen 3.3 under the system Eigen's include guards: use the system one.
#define ITK_USE_SYSTEM_EIGEN
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "haptics/distance_transform.h"
#include "itkImage.h"
#include "itkMultiThreaderBase.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

namespace hapnav::sim {
namespace {

using haptics::Index3;
using haptics::Vec3;
using Mask = itk::Image<std::uint8_t, 3>;
using Dist = itk::Image<float, 3>;

// ITK's signed Maurer distance (mm) of `mask` (non-zero = object), one thread.
std::vector<float> ItkMaurer(const std::vector<std::uint8_t>& mask, const Index3& dims, const Vec3& spacing_mm) {
  auto image = Mask::New();
  Mask::RegionType region;
  region.SetSize({{static_cast<itk::SizeValueType>(dims.x()), static_cast<itk::SizeValueType>(dims.y()),
                   static_cast<itk::SizeValueType>(dims.z())}});
  image->SetRegions(region);
  image->Allocate();
  std::copy(mask.begin(), mask.end(), image->GetBufferPointer());  // both x-fastest
  Mask::SpacingType spacing;
  for (int a = 0; a < 3; ++a) spacing[a] = spacing_mm[a];
  image->SetSpacing(spacing);

  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
  auto filter = itk::SignedMaurerDistanceMapImageFilter<Mask, Dist>::New();
  filter->SetInput(image);
  filter->SetUseImageSpacing(true);
  filter->SetSquaredDistance(false);
  filter->SetInsideIsPositive(false);
  filter->SetBackgroundValue(0);
  filter->SetNumberOfWorkUnits(1);
  filter->Update();
  const float* out = filter->GetOutput()->GetBufferPointer();
  return std::vector<float>(out, out + mask.size());
}

TEST(ItkDistanceAgreementTest, MaurerEqualsExactEdtOnRandomAnisotropicMask) {
  const Index3 dims(23, 19, 17);
  const Vec3 spacing_mm(0.6, 0.9, 1.3);
  const Vec3 spacing_m = spacing_mm * 1e-3;
  std::mt19937 rng(7);
  std::bernoulli_distribution in(0.08);  // sparse blobs: distances of several voxels
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(dims.prod())), outside(inside.size());
  for (std::size_t v = 0; v < inside.size(); ++v) {
    inside[v] = in(rng) ? 1 : 0;
    outside[v] = inside[v] ? 0 : 1;
  }

  const std::vector<float> itk_mask = ItkMaurer(inside, dims, spacing_mm);
  const std::vector<float> itk_complement = ItkMaurer(outside, dims, spacing_mm);
  const std::vector<double> d2_to_inside = haptics::SquaredDistanceToFeatures(inside, dims, spacing_m);
  const std::vector<double> d2_to_outside = haptics::SquaredDistanceToFeatures(outside, dims, spacing_m);

  // Tolerance: ITK stores float, so |error| ≤ 2^-24 · d; d ≤ the grid diagonal (~35 mm ≈ 60
  // voxels of 0.6 mm) gives ≤ 4e-6 voxel; hapnav's double EDT adds ~1e-15. 1e-4 voxel (the
  // docs/design.md §9 target) is 25× that bound.
  const double voxel_mm = spacing_mm.minCoeff();
  double worst_outside = 0, worst_inside = 0;
  int n_in = 0, n_out = 0;
  for (std::size_t v = 0; v < inside.size(); ++v) {
    if (inside[v]) {
      ++n_in;
      EXPECT_LE(itk_mask[v], 0.0f) << "voxel " << v;
      worst_inside = std::max(worst_inside, std::abs(itk_complement[v] - std::sqrt(d2_to_outside[v]) * 1e3) / voxel_mm);
    } else {
      ++n_out;
      worst_outside = std::max(worst_outside, std::abs(itk_mask[v] - std::sqrt(d2_to_inside[v]) * 1e3) / voxel_mm);
    }
  }
  ASSERT_GT(n_in, 100);
  ASSERT_GT(n_out, 100);
  EXPECT_LE(worst_outside, 1e-4) << "outside voxels: ITK vs sqrt(EDT(inside)), in voxels";
  EXPECT_LE(worst_inside, 1e-4) << "inside voxels: ITK(complement) vs sqrt(EDT(outside)), in voxels";
}

TEST(ItkDistanceAgreementTest, MaurerInsideIsMinusDistanceToContour) {
  // Documents ITK's inside convention (see the top of this file): −distance to the nearest
  // object voxel with a background voxel among its 26 neighbours (not hapnav's half-voxel
  // zero level). Same float tolerance as above.
  const Index3 dims(20, 18, 16);
  const Vec3 spacing_mm(1.0, 0.8, 1.5);
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(dims.prod())), contour(inside.size());
  const Vec3 c(9.5, 8.0, 7.2);
  auto lin = [&](int i, int j, int k) { return static_cast<std::size_t>(i + dims.x() * (j + dims.y() * k)); };
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i) {
        const Vec3 d = (Vec3(i, j, k) - c).cwiseProduct(spacing_mm);
        inside[lin(i, j, k)] = d.norm() < 6.0 ? 1 : 0;
      }
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i) {
        if (!inside[lin(i, j, k)]) continue;
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int q[3] = {i + di, j + dj, k + dk};
              if (q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[0] < dims.x() && q[1] < dims.y() && q[2] < dims.z() &&
                  !inside[lin(q[0], q[1], q[2])])
                contour[lin(i, j, k)] = 1;
            }
      }
  const std::vector<float> itk = ItkMaurer(inside, dims, spacing_mm);
  const std::vector<double> d2 = haptics::SquaredDistanceToFeatures(contour, dims, spacing_mm);
  double worst = 0;
  for (std::size_t v = 0; v < inside.size(); ++v) {
    if (inside[v]) worst = std::max(worst, std::abs(itk[v] + std::sqrt(d2[v])) / spacing_mm.minCoeff());
  }
  EXPECT_LE(worst, 1e-4);
}

}  // namespace
}  // namespace hapnav::sim
