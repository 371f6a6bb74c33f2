#include "sim/scenario/cpa_anatomy.h"

#include <algorithm>
#include <stdexcept>

#include "haptics/tube_mesh.h"
#include "haptics/voxelize.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;
constexpr double mm = 1e-3;

std::vector<Vec3> Millimetres(std::initializer_list<Vec3> points) {
  std::vector<Vec3> out;
  for (const Vec3& p : points) out.push_back(p * mm);
  return out;
}

haptics::TriangleMesh Ellipsoid(const Vec3& centre_mm, const Vec3& radii_mm) {
  haptics::TriangleMesh m = haptics::MakeUvSphereMesh(1.0, 48, 24);
  for (Vec3& v : m.vertices) v = (centre_mm + v.cwiseProduct(radii_mm)) * mm;
  return m;
}

haptics::TriangleMesh Tube(std::initializer_list<Vec3> control_mm, double radius_mm) {
  return haptics::MakeTubeMesh(haptics::SmoothCurve(Millimetres(control_mm), 6), radius_mm * mm, 20, 4);
}

AnatomyPart Part(haptics::Label id, const char* name, std::array<std::uint8_t, 3> rgb, haptics::TriangleMesh mesh) {
  return AnatomyPart{haptics::LabelInfo{id, name, rgb}, std::move(mesh)};
}

}  // namespace

std::vector<AnatomyPart> MakeCpaAnatomy() {
  std::vector<AnatomyPart> parts;
  parts.push_back(Part(1, "brainstem", {222, 184, 160}, Ellipsoid({0, 0, 0}, {10, 9, 18})));
  // Nerves leave the brainstem's lateral surface and run laterally to the skull base. The
  // trigeminal nerve runs above and behind VII/VIII, far enough (≥ 5 mm) that a vertical tool
  // over VII clears it.
  parts.push_back(Part(2, "facial_nerve", {255, 220, 40},
                       Tube({{8.5, 1.5, 2.0}, {16, 2.5, 3.0}, {23, 3.5, 3.5}, {30, 4.0, 4.0}}, 0.75)));
  parts.push_back(Part(3, "vestibulocochlear_nerve", {250, 170, 30},
                       Tube({{8.5, -1.5, 1.0}, {16, -1.0, 1.5}, {23, -0.5, 2.0}, {30, 0.0, 2.5}}, 1.25)));
  parts.push_back(Part(4, "trigeminal_nerve", {240, 240, 120},
                       Tube({{7.5, 4.0, 10.0}, {16, 7.0, 13.0}, {24, 9.5, 15.0}, {30, 10.0, 16.0}}, 1.5)));
  parts.push_back(Part(5, "vessel", {200, 40, 40},
                       Tube({{8.5, 2.0, -5.0}, {15, 1.0, -3.5}, {21, 1.5, -2.0}, {26, 3.0, -4.0}}, 0.6)));
  // The tumour fills the angle below VIII, its upper surface pressed against the nerve.
  parts.push_back(Part(6, "tumour", {150, 110, 170}, Ellipsoid({24, -4.2, 1.0}, {5.0, 2.4, 4.0})));
  return parts;
}

haptics::LabelTable AnatomyLabelTable(const std::vector<AnatomyPart>& parts) {
  haptics::LabelTable table;
  for (const AnatomyPart& p : parts) table.Add(p.label);
  return table;
}

haptics::LabelVolume VoxelizeAnatomy(const std::vector<AnatomyPart>& parts, double voxel_size_m, double padding_m) {
  if (parts.empty()) throw std::invalid_argument("VoxelizeAnatomy: no parts");
  haptics::Box3 box = haptics::MeshBounds(parts.front().mesh);
  for (const AnatomyPart& p : parts) {
    const haptics::Box3 b = haptics::MeshBounds(p.mesh);
    box.lo = box.lo.cwiseMin(b.lo);
    box.hi = box.hi.cwiseMax(b.hi);
  }
  // The first part sets up the grid over all bounds; every part then writes into it in order.
  haptics::VoxelizeConfig options;
  options.voxel_size_m = voxel_size_m;
  options.padding_m = padding_m;
  haptics::TriangleMesh bounds = haptics::MakeBoxMesh(0.5 * (box.hi - box.lo));
  for (Vec3& v : bounds.vertices) v += 0.5 * (box.hi + box.lo);
  options.label = 1;
  haptics::LabelVolume volume = haptics::VoxelizeMesh(bounds, options).volume;
  std::fill(volume.mutable_labels().begin(), volume.mutable_labels().end(), 0);
  // Bulky parts (brainstem, tumour) first, then the thin ones, which win where they overlap.
  std::vector<const AnatomyPart*> order;
  for (const AnatomyPart& p : parts) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(), [](const AnatomyPart* a, const AnatomyPart* b) {
    return haptics::SignedVolume(a->mesh) > haptics::SignedVolume(b->mesh);
  });
  for (const AnatomyPart* part : order) {
    const AnatomyPart& p = *part;
    const haptics::MeshTopology topology = haptics::VoxelizeMeshInto(p.mesh, p.label.id, &volume);
    if (!topology.watertight()) {
      throw std::invalid_argument("VoxelizeAnatomy: the mesh of " + p.label.name + " is not watertight");
    }
  }
  return volume;
}

}  // namespace hapnav::sim
