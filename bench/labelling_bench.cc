// Region labelling of a rendered-like surgical view (docs/design.md §9: ≤ 3 ms for 640×480 on one core;
// the paper's Fast Labeling Algorithm: 30 ms) and the click-seeded grower. The view is ray-cast
// here, analytically, so the benchmark needs no GPU context: a tissue plane, a tumour and four
// tubes (nerves, a vessel), smooth Lambert + ambient shading (as the renderer's interpolated
// normals), smooth texture and additive noise. The labeller converts the view to CIELAB first
// (perception/srgb_lab.h, fused with the 3×3 median; counted in the figure); the grower does too,
// per click. OpenCV runs on one thread (cv::setNumThreads(1)), as the target says.
// Args: image width (height = 3/4 of it). Prints the per-call time; items/s counts pixels.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "perception/pinhole_camera.h"
#include "perception/region_grower.h"
#include "perception/region_labeler.h"

namespace hapnav::perception {
namespace {

struct Tube {
  Vec3 a, b;
  double radius;
  Vec3 albedo;
};

struct Scene {
  Vec3 plane_point, plane_normal, plane_albedo;
  Vec3 sphere_centre;
  double sphere_radius;
  Vec3 sphere_albedo;
  std::vector<Tube> tubes;
};

constexpr double kMm = 1e-3;

Scene SurgicalScene() {
  auto c = [](double r, double g, double b) -> Vec3 { return Vec3(r, g, b) / 255.0; };
  return Scene{Vec3(0, 0, 72) * kMm,
               Vec3(0, -0.25, -1).normalized(),
               c(222, 184, 160),
               Vec3(9, 4, 64) * kMm,
               7 * kMm,
               c(150, 110, 170),
               {{Vec3(-28, -6, 62) * kMm, Vec3(7, -1, 54.5) * kMm, 0.75 * kMm, c(255, 220, 40)},
                {Vec3(-28, 9, 63) * kMm, Vec3(4, 5, 55.5) * kMm, 1.25 * kMm, c(250, 170, 30)},
                {Vec3(-27, -18, 66) * kMm, Vec3(-10, -13, 64) * kMm, 1.5 * kMm, c(240, 240, 120)},
                {Vec3(13, -20, 63) * kMm, Vec3(26, -6, 64) * kMm, 0.6 * kMm, c(200, 40, 40)}}};
}

double SphereHit(const Vec3& d, const Vec3& c, double r) {
  const double b = d.dot(c), a = d.squaredNorm(), disc = b * b - a * (c.squaredNorm() - r * r);
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = (b - std::sqrt(disc)) / a;
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

// Colour (RGB8) and depth (m) of the scene for a camera at the origin looking along +z.
void Render(const Scene& s, const CameraIntrinsics& k, cv::Mat* colour, cv::Mat* depth) {
  *colour = cv::Mat(k.height, k.width, CV_8UC3);
  *depth = cv::Mat(k.height, k.width, CV_32FC1);
  const Vec3 light = Vec3(-0.2, -0.3, -1.0).normalized();
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double t = s.plane_normal.dot(s.plane_point) / s.plane_normal.dot(d);
      Vec3 n = s.plane_normal;
      Vec3 albedo = s.plane_albedo;
      const double ts = SphereHit(d, s.sphere_centre, s.sphere_radius);
      if (ts < t) {
        t = ts;
        n = (t * d - s.sphere_centre) / s.sphere_radius;
        albedo = s.sphere_albedo;
      }
      for (const Tube& tube : s.tubes) {
        const Vec3 w = (tube.b - tube.a).normalized();
        const double len = (tube.b - tube.a).norm();
        const Vec3 dp = d - d.dot(w) * w, op = -tube.a + tube.a.dot(w) * w;
        const double A = dp.squaredNorm(), B = 2 * op.dot(dp), C = op.squaredNorm() - tube.radius * tube.radius;
        const double disc = B * B - 4 * A * C;
        if (disc < 0) continue;
        const double tb = (-B - std::sqrt(disc)) / (2 * A);
        const double along = (tb * d - tube.a).dot(w);
        if (tb < t && along >= 0 && along <= len) {
          t = tb;
          n = (t * d - (tube.a + along * w)) / tube.radius;  // smooth, as the renderer shades
          albedo = tube.albedo;
        }
        for (const Vec3& end : {tube.a, tube.b}) {
          const double te = SphereHit(d, end, tube.radius);
          if (te < t) {
            t = te;
            n = (t * d - end) / tube.radius;
            albedo = tube.albedo;
          }
        }
      }
      if (n.dot(d) > 0) n = -n;
      const double shade = 0.25 + 0.75 * std::max(0.0, n.dot(light));
      const Vec3 p = t * d;
      cv::Vec3b& c = colour->at<cv::Vec3b>(v, u);
      for (int ch = 0; ch < 3; ++ch) {
        const double tex = 1.0 + 0.05 * std::sin(2 * M_PI * (p.x() + 0.3 * ch * p.y()) / 3e-3 + ch);
        const double value = std::clamp(shade * albedo(ch) * tex, 0.0, 1.0) * 255.0 + 1.0 * noise(rng);
        c[ch] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0l, 255l));
      }
      depth->at<float>(v, u) = static_cast<float>(t);
    }
  }
}

struct View {
  cv::Mat colour, depth;
  CameraIntrinsics k;
};

const View& ViewOfWidth(int width) {
  static View views[2];
  View& view = views[width > 640 ? 1 : 0];
  if (view.colour.empty()) {
    // The same field of view at every size: f scales with the width.
    view.k = IntrinsicsFromFieldOfView(width, width * 3 / 4, 2 * std::atan(240.0 / 600.0));
    Render(SurgicalScene(), view.k, &view.colour, &view.depth);
  }
  return view;
}

void BM_LabelView(benchmark::State& state) {
  cv::setNumThreads(1);
  const View& view = ViewOfWidth(static_cast<int>(state.range(0)));
  RegionLabeler labeler;
  RegionMap map;
  for (auto _ : state) {
    labeler.Label(view.colour, view.depth, &map);
    benchmark::DoNotOptimize(map.labels.data);
  }
  state.SetItemsProcessed(state.iterations() * view.colour.total());
  state.counters["regions"] = map.region_count();
  state.SetLabel(std::to_string(view.colour.cols) + "x" + std::to_string(view.colour.rows));
}

// Grows the tissue plane (most of the image) and the 2.5 mm-wide nerve from a click on each.
void BM_GrowRegion(benchmark::State& state) {
  cv::setNumThreads(1);
  const View& view = ViewOfWidth(static_cast<int>(state.range(0)));
  const bool plane = state.range(1) != 0;
  // Click points: the plane in the lower right corner; the vestibular nerve's middle, projected.
  const Vec3 nerve_mid = 0.5 * (Vec3(-28, 9, 63) + Vec3(4, 5, 55.5)) * kMm;
  const cv::Point click =
      plane ? cv::Point(view.k.width * 9 / 10, view.k.height * 9 / 10)
            : cv::Point(static_cast<int>(std::lround(view.k.fx * nerve_mid.x() / nerve_mid.z() + view.k.cx)),
                        static_cast<int>(std::lround(view.k.fy * nerve_mid.y() / nerve_mid.z() + view.k.cy)));
  RegionGrower grower;
  int pixels = 0;
  for (auto _ : state) {
    const GrownRegion region = grower.Grow(view.colour, view.depth, click.x, click.y);
    pixels = region.stats.pixel_count;
    benchmark::DoNotOptimize(region.mask.data);
  }
  state.SetItemsProcessed(state.iterations() * pixels);
  state.counters["pixels"] = pixels;
  state.SetLabel(std::to_string(view.colour.cols) + "x" + std::to_string(view.colour.rows) +
                 (plane ? " tissue plane" : " nerve"));
}

BENCHMARK(BM_LabelView)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GrowRegion)
    ->Args({640, 0})
    ->Args({640, 1})
    ->Args({1280, 0})
    ->Args({1280, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hapnav::perception
