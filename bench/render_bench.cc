// Offscreen rendering cost (docs/design.md §8): one 640×480 frame of a surgical-scale scene — six meshes
// of a few thousand triangles each (three nerve/vessel tubes, two tissue blobs, a tool shaft) —
// drawn through EGL and read back as colour, metric depth and object ids. The tool moves every
// frame (SetObjectPose), as it does in a run. Prints the median over repetitions; the label names
// the triangle count and GL_RENDERER (llvmpipe on the CI machine: software, so this is a CPU cost).

#include <benchmark/benchmark.h>

#include <string>
#include <utility>
#include <vector>

#include "haptics/triangle_mesh.h"
#include "haptics/tube_mesh.h"
#include "perception/offscreen_renderer.h"

namespace hapnav::perception {
namespace {

constexpr double kMm = 1e-3;

std::vector<RenderObject> SurgicalScene() {
  std::vector<RenderObject> scene;
  const auto add = [&](haptics::TriangleMesh mesh, const Vec3& p_W, Eigen::Vector3f albedo) {
    RenderObject o;
    o.mesh = std::move(mesh);
    o.X_WO.translation() = p_W;
    o.albedo = albedo;
    o.object_id = static_cast<std::uint16_t>(scene.size() + 1);
    o.texture_noise = 0.15f;
    scene.push_back(std::move(o));
  };
  const auto tube = [](std::vector<Vec3> control_mm, double radius_mm) {
    for (Vec3& p : control_mm) p *= kMm;
    return haptics::MakeTubeMesh(haptics::SmoothCurve(control_mm, 12), radius_mm * kMm, 32, 6);
  };
  // Nerves and a vessel crossing the field of view, 60–90 mm from the camera.
  add(tube({{-40, -10, 70}, {-15, -5, 72}, {10, 0, 75}, {35, 8, 80}, {50, 12, 84}}, 1.5), Vec3::Zero(),
      {0.9f, 0.85f, 0.6f});
  add(tube({{-45, 15, 78}, {-20, 10, 75}, {5, 14, 73}, {30, 20, 76}, {48, 22, 80}}, 1.0), Vec3::Zero(),
      {0.95f, 0.9f, 0.7f});
  add(tube({{-30, -30, 85}, {-10, -20, 82}, {10, -22, 80}, {30, -15, 84}, {45, -5, 88}}, 2.5), Vec3::Zero(),
      {0.6f, 0.1f, 0.1f});
  // Tissue blobs behind them.
  add(haptics::MakeUvSphereMesh(25 * kMm, 64, 32), Vec3(-20 * kMm, 5 * kMm, 105 * kMm), {0.8f, 0.55f, 0.5f});
  add(haptics::MakeUvSphereMesh(20 * kMm, 64, 32), Vec3(25 * kMm, -5 * kMm, 100 * kMm), {0.75f, 0.5f, 0.45f});
  // The tool shaft, entering from the lower right.
  add(haptics::MakeCylinderMesh(2 * kMm, 80 * kMm, 512), Vec3::Zero(), {0.7f, 0.7f, 0.75f});
  return scene;
}

Pose ToolPose(double t) {
  Pose X_WT = Pose::Identity();
  X_WT.linear() = Eigen::AngleAxisd(-2.4, Vec3(1.0, -1.0, 0.0).normalized()).toRotationMatrix();
  X_WT.translation() = Vec3(5 * kMm + 2 * kMm * t, 5 * kMm, 70 * kMm);
  return X_WT;
}

// Arg 0: render into the same RenderedView every frame (RenderInto, the per-frame path);
// arg 1: fresh matrices every frame (Render), which adds their page faults.
void BM_RenderFrame(benchmark::State& state) {
  const bool fresh = state.range(0) != 0;
  PinholeCamera camera;
  camera.intrinsics = IntrinsicsFromFieldOfView(640, 480, 0.9);
  camera.near_m = 0.01;
  camera.far_m = 0.5;
  OffscreenRenderer renderer(640, 480);
  std::vector<RenderObject> scene = SurgicalScene();
  std::size_t triangles = 0;
  for (const RenderObject& o : scene) triangles += o.mesh.triangles.size();
  const std::uint16_t tool_id = scene.back().object_id;
  renderer.SetObjects(std::move(scene));
  const LightConfig light;
  std::size_t frame = 0;
  RenderedView view;
  for (auto _ : state) {
    renderer.SetObjectPose(tool_id, ToolPose(static_cast<double>(frame++ % 16) / 16.0));
    if (fresh) {
      view = renderer.Render(camera, light);
    } else {
      renderer.RenderInto(camera, light, view);
    }
    benchmark::DoNotOptimize(view.colour.data);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::string(fresh ? "fresh images" : "reused images") + ", 640x480, 6 meshes, " +
                 std::to_string(triangles) + " triangles, " + renderer.gl_renderer());
}

// llvmpipe rasterises on worker threads, so wall-clock time is the cost (CPU time of the calling
// thread would miss most of it); the median of the repetitions is the figure.
BENCHMARK(BM_RenderFrame)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Repetitions(7)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace hapnav::perception
