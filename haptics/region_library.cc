#include "haptics/region_library.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptics/analytic_fields.h"
#include "haptics/connected_objects.h"
#include "haptics/label_volume.h"
#include "haptics/voxel_distance_field.h"

namespace hapnav::haptics {
namespace {

constexpr double mm = 1e-3;

struct ShapeSpec {
  std::shared_ptr<const DistanceField> exact;
  Box3 voxel_box;  // where the voxelised version holds labels
  // Extra cut for slabs: voxels with exact φ below this are not labelled (finite thickness).
  double min_phi_m = -1e9;
};

std::shared_ptr<const DistanceField> Nerve(double y_m) {
  return std::make_shared<CapsuleField>(Vec3(-10 * mm, y_m, -kNerveRadius_m), Vec3(10 * mm, y_m, -kNerveRadius_m),
                                        kNerveRadius_m);
}

ShapeSpec Spec(RegionShape shape) {
  ShapeSpec s;
  switch (shape) {
    case RegionShape::kPlane:
      s.exact = std::make_shared<PlaneField>(Vec3::Zero(), Vec3::UnitZ());
      s.voxel_box = {Vec3(-8 * mm, -8 * mm, -4 * mm), Vec3(8 * mm, 8 * mm, 0.5 * mm)};
      break;
    case RegionShape::kSphere:
      s.exact = std::make_shared<SphereField>(Vec3(0, 0, -kSphereRadius_m), kSphereRadius_m);
      s.voxel_box = {Vec3(-3.5 * mm, -3.5 * mm, -6.5 * mm), Vec3(3.5 * mm, 3.5 * mm, 0.5 * mm)};
      break;
    case RegionShape::kCylinder:
      s.exact = Nerve(0.0);
      s.voxel_box = {Vec3(-11 * mm, -1.5 * mm, -2.5 * mm), Vec3(11 * mm, 1.5 * mm, 0.5 * mm)};
      break;
    case RegionShape::kCorner: {
      std::vector<std::shared_ptr<const DistanceField>> walls = {
          std::make_shared<PlaneField>(Vec3::Zero(), Vec3::UnitZ()),
          std::make_shared<PlaneField>(Vec3::Zero(), Vec3::UnitX())};
      s.exact = std::make_shared<UnionField>(walls);
      s.voxel_box = {Vec3(-4 * mm, -8 * mm, -4 * mm), Vec3(10 * mm, 8 * mm, 10 * mm)};
      break;
    }
    case RegionShape::kGap: {
      std::vector<std::shared_ptr<const DistanceField>> nerves = {Nerve(-kGapNerveOffset_m), Nerve(kGapNerveOffset_m)};
      s.exact = std::make_shared<UnionField>(nerves);
      s.voxel_box = {Vec3(-11 * mm, -4 * mm, -2.5 * mm), Vec3(11 * mm, 4 * mm, 0.5 * mm)};
      break;
    }
    case RegionShape::kOblique:
      s.exact = std::make_shared<PlaneField>(Vec3::Zero(), ObliqueWallNormal());
      s.voxel_box = {Vec3(-12 * mm, -12 * mm, -8 * mm), Vec3(12 * mm, 12 * mm, 6 * mm)};
      s.min_phi_m = -4 * mm;
      break;
  }
  return s;
}

}  // namespace

std::string_view ToString(RegionShape shape) {
  switch (shape) {
    case RegionShape::kPlane:
      return "plane";
    case RegionShape::kSphere:
      return "sphere";
    case RegionShape::kCylinder:
      return "cylinder";
    case RegionShape::kCorner:
      return "corner";
    case RegionShape::kGap:
      return "gap";
    case RegionShape::kOblique:
      return "oblique";
  }
  return "?";
}

std::optional<RegionShape> ParseRegionShape(std::string_view name) {
  for (RegionShape s : {RegionShape::kPlane, RegionShape::kSphere, RegionShape::kCylinder, RegionShape::kCorner,
                        RegionShape::kGap, RegionShape::kOblique}) {
    if (ToString(s) == name) return s;
  }
  return std::nullopt;
}

Vec3 ObliqueWallNormal() { return Vec3(0.3, 0.2, 1.0).normalized(); }

Region MakeRegion(const RegionConfig& options) {
  if (!std::isfinite(options.padding_m) || options.padding_m < 0.0) {
    std::ostringstream msg;
    msg << "MakeRegion: padding must be finite and >= 0, got " << options.padding_m;
    throw std::invalid_argument(msg.str());
  }
  const ShapeSpec spec = Spec(options.shape);
  Region region;
  region.shape = options.shape;
  region.voxelised = options.voxelised;
  region.exact = spec.exact;
  region.field = std::make_shared<UntouchableField>();
  if (!options.voxelised) {
    region.field->Mark(region.field->AddObject(spec.exact, std::string(ToString(options.shape))));
    region.object_count = 1;
    return region;
  }

  const double h = options.voxel_size_m;
  if (!std::isfinite(h) || h <= 0.0) {
    std::ostringstream msg;
    msg << "MakeRegion: voxel size must be finite and > 0, got " << h;
    throw std::invalid_argument(msg.str());
  }
  // Voxel centres at lo + (i + ½)h, so that grid-aligned faces at lo/hi fall half-way between centres.
  const Vec3 extent = spec.voxel_box.hi - spec.voxel_box.lo;
  const Index3 dims((extent / h).array().ceil().cast<int>().max(1));
  LabelVolume volume(dims, spec.voxel_box.lo + Vec3::Constant(0.5 * h), Vec3::Constant(h));
  for (int k = 0; k < dims.z(); ++k) {
    for (int j = 0; j < dims.y(); ++j) {
      for (int i = 0; i < dims.x(); ++i) {
        const Index3 ijk(i, j, k);
        const double phi = spec.exact->Evaluate(volume.IndexToWorld(ijk.cast<double>())).phi_m;
        if (phi < 0.0 && phi >= spec.min_phi_m) {
          volume.set(ijk, 1);
          ++region.labelled_voxels;
        }
      }
    }
  }
  const ObjectMap objects = FindObjects(volume, Connectivity::k6);
  VoxelFieldConfig field_options;
  field_options.padding_m = options.padding_m;
  field_options.smoothing_passes = options.smoothing_passes;
  for (const VolumeObject& object : objects.objects) {
    auto field =
        std::make_shared<VoxelDistanceField>(VoxelDistanceField::FromObject(volume, objects, object.id, field_options));
    region.field->Mark(
        region.field->AddObject(field, std::string(ToString(options.shape)) + "#" + std::to_string(object.id)));
  }
  region.object_count = static_cast<int>(objects.objects.size());
  return region;
}

}  // namespace hapnav::haptics
