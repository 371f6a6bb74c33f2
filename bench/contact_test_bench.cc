// docs/design.md §9: the satellite force update against a Bullet contactTest of the same 26 satellite
// spheres against the tissue meshes, side by side (target: the force update ≥ 100× faster).
// Scene: the synthetic anatomy (models/anatomy), the paper's tool (cube26 on a 2 mm aura) standing
// head-on over the facial nerve with its aura 1.5 mm into it.

#include <benchmark/benchmark.h>
#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

#include "bench/tool_sway.h"
#include "haptics/connected_objects.h"
#include "haptics/force_model.h"
#include "haptics/untouchable_field.h"
#include "haptics/voxel_distance_field.h"
#include "sim/io/label_table_file.h"
#include "sim/io/mesh_loader.h"
#include "sim/io/volume_loader.h"

namespace hapnav {
namespace {

using haptics::Pose;
using haptics::Vec3;

const std::string kAnatomy = std::string(HAPNAV_SOURCE_DIR) + "/models/anatomy/";

// Over the facial nerve at x = 23 mm (top at z = 4.25 mm): tip 0.5 mm above it.
Pose ToolPose() {
  Pose X = Pose::Identity();
  X.translation() = Vec3(0.023, 0.0035, 0.00475);
  return X;
}

struct FieldScene {
  haptics::UntouchableField field;
  haptics::ForceModel model = haptics::MakeForceModel(haptics::ForceModelKind::kMaxNormal, haptics::HapticsConfig{});
  // `smoothing_passes` as the scenario key haptics.field_smoothing (scenarios: 1).
  explicit FieldScene(int smoothing_passes) {
    const sim::LoadedVolume v = sim::LoadLabelVolume(kAnatomy + "cpa_labels.nrrd");
    const haptics::ObjectMap objects = haptics::FindObjects(v.volume);
    haptics::VoxelFieldConfig options;
    options.padding_m = 3e-3;
    options.smoothing_passes = smoothing_passes;
    for (const auto& o : objects.objects) {
      if (o.label != 2) continue;  // the facial nerve
      field.Mark(field.AddObject(std::make_shared<haptics::VoxelDistanceField>(
                                     haptics::VoxelDistanceField::FromObject(v.volume, objects, o.id, options)),
                                 "facial_nerve"));
    }
  }
};

struct BulletScene {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  std::vector<btCollisionObject*> spheres;

  BulletScene() {
    for (const char* name :
         {"brainstem", "facial_nerve", "vestibulocochlear_nerve", "trigeminal_nerve", "vessel", "tumour"}) {
      const sim::LoadedMesh m = sim::LoadMesh(kAnatomy + name + ".obj");
      auto tri = std::make_unique<btTriangleMesh>();
      for (const auto& t : m.mesh.triangles) {
        const Vec3& a = m.mesh.vertices[t.x()];
        const Vec3& b = m.mesh.vertices[t.y()];
        const Vec3& c = m.mesh.vertices[t.z()];
        tri->addTriangle(btVector3(a.x(), a.y(), a.z()), btVector3(b.x(), b.y(), b.z()),
                         btVector3(c.x(), c.y(), c.z()));
      }
      auto shape = std::make_unique<btBvhTriangleMeshShape>(tri.get(), true);
      shape->setMargin(1e-4f);  // millimetre geometry: Bullet's 4 cm default is larger than a nerve
      auto object = std::make_unique<btCollisionObject>();
      object->setCollisionShape(shape.get());
      world.addCollisionObject(object.get());
      meshes.push_back(std::move(tri));
      shapes.push_back(std::move(shape));
      objects.push_back(std::move(object));
    }
    const haptics::SatelliteSet set = haptics::MakeLayout(haptics::ToolShape{}, haptics::LayoutConfig{});
    auto sphere = std::make_unique<btSphereShape>(0.25e-3f);
    for (const auto& s : set.points) {
      const Vec3 p = ToolPose() * s.p_T;
      auto object = std::make_unique<btCollisionObject>();
      object->setCollisionShape(sphere.get());
      object->getWorldTransform().setOrigin(btVector3(p.x(), p.y(), p.z()));
      spheres.push_back(object.get());
      objects.push_back(std::move(object));
    }
    shapes.push_back(std::move(sphere));
    world.updateAabbs();
  }
};

struct CountContacts : btCollisionWorld::ContactResultCallback {
  int count = 0;
  btScalar addSingleResult(btManifoldPoint&, const btCollisionObjectWrapper*, int, int, const btCollisionObjectWrapper*,
                           int, int) override {
    ++count;
    return 0;
  }
};

// Argument: smoothing passes of the nerve's field (0: the raw distance transform; 1: the scenarios').
void BM_SatelliteForceUpdate(benchmark::State& state) {
  static FieldScene raw(0), smoothed(1);
  FieldScene& scene = state.range(0) == 0 ? raw : smoothed;
  Pose X = ToolPose();
  haptics::ForceResult last;
  const double z0 = X.translation().z();
  long k = 0;
  for (auto _ : state) {
    X.translation().z() = z0 + bench::ToolSway(k++);
    last = scene.model.Evaluate(X, scene.field);
    benchmark::DoNotOptimize(last);
  }
  state.counters["contacts"] = last.contacts;
  state.counters["field_queries"] = last.field_queries;
  state.SetLabel(state.range(0) == 0 ? "max_normal, 26 satellites, raw voxel field of the facial nerve"
                                     : "max_normal, 26 satellites, voxel field of the facial nerve smoothed once");
}
BENCHMARK(BM_SatelliteForceUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

// The points one update of `scene`'s model reads its field at with Evaluate (culling references
// aside), recorded by a field that forwards to the nerve's (set-up only).
std::vector<Vec3> PointsReadByOneUpdate(FieldScene& scene) {
  struct RecordingField final : haptics::DistanceField {
    explicit RecordingField(const haptics::DistanceField& f) : inner(f) {}
    const haptics::DistanceField& inner;
    mutable std::vector<Vec3> points;
    haptics::FieldSample Evaluate(const Vec3& p) const noexcept override {
      points.push_back(p);
      return inner.Evaluate(p);
    }
    double Phi(const Vec3& p) const noexcept override { return inner.Phi(p); }
    double lipschitz_bound() const noexcept override { return inner.lipschitz_bound(); }
  };
  const RecordingField recording(scene.field);
  scene.model.Evaluate(ToolPose(), recording);
  return recording.points;
}

// The field readings one update of BM_SatelliteForceUpdate/1 takes (culling references aside),
// read one after the other with no reading depending on another: the time the update would take
// if nothing but its readings cost anything, and none had to wait for the one before.
void BM_FieldReadingsOfOneUpdate(benchmark::State& state) {
  static FieldScene scene(1);
  const std::vector<Vec3> points = PointsReadByOneUpdate(scene);
  double sink = 0.0;
  for (auto _ : state) {
    for (const Vec3& p : points) {
      const haptics::FieldSample r = scene.field.Evaluate(p);
      sink += r.phi_m + r.normal_W.x();
    }
    benchmark::DoNotOptimize(sink);
  }
  state.counters["readings"] = static_cast<double>(points.size());
  state.SetLabel("the readings (with normal) of one smoothed-field update, independent of each other");
}
BENCHMARK(BM_FieldReadingsOfOneUpdate)->Unit(benchmark::kNanosecond);

// The same readings as one batch (DistanceField::EvaluateMany), as the update takes each stage's.
void BM_FieldReadingsOfOneUpdateBatched(benchmark::State& state) {
  static FieldScene scene(1);
  const std::vector<Vec3> points = PointsReadByOneUpdate(scene);
  std::vector<haptics::FieldSample> out(points.size());
  double sink = 0.0;
  for (auto _ : state) {
    scene.field.EvaluateMany(points.data(), static_cast<int>(points.size()), out.data());
    sink += out.back().phi_m + out.front().normal_W.x();
    benchmark::DoNotOptimize(sink);
  }
  state.counters["readings"] = static_cast<double>(points.size());
  state.SetLabel("the readings (with normal) of one smoothed-field update, as one batch");
}
BENCHMARK(BM_FieldReadingsOfOneUpdateBatched)->Unit(benchmark::kNanosecond);

void BM_BulletContactTest26Spheres(benchmark::State& state) {
  static BulletScene scene;
  int contacts = 0;
  for (auto _ : state) {
    CountContacts cb;
    for (btCollisionObject* s : scene.spheres) scene.world.contactTest(s, cb);
    contacts = cb.count;
    benchmark::DoNotOptimize(contacts);
  }
  state.counters["contacts"] = contacts;
  state.SetLabel("btCollisionWorld::contactTest of the 26 satellite spheres against the 6 tissue meshes");
}
BENCHMARK(BM_BulletContactTest26Spheres)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace hapnav
