#include "perception/offscreen_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include <functional>

#include "perception/egl_context.h"

// No test here skips: the CI machine has Mesa, so a renderer that cannot get an EGL context is a
// failure (the constructor's std::runtime_error fails the test that made it).

namespace hapnav::perception {
namespace {

using haptics::TriangleMesh;

// A small image with the principal point on a pixel centre, so that an object on the optical axis
// is centred on pixel (80, 60).
constexpr int kWidth = 161;
constexpr int kHeight = 121;
constexpr double kFocal = 200.0;

PinholeCamera TestCamera() {
  PinholeCamera camera;
  camera.intrinsics = {kWidth, kHeight, kFocal, kFocal, 80.0, 60.0};
  camera.near_m = 0.01;
  camera.far_m = 0.5;
  return camera;
}

// One unit of float rounding in the depth buffer value d ∈ [½, 1) is 2⁻²⁴; through
// z = f·n / (f − d·(f − n)) it moves z by 2⁻²⁴ · (f − n) · z² / (f · n).
double DepthUlp_m(const PinholeCamera& camera, double z) {
  const double n = camera.near_m, f = camera.far_m;
  return std::ldexp(1.0, -24) * (f - n) * z * z / (f * n);
}

// Float vertices (2⁻²⁴ relative, ≈ 1e-8 m here), the float projective divide, the rasteriser's
// float plane-equation evaluation: a few ulp of d; 8 ulp bounds them.
double DepthTolerance_m(const PinholeCamera& camera, double z) { return 8.0 * DepthUlp_m(camera, z) + 2e-8; }

RenderObject Sphere(double radius, const Vec3& p_W, std::uint16_t id, int slices = 64, int stacks = 32) {
  RenderObject o;
  o.mesh = haptics::MakeUvSphereMesh(radius, slices, stacks);
  o.X_WO.translation() = p_W;
  o.albedo = Eigen::Vector3f(0.7f, 0.5f, 0.3f);
  o.object_id = id;
  return o;
}

// A rectangle [−hx, hx] × [−hy, hy] in the object's z = 0 plane (two triangles).
RenderObject Rectangle(double hx, double hy, const Vec3& p_W, std::uint16_t id) {
  RenderObject o;
  o.mesh.vertices = {Vec3(-hx, -hy, 0.0), Vec3(hx, -hy, 0.0), Vec3(hx, hy, 0.0), Vec3(-hx, hy, 0.0)};
  o.mesh.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)};
  o.X_WO.translation() = p_W;
  o.albedo = Eigen::Vector3f(0.6f, 0.6f, 0.6f);
  o.object_id = id;
  return o;
}

// The camera-plane rectangle at depth z covering image columns [u0, u1] and rows [v0, v1]
// (pixel-centre coordinates), for the identity camera pose of TestCamera.
RenderObject RectangleOverPixels(double u0, double u1, double v0, double v1, double z, std::uint16_t id) {
  const double x0 = (u0 - 80.0) * z / kFocal, x1 = (u1 - 80.0) * z / kFocal;
  const double y0 = (v0 - 60.0) * z / kFocal, y1 = (v1 - 60.0) * z / kFocal;
  return Rectangle(0.5 * (x1 - x0), 0.5 * (y1 - y0), Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), z), id);
}

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

double MaxAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

Eigen::Vector2d Centroid(const cv::Mat& ids, std::uint16_t id, int* count = nullptr) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int v = 0; v < ids.rows; ++v) {
    for (int u = 0; u < ids.cols; ++u) {
      if (ids.at<std::uint16_t>(v, u) == id) {
        sum += Eigen::Vector2d(u, v);
        ++n;
      }
    }
  }
  if (count) *count = n;
  return n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d::Zero();
}

TEST(OffscreenRenderer, CreatesAnEglContext) {
  OffscreenRenderer renderer(kWidth, kHeight);
  std::cout << "GL_RENDERER: " << renderer.gl_renderer() << "\n";
  EXPECT_FALSE(renderer.gl_renderer().empty());
  EXPECT_EQ(renderer.width(), kWidth);
  EXPECT_EQ(renderer.height(), kHeight);
  // A second context in the same process, destroyed first, leaves the first one working.
  {
    EglContext other;
    EXPECT_FALSE(other.version().empty());
    EXPECT_TRUE(other.platform() == "surfaceless" || other.platform() == "device");
  }
  const RenderedView view = renderer.Render(TestCamera(), LightConfig{});
  EXPECT_EQ(view.colour.type(), CV_8UC3);
  EXPECT_EQ(view.depth.type(), CV_32FC1);
  EXPECT_EQ(view.object_ids.type(), CV_16UC1);
  EXPECT_EQ(view.colour.cols, kWidth);
  EXPECT_EQ(view.colour.rows, kHeight);
  EXPECT_EQ(cv::countNonZero(view.object_ids), 0);  // empty scene
}

TEST(OffscreenRenderer, ProjectionPutsPixelCentresWherePinholeCameraDoes) {
  // Edges a quarter pixel off the centres (far beyond the rasteriser's 1/256 px snapping), so the
  // covered pixels are exactly u ∈ [11, 50], v ∈ [21, 40] — in the upper half of the image, which
  // also pins row 0 to the top.
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({RectangleOverPixels(10.25, 50.75, 20.25, 40.75, 0.2, 3)});
  const RenderedView view = renderer.Render(TestCamera(), LightConfig{});
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const bool inside = u >= 11 && u <= 50 && v >= 21 && v <= 40;
      ASSERT_EQ(view.object_ids.at<std::uint16_t>(v, u), inside ? 3 : 0) << "pixel " << u << "," << v;
    }
  }
  // Depth of a fronto-parallel plane is its z everywhere.
  EXPECT_NEAR(view.depth.at<float>(30, 30), 0.2, DepthTolerance_m(TestCamera(), 0.2));
}

TEST(OffscreenRenderer, SphereDepthIsDistanceMinusRadius) {
  const double radius = 0.02, distance = 0.15;
  const PinholeCamera camera = TestCamera();
  OffscreenRenderer renderer(kWidth, kHeight);
  RenderObject sphere = Sphere(radius, Vec3(0.0, 0.0, distance), 1);
  // Longest edge c of the inscribed polyhedron: every point of its surface lies within
  // [√(R² − c²), R] of the centre (a triangle's nearest point is its circumcentre, at most c from
  // each vertex, or a point on an edge).
  double c = 0.0;
  for (const auto& t : sphere.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      c = std::max(c, (sphere.mesh.vertices[t[k]] - sphere.mesh.vertices[t[(k + 1) % 3]]).norm());
    }
  }
  renderer.SetObjects({sphere});
  const RenderedView view = renderer.Render(camera, LightConfig{});

  // The pole (a vertex, on the exact sphere) faces the camera and lies on pixel (80, 60)'s ray.
  const double front = distance - radius;
  EXPECT_NEAR(view.depth.at<float>(60, 80), front, DepthTolerance_m(camera, front));

  // Back-projected depths lie on the polyhedron, inside the central 80 % of the disc where the
  // surface slope is at most ~1.4: vertex snapping (1/512 px ≈ 1.3 µm at the sphere) times the
  // slope plus the depth tolerance stays under 5 µm.
  const double disc_px = 0.8 * kFocal * radius / std::sqrt(distance * distance - radius * radius);
  const double slack = 5e-6;
  int checked = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      if (std::hypot(u - 80.0, v - 60.0) > disc_px) continue;
      ASSERT_EQ(view.object_ids.at<std::uint16_t>(v, u), 1);
      const Vec3 p_W = BackProjectPixel(camera, u, v, view.depth.at<float>(v, u));
      const double r = (p_W - Vec3(0.0, 0.0, distance)).norm();
      EXPECT_LE(r, radius + slack) << u << "," << v;
      EXPECT_GE(r, std::sqrt(radius * radius - c * c) - slack) << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(OffscreenRenderer, ClosedMeshesShowTheirNearSideWhicheverTheirOrientation) {
  // Closed meshes are drawn one-sided (outward: back faces culled; inward: front faces culled);
  // either way the camera must see the near side, exactly as with the other orientation.
  RenderObject outward = Sphere(0.02, Vec3(0.01, -0.005, 0.15), 1);
  RenderObject inward = outward;
  for (Eigen::Vector3i& t : inward.mesh.triangles) std::swap(t[1], t[2]);
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({outward});
  const RenderedView a = renderer.Render(TestCamera(), LightConfig{});
  renderer.SetObjects({inward});
  const RenderedView b = renderer.Render(TestCamera(), LightConfig{});
  EXPECT_TRUE(Identical(a.object_ids, b.object_ids));
  // Reversed vertex order changes the float rounding of the interpolated positions that the
  // derivative normals come from (relative 1e-7), hence at most one 8-bit unit of colour, and
  // depth to a few float ulp.
  EXPECT_LE(MaxAbsDiff(a.colour, b.colour), 1.0);
  EXPECT_LE(MaxAbsDiff(a.depth, b.depth), DepthTolerance_m(TestCamera(), 0.15));
  // An open mesh is two-sided: the rectangles of these tests face away from the camera by their
  // winding (normal +z) and still show; turned around they look the same.
  RenderObject away = RectangleOverPixels(20.25, 60.75, 30.25, 90.75, 0.2, 2);
  RenderObject toward = away;
  for (Eigen::Vector3i& t : toward.mesh.triangles) std::swap(t[1], t[2]);
  renderer.SetObjects({away});
  const RenderedView c = renderer.Render(TestCamera(), LightConfig{});
  renderer.SetObjects({toward});
  const RenderedView d = renderer.Render(TestCamera(), LightConfig{});
  EXPECT_EQ(cv::countNonZero(c.object_ids), 40 * 60);  // u ∈ [21, 60], v ∈ [31, 90]
  EXPECT_TRUE(Identical(c.object_ids, d.object_ids));
  EXPECT_LE(MaxAbsDiff(c.colour, d.colour), 1.0);
}

TEST(OffscreenRenderer, RenderIntoReusesTheImages) {
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({Sphere(0.02, Vec3(0.0, 0.0, 0.15), 1)});
  RenderedView view;
  renderer.RenderInto(TestCamera(), LightConfig{}, view);
  const uchar* colour = view.colour.data;
  const uchar* depth = view.depth.data;
  renderer.RenderInto(TestCamera(), LightConfig{}, view);
  EXPECT_EQ(view.colour.data, colour);
  EXPECT_EQ(view.depth.data, depth);
  const RenderedView fresh = renderer.Render(TestCamera(), LightConfig{});
  EXPECT_TRUE(Identical(view.colour, fresh.colour));
  EXPECT_TRUE(Identical(view.depth, fresh.depth));
  EXPECT_TRUE(Identical(view.object_ids, fresh.object_ids));
}

TEST(OffscreenRenderer, SilhouetteCentroidMatchesTheProjectedCentre) {
  PinholeCamera camera = TestCamera();
  camera.intrinsics.cx = 75.3;  // off-centre principal point, posed camera
  camera.intrinsics.cy = 63.7;
  camera.X_WC = LookAt(Vec3(0.03, -0.02, -0.1), Vec3(0.0, 0.0, 0.05), Vec3(0.0, -1.0, 0.0));
  const Vec3 centre_W(0.012, 0.008, 0.06);
  const double radius = 0.015;
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({Sphere(radius, centre_W, 5, 96, 48)});
  const RenderedView view = renderer.Render(camera, LightConfig{});
  int count = 0;
  const Eigen::Vector2d centroid = Centroid(view.object_ids, 5, &count);
  const auto projected = ProjectToPixel(camera, centre_W);
  ASSERT_TRUE(projected.has_value());
  ASSERT_GT(count, 500);
  EXPECT_LT((centroid - *projected).norm(), 1.0);

  // Tighter: the silhouette of a sphere off the axis by θ, seen under half-angle β = asin(R/D), is
  // an ellipse whose centre lies radially at f·(tan(θ+β) + tan(θ−β))/2 from the principal point.
  // The inscribed polyhedron's rim is inside the sphere's by at most R(1 − cos(π/48)) (0.05 px
  // here) and pixel-centre sampling of a ~20 px disc moves the centroid by ≲ 0.05 px: 0.2 px.
  const Vec3 p_C = camera.X_WC.inverse() * centre_W;
  const double theta = std::atan2(std::hypot(p_C.x(), p_C.y()), p_C.z());
  const double beta = std::asin(radius / p_C.norm());
  const Eigen::Vector2d radial = Eigen::Vector2d(p_C.x(), p_C.y()).normalized();
  const Eigen::Vector2d ellipse_centre = Eigen::Vector2d(camera.intrinsics.cx, camera.intrinsics.cy) +
                                         kFocal * 0.5 * (std::tan(theta + beta) + std::tan(theta - beta)) * radial;
  EXPECT_LT((centroid - ellipse_centre).norm(), 0.2);
}

TEST(OffscreenRenderer, IdsMarkExactlyTheObjectPixels) {
  const PinholeCamera camera = TestCamera();
  const RenderObject sphere = Sphere(0.02, Vec3(-0.04, 0.0, 0.2), 7);
  const RenderObject box = [] {
    RenderObject o;
    o.mesh = haptics::MakeBoxMesh(Vec3(0.015, 0.02, 0.01));
    o.X_WO.linear() = Eigen::AngleAxisd(0.6, Vec3(1.0, 1.0, 0.0).normalized()).toRotationMatrix();
    o.X_WO.translation() = Vec3(0.05, 0.01, 0.22);
    o.object_id = 300;
    return o;
  }();
  LightConfig light;
  light.background = Eigen::Vector3f(0.2f, 0.4f, 0.6f);
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({sphere});
  const cv::Mat sphere_alone = renderer.Render(camera, light).object_ids.clone();
  renderer.SetObjects({box});
  const cv::Mat box_alone = renderer.Render(camera, light).object_ids.clone();
  renderer.SetObjects({sphere, box});
  const RenderedView view = renderer.Render(camera, light);

  // 8-bit background: round(255·b) per channel, ±1 for the implementation's rounding.
  const cv::Vec3b background(51, 102, 153);
  int sphere_pixels = 0, box_pixels = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const std::uint16_t id = view.object_ids.at<std::uint16_t>(v, u);
      ASSERT_TRUE(id == 0 || id == 7 || id == 300) << id;
      // The two objects do not overlap on screen: each id is where that object alone is drawn.
      ASSERT_EQ(id == 7, sphere_alone.at<std::uint16_t>(v, u) == 7);
      ASSERT_EQ(id == 300, box_alone.at<std::uint16_t>(v, u) == 300);
      ASSERT_EQ(id == 0, view.depth.at<float>(v, u) == 0.0f) << u << "," << v;
      if (id == 0) {
        const cv::Vec3b c = view.colour.at<cv::Vec3b>(v, u);
        for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(c[k] - background[k]), 1);
      } else {
        ASSERT_GT(view.depth.at<float>(v, u), camera.near_m);
      }
      sphere_pixels += id == 7;
      box_pixels += id == 300;
    }
  }
  EXPECT_GT(sphere_pixels, 300);
  EXPECT_GT(box_pixels, 300);
}

TEST(OffscreenRenderer, RenderingIsDeterministic) {
  std::vector<RenderObject> scene = {Sphere(0.02, Vec3(-0.02, 0.0, 0.2), 1),
                                     RectangleOverPixels(70.5, 150.5, 10.5, 110.5, 0.3, 2)};
  scene[0].texture_noise = 0.4f;
  scene[1].texture_noise = 0.3f;
  scene[1].texture_cell_m = 2e-3f;
  OffscreenRenderer first(kWidth, kHeight);
  first.SetObjects(scene);
  const RenderedView a = first.Render(TestCamera(), LightConfig{});
  const RenderedView b = first.Render(TestCamera(), LightConfig{});
  OffscreenRenderer second(kWidth, kHeight);
  second.SetObjects(scene);
  const RenderedView c = second.Render(TestCamera(), LightConfig{});
  for (const RenderedView* other : {&b, &c}) {
    EXPECT_TRUE(Identical(a.colour, other->colour));
    EXPECT_TRUE(Identical(a.depth, other->depth));
    EXPECT_TRUE(Identical(a.object_ids, other->object_ids));
  }
}

TEST(OffscreenRenderer, NearerObjectOccludes) {
  const PinholeCamera camera = TestCamera();
  const RenderObject far = Sphere(0.03, Vec3(0.0, 0.0, 0.25), 1);
  const RenderObject near = Sphere(0.01, Vec3(0.005, 0.0, 0.15), 2);
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({far});
  const cv::Mat far_alone = renderer.Render(camera, LightConfig{}).object_ids.clone();
  renderer.SetObjects({near});
  const cv::Mat near_alone = renderer.Render(camera, LightConfig{}).object_ids.clone();
  renderer.SetObjects({far, near});
  const RenderedView far_first = renderer.Render(camera, LightConfig{});
  renderer.SetObjects({near, far});
  const RenderedView near_first = renderer.Render(camera, LightConfig{});

  // The spheres are ≥ 6 cm apart in depth, far beyond depth precision: the result cannot depend
  // on draw order, and the near sphere wins every pixel it covers.
  EXPECT_TRUE(Identical(far_first.object_ids, near_first.object_ids));
  EXPECT_TRUE(Identical(far_first.depth, near_first.depth));
  EXPECT_TRUE(Identical(far_first.colour, near_first.colour));
  int hidden = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const bool is_near = near_alone.at<std::uint16_t>(v, u) == 2;
      const bool is_far = far_alone.at<std::uint16_t>(v, u) == 1;
      const std::uint16_t id = far_first.object_ids.at<std::uint16_t>(v, u);
      ASSERT_EQ(id, is_near ? 2 : (is_far ? 1 : 0)) << u << "," << v;
      if (id == 2) {
        ASSERT_LT(far_first.depth.at<float>(v, u), 0.16f);  // near sphere: z ≤ 0.16
      } else if (id == 1) {
        ASSERT_GT(far_first.depth.at<float>(v, u), 0.219f);  // far sphere: z ≥ 0.22
      }
      hidden += is_near && is_far;
    }
  }
  EXPECT_GT(hidden, 100);
}

TEST(OffscreenRenderer, LambertShadingOfAFrontoParallelPlane) {
  // Light head-on: n·l = 1, so the plane shows its albedo; from 60° off: ambient + (1 − a)·½.
  OffscreenRenderer renderer(kWidth, kHeight);
  RenderObject plane = RectangleOverPixels(20.5, 140.5, 20.5, 100.5, 0.2, 1);
  plane.albedo = Eigen::Vector3f(0.8f, 0.4f, 0.2f);
  renderer.SetObjects({plane});
  LightConfig light;
  light.direction_C = Vec3(0.0, 0.0, -1.0);
  // 8-bit conversion of x: 255·x within one unit whatever the rounding rule.
  const auto expect_colour = [](const cv::Vec3b& c, const Eigen::Vector3f& expected) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], 255.0 * expected[k], 1.0) << "channel " << k;
  };
  expect_colour(renderer.Render(TestCamera(), light).colour.at<cv::Vec3b>(60, 80), plane.albedo);
  light.direction_C = Vec3(std::sqrt(3.0), 0.0, -1.0);  // 60° from the normal
  const float lit = light.ambient + (1.0f - light.ambient) * 0.5f;
  expect_colour(renderer.Render(TestCamera(), light).colour.at<cv::Vec3b>(60, 80), lit * plane.albedo);
  light.direction_C = Vec3(0.0, 0.0, 1.0);  // from behind: ambient only
  expect_colour(renderer.Render(TestCamera(), light).colour.at<cv::Vec3b>(60, 80), light.ambient * plane.albedo);
}

TEST(OffscreenRenderer, SpecularHighlightAddsWhiteByBlinnPhong) {
  // Head-on light on a fronto-parallel plane: at the pixel on the optical axis n = l = h, so
  // n·h = 1 and the highlight adds (1 − ambient)·k_s·(m + 8)/8 of white (offscreen_renderer.h):
  // with k_s = 0.1, roughness 0.3 (m = 2/0.09 − 2 = 20.22): 0.75·0.1·28.22/8 = 0.2646. 75 px off
  // the axis (f = 200 px: 20.6°) the half vector tilts by 10.3°, n·h = 0.984, and the lobe falls
  // to 0.984^20.22 = 0.73 of its peak: ≈ 18 levels less.
  OffscreenRenderer renderer(kWidth, kHeight);
  RenderObject plane = RectangleOverPixels(0.5, 159.5, 0.5, 119.5, 0.2, 1);
  plane.albedo = Eigen::Vector3f(0.5f, 0.4f, 0.3f);
  LightConfig light;
  light.direction_C = Vec3(0.0, 0.0, -1.0);
  renderer.SetObjects({plane});
  const RenderedView matte = renderer.Render(TestCamera(), light);
  plane.material = Material{0.1f, 0.3f};
  renderer.SetObjects({plane});
  const RenderedView shiny = renderer.Render(TestCamera(), light);
  EXPECT_NEAR(ShininessFromRoughness(0.3f), 20.2222, 1e-3);
  const cv::Vec3b c0 = matte.colour.at<cv::Vec3b>(60, 80), c1 = shiny.colour.at<cv::Vec3b>(60, 80);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c1[k] - c0[k], 255.0 * 0.2646, 2.0) << "channel " << k;  // two roundings
  const int off = shiny.colour.at<cv::Vec3b>(60, 155)[0] - matte.colour.at<cv::Vec3b>(60, 155)[0];
  EXPECT_NEAR(off, 0.73 * 255.0 * 0.2646, 3.0);
}

TEST(OffscreenRenderer, LampFallsOffAsTheInverseSquareOfDistance) {
  // The same plane at z = 0.2 m under the lamp referenced to 0.2 m and to 0.2/√2 m: on the axis
  // (|p_C| = 0.2 m) the light is ×1 and ×½.
  OffscreenRenderer renderer(kWidth, kHeight);
  RenderObject plane = RectangleOverPixels(0.5, 159.5, 0.5, 119.5, 0.2, 1);
  plane.albedo = Eigen::Vector3f(0.8f, 0.6f, 0.4f);
  renderer.SetObjects({plane});
  LightConfig light;
  light.direction_C = Vec3(0.0, 0.0, -1.0);
  const cv::Vec3b none = renderer.Render(TestCamera(), light).colour.at<cv::Vec3b>(60, 80);
  light.falloff_reference_m = 0.2f;
  const cv::Vec3b at_ref = renderer.Render(TestCamera(), light).colour.at<cv::Vec3b>(60, 80);
  light.falloff_reference_m = static_cast<float>(0.2 / std::sqrt(2.0));
  const cv::Vec3b half = renderer.Render(TestCamera(), light).colour.at<cv::Vec3b>(60, 80);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(at_ref[k], none[k], 1.0) << "channel " << k;
    EXPECT_NEAR(half[k], 0.5 * 255.0 * plane.albedo[k], 1.0) << "channel " << k;
  }
}

TEST(OffscreenRenderer, SensorNoiseIsSeededAndHasItsSigma) {
  // A flat grey plane (level 127.5 ± rounding) with σ = 4 levels: the same seed gives the same
  // bytes, another seed other bytes; over the 19 200 pixels × 3 channels the sample spread is σ
  // within 3 % (its standard error σ/√(2N) is 0.4 % of σ; the 8-bit rounding adds 1/12 to the
  // variance: √(16 + 1/12) = 4.01), and the mean moves by < 0.1 level.
  OffscreenRenderer renderer(kWidth, kHeight);
  RenderObject plane = RectangleOverPixels(-0.5, 160.5, -0.5, 120.5, 0.2, 1);
  plane.albedo = Eigen::Vector3f(0.5f, 0.5f, 0.5f);
  renderer.SetObjects({plane});
  LightConfig light;
  light.direction_C = Vec3(0.0, 0.0, -1.0);
  const cv::Mat clean = renderer.Render(TestCamera(), light).colour;
  light.sensor_noise_levels = 4.0f;
  light.sensor_noise_seed = 3;
  const cv::Mat a = renderer.Render(TestCamera(), light).colour;
  const cv::Mat b = renderer.Render(TestCamera(), light).colour;
  light.sensor_noise_seed = 4;
  const cv::Mat c = renderer.Render(TestCamera(), light).colour;
  EXPECT_TRUE(Identical(a, b));
  EXPECT_FALSE(Identical(a, c));
  cv::Mat diff;
  cv::subtract(a, clean, diff, cv::noArray(), CV_32S);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(stddev[0], 4.01, 0.12);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
}

TEST(OffscreenRenderer, IntensityScalesLitPixels) {
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({Sphere(0.03, Vec3(0.0, 0.0, 0.2), 1)});
  LightConfig light;
  const RenderedView base = renderer.Render(TestCamera(), light);
  light.intensity = 1.1f;
  const RenderedView brighter = renderer.Render(TestCamera(), light);
  EXPECT_TRUE(Identical(base.object_ids, brighter.object_ids));
  // Linear output, so each channel is 255·x + e1 and 255·1.1x + e2 with |e| ≤ 1 (one unit,
  // whatever the rounding rule): |c2 − 1.1·c1| ≤ 1 + 1.1 = 2.1. Pixels brighter than 220 are left
  // out (1.1× would clamp), darker than 10 too (rounding dominates).
  double sum_base = 0.0, sum_brighter = 0.0;
  int checked = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      if (base.object_ids.at<std::uint16_t>(v, u) == 0) {
        ASSERT_EQ(base.colour.at<cv::Vec3b>(v, u), brighter.colour.at<cv::Vec3b>(v, u));
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const int c1 = base.colour.at<cv::Vec3b>(v, u)[k];
        const int c2 = brighter.colour.at<cv::Vec3b>(v, u)[k];
        if (c1 < 10 || c1 > 220) continue;
        ASSERT_LE(std::abs(c2 - 1.1 * c1), 2.1) << u << "," << v << " channel " << k;
        sum_base += c1;
        sum_brighter += c2;
        ++checked;
      }
    }
  }
  ASSERT_GT(checked, 3000);
  // Averaged over thousands of values the rounding errors (mean ≤ 1 unit against values ≳ 60)
  // leave the ratio within 2 % of 1.1.
  EXPECT_NEAR(sum_brighter / sum_base, 1.1, 0.022);
}

TEST(OffscreenRenderer, SetObjectPoseMovesTheSilhouetteByTheProjectedAmount) {
  // A fronto-parallel rectangle at z moved by (Δx, Δy) moves in the image by f·(Δx, Δy)/z, here
  // exactly (+7, −4) px; its edges stay a quarter pixel off the pixel centres, so the covered set
  // shifts by exactly that.
  const double z = 0.2;
  RenderObject rect = RectangleOverPixels(30.25, 90.75, 40.25, 80.75, z, 9);
  rect.texture_noise = 0.5f;
  const Pose X_WO_before = rect.X_WO;
  OffscreenRenderer renderer(kWidth, kHeight);
  renderer.SetObjects({rect});
  LightConfig light;
  light.direction_C = Vec3(0.0, 0.0, -1.0);
  const RenderedView before = renderer.Render(TestCamera(), light);
  Pose X_WO_after = X_WO_before;
  X_WO_after.translation() += Vec3(7.0 * z / kFocal, -4.0 * z / kFocal, 0.0);
  renderer.SetObjectPose(9, X_WO_after);
  const RenderedView after = renderer.Render(TestCamera(), light);

  int differing = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const int u0 = u - 7, v0 = v + 4;
      const bool was = u0 >= 0 && v0 < kHeight && before.object_ids.at<std::uint16_t>(v0, u0) == 9;
      ASSERT_EQ(after.object_ids.at<std::uint16_t>(v, u) == 9, was) << u << "," << v;
      if (!was) continue;
      // The noise is fixed to the surface: the same surface point keeps its colour, up to one
      // 8-bit unit from float interpolation of the surface position.
      const cv::Vec3b a = after.colour.at<cv::Vec3b>(v, u), b = before.colour.at<cv::Vec3b>(v0, u0);
      for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(a[k] - b[k]), 1);
      differing += a != before.colour.at<cv::Vec3b>(v, u);
    }
  }
  EXPECT_GT(differing, 100);  // the pattern is not flat: it really moved
  EXPECT_THROW(renderer.SetObjectPose(10, X_WO_after), std::invalid_argument);
}

TEST(OffscreenRenderer, TextureNoiseVariesColourWithinItsAmplitude) {
  OffscreenRenderer renderer(kWidth, kHeight);
  RenderObject plane = RectangleOverPixels(10.5, 150.5, 10.5, 110.5, 0.2, 1);
  plane.albedo = Eigen::Vector3f(0.5f, 0.5f, 0.5f);
  plane.texture_noise = 0.2f;
  renderer.SetObjects({plane});
  LightConfig light;
  light.direction_C = Vec3(0.0, 0.0, -1.0);
  const RenderedView view = renderer.Render(TestCamera(), light);
  // Albedo 0.5 · (1 ± 0.2) → 8-bit values within [255·0.4 − 1, 255·0.6 + 1].
  double min = 255.0, max = 0.0;
  for (int v = 12; v < 110; ++v) {
    for (int u = 12; u < 150; ++u) {
      for (int k = 0; k < 3; ++k) {
        min = std::min<double>(min, view.colour.at<cv::Vec3b>(v, u)[k]);
        max = std::max<double>(max, view.colour.at<cv::Vec3b>(v, u)[k]);
      }
    }
  }
  EXPECT_GE(min, 255.0 * 0.4 - 1.0);
  EXPECT_LE(max, 255.0 * 0.6 + 1.0);
  EXPECT_GT(max - min, 10.0);  // visibly textured
}

TEST(OffscreenRenderer, BadInputsThrow) {
  OffscreenRenderer renderer(kWidth, kHeight);
  PinholeCamera camera = TestCamera();
  camera.intrinsics.width = 320;
  camera.intrinsics.height = 240;
  try {
    renderer.Render(camera, LightConfig{});
    FAIL() << "wrong camera size accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("161x121"), std::string::npos) << e.what();
  }
  LightConfig light;
  light.intensity = -1.0f;
  EXPECT_THROW(renderer.Render(TestCamera(), light), std::invalid_argument);
  light = LightConfig{};
  light.direction_C = Vec3::Zero();
  EXPECT_THROW(renderer.Render(TestCamera(), light), std::invalid_argument);

  const RenderObject good = Sphere(0.01, Vec3(0.0, 0.0, 0.2), 1);
  RenderObject zero_id = good;
  zero_id.object_id = 0;
  EXPECT_THROW(renderer.SetObjects({zero_id}), std::invalid_argument);
  EXPECT_THROW(renderer.SetObjects({good, good}), std::invalid_argument);  // repeated id
  RenderObject bad_mesh = good;
  bad_mesh.mesh.triangles.push_back(Eigen::Vector3i(0, 1, 100000));
  EXPECT_THROW(renderer.SetObjects({bad_mesh}), std::invalid_argument);
  RenderObject bright = good;
  bright.albedo.x() = 1.5f;
  EXPECT_THROW(renderer.SetObjects({bright}), std::invalid_argument);
  const auto message = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "<no throw>";
  };
  RenderObject shiny = good;
  shiny.material.specular = 1.5f;
  EXPECT_NE(message([&] { renderer.SetObjects({shiny}); }).find("material.specular"), std::string::npos);
  shiny = good;
  shiny.material.roughness = 0.0f;
  EXPECT_NE(message([&] { renderer.SetObjects({shiny}); }).find("material.roughness"), std::string::npos);
  light = LightConfig{};
  light.falloff_reference_m = -0.1f;
  EXPECT_NE(message([&] { renderer.Render(TestCamera(), light); }).find("falloff_reference_m"), std::string::npos);
  light = LightConfig{};
  light.sensor_noise_levels = 100.0f;
  EXPECT_NE(message([&] { renderer.Render(TestCamera(), light); }).find("sensor_noise_levels"), std::string::npos);
  EXPECT_THROW(OffscreenRenderer(0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace hapnav::perception
