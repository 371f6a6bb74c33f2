#include "perception/region_labeler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "perception/pinhole_camera.h"
#include "perception/region_map.h"

namespace hapnav::perception {
namespace {

// ---------------------------------------------------------------------------------------------
// A small analytic ray-caster for synthetic views: spheres, capsules (tubes) and planes with
// painted discs, Lambert + ambient shading under a distant light, optional flat-shaded facets (as
// the mesh renderer draws them), smooth texture, additive Gaussian noise, 8-bit rounding. The
// camera sits at the world origin looking along +z (X_WC = identity), so depth = t along the ray
// (u − cx)/fx, (v − cy)/fy, 1). Object ids are ground truth for the assertions only.

constexpr double kMm = 1e-3;

struct Paint {
  Vec3 centre;  // on the plane
  double radius;
  Vec3 albedo;
  int id;
};

struct Shape {
  enum Kind { kSphere, kCapsule, kPlane } kind;
  Vec3 a;             // sphere centre, capsule end, plane point
  Vec3 b;             // capsule other end, plane normal
  double radius = 0;  // sphere, capsule
  Vec3 albedo;
  int id;
  int facets = 0;            // > 0: flat-shaded, this many sides around the axis (capsule; sphere: slices)
  std::vector<Paint> paint;  // plane only
};

struct Light {
  double intensity = 1.0;
  double ambient = 0.25;
  Vec3 to_light = Vec3(-0.2, -0.3, -1.0).normalized();  // the renderer's default headlight
};

struct Look {
  double texture = 0.0;  // relative amplitude per channel
  double texture_period_m = 3e-3;
  double noise_sigma = 0.0;  // additive, levels
  unsigned seed = 1;
};

struct View {
  cv::Mat colour;  // CV_8UC3 RGB
  cv::Mat depth;   // CV_32FC1 m
  cv::Mat ids;     // CV_32SC1 ground truth
};

// The ray-caster works on a plain vector type, not Eigen: the suite also runs unoptimised under
// the sanitizers, where Eigen's expression templates cost ~50× more per operation.
struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 ToV3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 Cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 Unit(V3 a) { return (1.0 / std::sqrt(Dot(a, a))) * a; }

constexpr double kNone = std::numeric_limits<double>::infinity();

double SphereHit(V3 d, V3 c, double r) {
  const double a = Dot(d, d), b = Dot(d, c), disc = b * b - a * (Dot(c, c) - r * r);
  if (disc < 0) return kNone;
  const double t = (b - std::sqrt(disc)) / a;
  return t > 0 ? t : kNone;
}

// Unit vectors e1, e2 completing w to an orthonormal frame.
void Basis(V3 w, V3* e1, V3* e2) {
  *e1 = Unit(Cross(std::abs(w.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0}, w));
  *e2 = Cross(w, *e1);
}

// Flat shading: a normal snapped to the centre of its facet, `sides` slices around axis w and,
// with stacks, sides/2 stacks in the polar angle (a UV sphere); without, a prism (a tube).
V3 Facet(V3 n, V3 w, int sides, bool stacks) {
  V3 e1, e2;
  Basis(w, &e1, &e2);
  const double along = Dot(n, w);
  const double step = 2 * M_PI / sides;
  const double phi = (std::floor(std::atan2(Dot(n, e2), Dot(n, e1)) / step) + 0.5) * step;
  const V3 radial = std::cos(phi) * e1 + std::sin(phi) * e2;
  if (!stacks) return radial;
  const double stack = M_PI / (sides / 2);
  const double theta = (std::floor(std::acos(std::clamp(along, -1.0, 1.0)) / stack) + 0.5) * stack;
  return std::sin(theta) * radial + std::cos(theta) * w;
}

// A shape in the ray-caster's terms, with the pixel box its silhouette lies in.
struct Prepared {
  const Shape* shape = nullptr;
  V3 a, b, w, albedo;
  double len = 0;
  std::vector<std::pair<V3, double>> paint_centres;                                // plane paint: centre, radius
  int u0 = std::numeric_limits<int>::max(), u1 = std::numeric_limits<int>::min();  // inclusive;
  int v0 = std::numeric_limits<int>::max(), v1 = std::numeric_limits<int>::min();  // planes: all
};

// The pixel box of a ball, conservatively: x/z and y/z over the ball lie within the extremes of
// (c ± r)/(c.z ∓ r) when the ball is in front of the camera.
void GrowBox(const CameraIntrinsics& k, V3 c, double r, Prepared* p) {
  double x_lo = kNone, x_hi = -kNone, y_lo = kNone, y_hi = -kNone;
  for (const double zs : {c.z - r, c.z + r}) {
    for (const double sx : {-r, r}) {
      x_lo = std::min(x_lo, (c.x + sx) / zs);
      x_hi = std::max(x_hi, (c.x + sx) / zs);
      y_lo = std::min(y_lo, (c.y + sx) / zs);
      y_hi = std::max(y_hi, (c.y + sx) / zs);
    }
  }
  const int u0 = static_cast<int>(std::floor(k.fx * x_lo + k.cx)) - 1,
            u1 = static_cast<int>(std::ceil(k.fx * x_hi + k.cx)) + 1;
  const int v0 = static_cast<int>(std::floor(k.fy * y_lo + k.cy)) - 1,
            v1 = static_cast<int>(std::ceil(k.fy * y_hi + k.cy)) + 1;
  p->u0 = std::min(p->u0, u0);
  p->u1 = std::max(p->u1, u1);
  p->v0 = std::min(p->v0, v0);
  p->v1 = std::max(p->v1, v1);
}

std::vector<Prepared> Prepare(const std::vector<Shape>& shapes, const CameraIntrinsics& k) {
  std::vector<Prepared> out;
  for (const Shape& s : shapes) {
    Prepared p;
    p.shape = &s;
    p.a = ToV3(s.a);
    p.b = ToV3(s.b);
    p.albedo = ToV3(s.albedo);
    if (s.kind == Shape::kSphere) {
      EXPECT_GT(s.a.z(), s.radius) << "test scene: sphere not in front of the camera";
      GrowBox(k, p.a, s.radius, &p);
    } else if (s.kind == Shape::kCapsule) {
      p.len = std::sqrt(Dot(p.b - p.a, p.b - p.a));
      p.w = (1.0 / p.len) * (p.b - p.a);
      GrowBox(k, p.a, s.radius, &p);
      GrowBox(k, p.b, s.radius, &p);
    } else {
      p.w = Unit(p.b);
      for (const Paint& paint : s.paint) p.paint_centres.emplace_back(ToV3(paint.centre), paint.radius);
      p.u0 = 0;
      p.u1 = k.width - 1;
      p.v0 = 0;
      p.v1 = k.height - 1;
    }
    out.push_back(p);
  }
  return out;
}

struct Hit {
  double t = kNone;
  V3 normal;
  V3 albedo;
  int id = 0;
};

Hit Cast(const std::vector<Prepared>& shapes, V3 d, int u, int v) {
  Hit best;
  for (const Prepared& p : shapes) {
    if (u < p.u0 || u > p.u1 || v < p.v0 || v > p.v1) continue;
    const Shape& s = *p.shape;
    Hit hit{kNone, V3{}, p.albedo, s.id};
    if (s.kind == Shape::kSphere) {
      hit.t = SphereHit(d, p.a, s.radius);
      if (hit.t < best.t) {
        hit.normal = (1.0 / s.radius) * (hit.t * d - p.a);
        if (s.facets > 0) hit.normal = Facet(hit.normal, V3{0, 1, 0}, s.facets, true);
      }
    } else if (s.kind == Shape::kCapsule) {
      // The side (infinite cylinder, clipped to the segment), then the two end balls.
      const V3 dp = d - Dot(d, p.w) * p.w;
      const V3 op = (-1.0 * p.a) - Dot(-1.0 * p.a, p.w) * p.w;
      const double A = Dot(dp, dp), B = 2 * Dot(op, dp), C = Dot(op, op) - s.radius * s.radius;
      const double disc = B * B - 4 * A * C;
      if (A > 0 && disc >= 0) {
        const double t = (-B - std::sqrt(disc)) / (2 * A);
        const double along = Dot(t * d - p.a, p.w);
        if (t > 0 && along >= 0 && along <= p.len) {
          hit.t = t;
          hit.normal = (1.0 / s.radius) * (t * d - (p.a + along * p.w));
          if (s.facets > 0) hit.normal = Facet(hit.normal, p.w, s.facets, false);
        }
      }
      for (const V3 end : {p.a, p.b}) {
        const double t = SphereHit(d, end, s.radius);
        if (t < hit.t) {
          hit.t = t;
          hit.normal = (1.0 / s.radius) * (t * d - end);
        }
      }
    } else {
      const double den = Dot(p.w, d);
      if (std::abs(den) > 1e-12) {
        const double t = Dot(p.w, p.a) / den;
        if (t > 0) {
          hit.t = t;
          hit.normal = p.w;
          for (std::size_t i = 0; i < s.paint.size(); ++i) {
            const V3 off = t * d - p.paint_centres[i].first;
            if (Dot(off, off) <= p.paint_centres[i].second * p.paint_centres[i].second) {
              hit.albedo = ToV3(s.paint[i].albedo);
              hit.id = s.paint[i].id;
            }
          }
        }
      }
    }
    if (hit.t < best.t) best = hit;
  }
  return best;
}

// Additive noise: xorshift64* and Box–Muller, cheaper than <random> in unoptimised builds.
struct Gaussian {
  std::uint64_t state;
  double Uniform() {
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return (static_cast<double>((state * 2685821657736338717ull) >> 11) + 0.5) * 0x1.0p-53;
  }
  double operator()() { return std::sqrt(-2 * std::log(Uniform())) * std::cos(2 * M_PI * Uniform()); }
};

View Render(const std::vector<Shape>& shapes, const CameraIntrinsics& k, const Light& light = {},
            const Look& look = {}) {
  View view{cv::Mat(k.height, k.width, CV_8UC3), cv::Mat(k.height, k.width, CV_32FC1),
            cv::Mat(k.height, k.width, CV_32SC1)};
  const std::vector<Prepared> prepared = Prepare(shapes, k);
  Gaussian noise{0x9E3779B97F4A7C15ull ^ look.seed};
  const V3 to_light = ToV3(light.to_light);
  const V3 kx[3] = {Unit({1, 0.3, 0.2}), Unit({-0.4, 1, 0.1}), Unit({0.3, -0.5, 1})};
  for (int v = 0; v < k.height; ++v) {
    cv::Vec3b* rgb = view.colour.ptr<cv::Vec3b>(v);
    float* depth = view.depth.ptr<float>(v);
    int* ids = view.ids.ptr<int>(v);
    for (int u = 0; u < k.width; ++u) {
      const V3 d{(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0};
      const Hit hit = Cast(prepared, d, u, v);
      if (!std::isfinite(hit.t)) {
        depth[u] = 0.0f;
        ids[u] = 0;
        rgb[u] = cv::Vec3b(13, 13, 13);  // the renderer's dark background
        continue;
      }
      V3 n = hit.normal;
      if (Dot(n, d) > 0) n = -1.0 * n;
      const double shade = light.intensity * (light.ambient + (1 - light.ambient) * std::max(0.0, Dot(n, to_light)));
      const V3 p = hit.t * d;
      const double albedo[3] = {hit.albedo.x, hit.albedo.y, hit.albedo.z};
      for (int ch = 0; ch < 3; ++ch) {
        const double tex = 1.0 + look.texture * std::sin(2 * M_PI * Dot(p, kx[ch]) / look.texture_period_m + ch);
        const double value = std::clamp(shade * albedo[ch] * tex, 0.0, 1.0) * 255.0 +
                             (look.noise_sigma > 0 ? look.noise_sigma * noise() : 0.0);
        rgb[u][ch] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0l, 255l));
      }
      depth[u] = static_cast<float>(hit.t);  // d.z = 1: t is z_C
      ids[u] = hit.id;
    }
  }
  return view;
}

CameraIntrinsics Camera640() { return CameraIntrinsics{}; }  // 640×480, f = 600 px

Vec3 Mm(double x, double y, double z) { return Vec3(x, y, z) * kMm; }

// Tissue colours of the synthetic anatomy (sim/scenario/cpa_anatomy.cc), as albedo.
const Vec3 kBrainstem = Vec3(222, 184, 160) / 255.0;
const Vec3 kFacial = Vec3(255, 220, 40) / 255.0;
const Vec3 kVestibular = Vec3(250, 170, 30) / 255.0;
const Vec3 kTrigeminal = Vec3(240, 240, 120) / 255.0;
const Vec3 kVessel = Vec3(200, 40, 40) / 255.0;
const Vec3 kTumour = Vec3(150, 110, 170) / 255.0;

Shape Sphere(const Vec3& c, double r, const Vec3& albedo, int id, int facets = 0) {
  Shape s{Shape::kSphere, c, Vec3::Zero(), r, albedo, id, facets, {}};
  return s;
}
Shape Capsule(const Vec3& a, const Vec3& b, double r, const Vec3& albedo, int id, int facets = 0) {
  return Shape{Shape::kCapsule, a, b, r, albedo, id, facets, {}};
}
Shape Plane(const Vec3& p, const Vec3& n, const Vec3& albedo, int id, std::vector<Paint> paint = {}) {
  return Shape{Shape::kPlane, p, n, 0.0, albedo, id, 0, std::move(paint)};
}

// A cerebellopontine-angle-like view at 55–75 mm, 0.1 mm per pixel: tissue plane behind, a
// tumour, three nerves (r 0.75–1.5 mm, one lying in front of the tumour) and a vessel, no object
// cut into two visible pieces by another. Texture and facets as the renderer draws them.
std::vector<Shape> SurgicalScene(bool faceted) {
  const int sides = faceted ? 20 : 0;
  return {Plane(Mm(0, 0, 72), Vec3(0, -0.25, -1), kBrainstem, 1),
          Sphere(Mm(9, 4, 64), 7 * kMm, kTumour, 2, faceted ? 48 : 0),
          Capsule(Mm(-28, -6, 62), Mm(7, -1, 54.5), 0.75 * kMm, kFacial, 3, sides),
          Capsule(Mm(-28, 9, 63), Mm(4, 5, 55.5), 1.25 * kMm, kVestibular, 4, sides),
          Capsule(Mm(-27, -18, 66), Mm(-10, -13, 64), 1.5 * kMm, kTrigeminal, 5, sides),
          Capsule(Mm(13, -20, 63), Mm(26, -6, 64), 0.6 * kMm, kVessel, 6, sides)};
}

// ---------------------------------------------------------------------------------------------
// Evaluation against the ground truth.

struct ObjectScore {
  int id;
  int visible;
  double iou;
  int region;
};

// For each object visible with ≥ min_visible pixels: the region overlapping it most, and IoU.
std::vector<ObjectScore> Score(const RegionMap& map, const cv::Mat& ids, int min_visible = 200) {
  double max_id = 0;
  cv::minMaxLoc(ids, nullptr, &max_id);
  std::vector<ObjectScore> scores;
  for (int id = 1; id <= static_cast<int>(max_id); ++id) {
    cv::Mat truth = ids == id;
    const int visible = cv::countNonZero(truth);
    if (visible < min_visible) continue;
    std::vector<int> overlap(static_cast<std::size_t>(map.region_count()) + 1, 0);
    for (int v = 0; v < ids.rows; ++v) {
      for (int u = 0; u < ids.cols; ++u) {
        if (truth.at<std::uint8_t>(v, u)) ++overlap[static_cast<std::size_t>(map.labels.at<int>(v, u))];
      }
    }
    int best = 0;
    for (int r = 1; r <= map.region_count(); ++r) {
      if (overlap[static_cast<std::size_t>(r)] > overlap[static_cast<std::size_t>(best)]) best = r;
    }
    double iou = 0.0;
    if (best != 0) {
      const int inter = overlap[static_cast<std::size_t>(best)];
      iou = static_cast<double>(inter) / (visible + map.region(best).pixel_count - inter);
    }
    scores.push_back({id, visible, iou, best});
  }
  return scores;
}

// Each visible object of the scene is one connected piece (so one region can match it).
void ExpectObjectsConnected(const cv::Mat& ids) {
  double max_id = 0;
  cv::minMaxLoc(ids, nullptr, &max_id);
  for (int id = 1; id <= static_cast<int>(max_id); ++id) {
    cv::Mat truth = ids == id;
    if (cv::countNonZero(truth) == 0) continue;
    cv::Mat cc;
    EXPECT_EQ(cv::connectedComponents(truth, cc, 4), 2) << "test scene: object " << id << " is cut in pieces";
  }
}

// The downstream acceptance criterion (docs/design.md §8 perception issue): IoU ≥ 0.9 for every visible
// object, each matched to a region of its own.
constexpr double kAcceptIoU = 0.9;

void ExpectAccepted(const RegionMap& map, const cv::Mat& ids, const std::string& what) {
  const std::vector<ObjectScore> scores = Score(map, ids);
  std::vector<int> used;
  for (const ObjectScore& s : scores) {
    EXPECT_GE(s.iou, kAcceptIoU) << what << ": object " << s.id << " (" << s.visible << " px) best region " << s.region
                                 << " IoU " << s.iou;
    for (int r : used) EXPECT_NE(r, s.region) << what << ": two objects share region " << r;
    used.push_back(s.region);
  }
}

int VisibleObjects(const cv::Mat& ids, int min_visible = 200) {
  double max_id = 0;
  cv::minMaxLoc(ids, nullptr, &max_id);
  int n = 0;
  for (int id = 1; id <= static_cast<int>(max_id); ++id) n += cv::countNonZero(ids == id) >= min_visible;
  return n;
}

std::string InvalidMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no throw>";
}

// ---------------------------------------------------------------------------------------------

TEST(RegionLabeler, SurgicalSceneGivesOneRegionPerVisibleObject) {
  // Smooth shading only: the renderer interpolates vertex normals, and a crease between flat
  // facets is a lightness edge a person sees (FlatFacetsAreLightnessEdges).
  for (const bool faceted : {false}) {
    const View view = Render(SurgicalScene(faceted), Camera640(), Light{}, Look{0.05, 3e-3, 0.0, 1});
    ExpectObjectsConnected(view.ids);
    RegionLabeler labeler;
    const RegionMap map = labeler.Label(view.colour, view.depth);
    ExpectAccepted(map, view.ids, faceted ? "faceted" : "smooth");
    // Every surface pixel belongs to an object and the scene has no specks: step 3 reaches every
    // boundary pixel. One extra region is allowed: the trigeminal tube's far end cap, whose
    // shading turns steeply where the ball meets the cylinder at a grazing view, forms a
    // ~110-pixel region of its own under the ΔE rule (a known limit, region_labeler.h).
    EXPECT_LE(map.region_count(), VisibleObjects(view.ids) + 1) << (faceted ? "faceted" : "smooth");
    const LabelingReport& report = labeler.last_report();
    EXPECT_EQ(report.left_unlabelled, 0);
    EXPECT_EQ(report.joined_compatible + report.joined_depth_compatible + report.joined_nearest,
              report.boundary_pixels);
    EXPECT_EQ(cv::countNonZero(map.labels), cv::countNonZero(view.depth));
  }
}

TEST(RegionLabeler, StableUnderNoiseAndBrightnessChange) {
  // σ = 1.5 levels of additive noise: a neighbour difference of σ√2 ≈ 2.1 levels per channel, at
  // ≤ 0.55 ΔE per level (lab_colour.h; the darkest, ambient-lit pixels) about ΔE 2 rms against
  // T = 6 — well under 1 % of pairs exceed it, far below the share (≈ 40 %) of boundary pixels at
  // which they could close a curve and cut a region. Light ×0.9 and ×1.1 scale every colour:
  // the tissues' pairwise ΔE changes by ≲ 10 %, and each stays ≥ 2T apart.
  const std::vector<Shape> scene = SurgicalScene(false);
  for (const double intensity : {0.9, 1.0, 1.1}) {
    for (const double sigma : {0.0, 1.5}) {
      Light light;
      light.intensity = intensity;
      const View view = Render(scene, Camera640(), light, Look{0.05, 3e-3, sigma, 7});
      RegionLabeler labeler;
      const RegionMap map = labeler.Label(view.colour, view.depth);
      const std::string what = "light x" + std::to_string(intensity) + ", noise " + std::to_string(sigma);
      ExpectAccepted(map, view.ids, what);
      // Besides the end cap above, noise may leave a few small regions of more than 50 pixels on
      // the darkest, ambient-lit rims; each object is still matched (ExpectAccepted).
      EXPECT_LE(map.region_count(), VisibleObjects(view.ids) + 4) << what;
    }
  }
}

TEST(RegionLabeler, DepthStepSplitsObjectsOfTheSameColour) {
  // A nerve 3 mm in front of a tumour of the very same albedo, ending over it (so that the tumour
  // stays one visible piece). The colour rule is switched off (T = 400 exceeds any ΔE of 8-bit
  // Lab, ≤ 374): only depth can separate.
  const std::vector<Shape> scene = {Sphere(Mm(0, 0, 60), 8 * kMm, kTumour, 1),
                                    Capsule(Mm(-20, 1, 52), Mm(2, 0, 51), 1.0 * kMm, kTumour, 2)};
  const View view = Render(scene, Camera640(), Light{}, Look{0.0, 3e-3, 1.0, 3});
  ExpectObjectsConnected(view.ids);
  RegionLabelerConfig settings;
  settings.edges.delta_e = 400.0;
  RegionLabeler labeler(settings);
  const RegionMap map = labeler.Label(view.colour, view.depth);
  ExpectAccepted(map, view.ids, "depth step");
  EXPECT_EQ(map.region_count(), 2);

  // Control: the same view with the depth and crease rules off is one region — colour alone
  // cannot split it.
  settings.edges.depth_abs_m = 1.0;
  settings.edges.crease_rel = std::numeric_limits<double>::infinity();
  const RegionMap merged = RegionLabeler(settings).Label(view.colour, view.depth);
  EXPECT_EQ(merged.region_count(), 1);
}

TEST(RegionLabeler, NerveInFrontOfSimilarlyColouredTumourIsItsOwnRegion) {
  // Hue 3° from the tumour's (below the 4° hue tolerance), 0.3 mm in front of it where it ends
  // over the tumour's front (z = 64 − √(81 − 2) = 55.11 mm there): its silhouette steps by
  // ≥ 0.75 + 0.3 mm against the tolerance 0.2 mm + 0.003·54 mm = 0.36 mm. (A nerve pressed *into*
  // the tumour meets it along a curve of continuous depth; there only hue can split them, and 3°
  // is below the tolerance — the documented limit.)
  const Vec3 similar = Vec3(150, 118, 172) / 255.0;
  const std::vector<Shape> scene = {Sphere(Mm(0, 0, 64), 9 * kMm, kTumour, 1),
                                    Capsule(Mm(-25, -2, 54.06), Mm(1, 1, 54.06), 0.75 * kMm, similar, 2)};
  const View view = Render(scene, Camera640(), Light{}, Look{0.05, 3e-3, 1.0, 4});
  ExpectObjectsConnected(view.ids);
  const RegionMap map = RegionLabeler().Label(view.colour, view.depth);
  ExpectAccepted(map, view.ids, "nerve on tumour");
  EXPECT_EQ(map.region_count(), 2);
}

TEST(RegionLabeler, HueStepSplitsObjectsAtTheSameDepth) {
  // A fronto-parallel plane (constant depth, constant shading) painted with a disc of the
  // trigeminal nerve's colour on brainstem colour: ΔE ≈ 38 apart (mostly in b*), so only the
  // colour rule can separate them; switched off, it is one region.
  const std::vector<Shape> scene = {
      Plane(Mm(0, 0, 60), Vec3(0, 0, -1), kBrainstem, 1, {Paint{Mm(3, -2, 60), 6 * kMm, kTrigeminal, 2}})};
  const View view = Render(scene, Camera640(), Light{}, Look{0.05, 3e-3, 1.0, 5});
  const RegionMap map = RegionLabeler().Label(view.colour, view.depth);
  ExpectAccepted(map, view.ids, "hue step");
  EXPECT_EQ(map.region_count(), 2);

  RegionLabelerConfig blind;
  blind.edges.delta_e = 400.0;
  EXPECT_EQ(RegionLabeler(blind).Label(view.colour, view.depth).region_count(), 1);
}

TEST(RegionLabeler, ShadingGradientDoesNotSplitAnObject) {
  // A 15 mm sphere lit from 53° to the side: its shading runs from full light to the ambient floor
  // across the disc (the terminator crosses it). No surface around it, so every sphere pixel is a
  // surface pixel 4-connected to the rest: it must be one region, exactly the sphere.
  Light side;
  side.to_light = Vec3(0.8, 0.0, -0.6);
  for (const int facets : {0}) {
    const View view =
        Render({Sphere(Mm(0, 0, 80), 15 * kMm, kBrainstem, 1, facets)}, Camera640(), side, Look{0.05, 3e-3, 1.0, 6});
    const RegionMap map = RegionLabeler().Label(view.colour, view.depth);
    ASSERT_EQ(map.region_count(), 1) << "facets " << facets;
    EXPECT_EQ(Score(map, view.ids)[0].iou, 1.0) << "facets " << facets;
  }
}

TEST(RegionLabeler, StatisticsAreExactOnASimpleImage) {
  // Two rectangles of constant colour and depth on "no surface"; the second touches a third at
  // the same depth with another hue (a shared edge the labeler must cut exactly).
  cv::Mat colour(30, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(0.0f));
  const cv::Rect a(2, 3, 10, 6), b(20, 10, 8, 12), c(28, 10, 5, 12);
  colour(a).setTo(cv::Scalar(200, 100, 50));
  depth(a).setTo(0.05f);
  colour(b).setTo(cv::Scalar(40, 180, 90));
  depth(b).setTo(0.07f);
  colour(c).setTo(cv::Scalar(180, 40, 90));
  depth(c).setTo(0.07f);
  RegionLabelerConfig settings;
  settings.min_region_pixels = 1;
  RegionLabeler labeler(settings);
  const RegionMap map = labeler.Label(colour, depth);
  ASSERT_EQ(map.region_count(), 3);
  // Ids in raster order of the first pixel: a (row 3), then b and c (row 10, b left of c).
  const cv::Rect rects[3] = {a, b, c};
  const cv::Vec3d colours[3] = {{200, 100, 50}, {40, 180, 90}, {180, 40, 90}};
  const double depths[3] = {0.05f, 0.07f, 0.07f};  // the float values, as stored
  for (int i = 0; i < 3; ++i) {
    const RegionStats& r = map.region(i + 1);
    EXPECT_EQ(r.id, i + 1);
    EXPECT_EQ(r.pixel_count, rects[i].area());
    EXPECT_EQ(r.bounds, rects[i]);
    EXPECT_EQ(r.mean_rgb, colours[i]);     // sums of equal integers: exact
    EXPECT_EQ(r.mean_depth_m, depths[i]);  // n equal floats summed in double: exact
    // Centroid of a w×h rectangle: (x + (w−1)/2, y + (h−1)/2); the nearest pixel, ties to the
    // first in raster order, rounds both halves down.
    EXPECT_EQ(r.representative,
              cv::Point(rects[i].x + (rects[i].width - 1) / 2, rects[i].y + (rects[i].height - 1) / 2));
    EXPECT_EQ(cv::countNonZero(map.Mask(i + 1)(rects[i]) == 0), 0);
  }
  EXPECT_EQ(cv::countNonZero(map.labels), a.area() + b.area() + c.area());
  EXPECT_EQ(map.RegionAt(0, 0), 0);
  EXPECT_EQ(map.RegionAt(a.x, a.y), 1);
  EXPECT_EQ(map.RegionAt(c.x, c.y + 5), 3);
  EXPECT_THROW(map.RegionAt(40, 0), std::out_of_range);
  EXPECT_THROW(map.RegionAt(0, -1), std::out_of_range);
  EXPECT_THROW(map.region(0), std::out_of_range);
  EXPECT_THROW(map.region(4), std::out_of_range);
  EXPECT_THROW(map.Mask(4), std::out_of_range);
}

TEST(RegionLabeler, SmallRegionsMergeIntoTheirNeighbourOrAreDropped) {
  // A 3×3 speck of another hue inside a 20×20 square, and an isolated 3×3 island on "no surface".
  // The edge rule compares the 3×3 median of the colours (lab_colour.h ToEdgeLab8): the speck's
  // corners (4 of 9 speck pixels around them) take the square's colour, so the speck is a plus of
  // 5 pixels and its corners join the square; the island's corners, on the black "no surface"
  // colour but with a surface, join the island through edges only colour separates (step 3), so
  // it stays 9 pixels. Both regions have fewer than 10 pixels.
  cv::Mat colour(30, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(0.0f));
  const cv::Rect square(2, 2, 20, 20), speck(10, 10, 3, 3), island(30, 5, 3, 3);
  colour(square).setTo(cv::Scalar(200, 150, 100));
  depth(square).setTo(0.06f);
  colour(speck).setTo(cv::Scalar(60, 160, 200));
  colour(island).setTo(cv::Scalar(60, 160, 200));
  depth(island).setTo(0.06f);
  RegionLabelerConfig settings;
  settings.min_region_pixels = 10;  // both 9-pixel regions are small

  RegionLabeler merge(settings);
  const RegionMap merged = merge.Label(colour, depth);
  ASSERT_EQ(merged.region_count(), 1);
  EXPECT_EQ(merged.region(1).pixel_count, square.area());
  EXPECT_EQ(merged.region(1).bounds, square);
  EXPECT_EQ(merge.last_report().small_regions_dropped, 1);  // the island: no neighbour
  EXPECT_EQ(merged.RegionAt(island.x, island.y), 0);

  settings.small_regions = SmallRegionPolicy::kDrop;
  RegionLabeler drop(settings);
  const RegionMap dropped = drop.Label(colour, depth);
  ASSERT_EQ(dropped.region_count(), 1);
  constexpr int kSpeckPlus = 5;
  EXPECT_EQ(dropped.region(1).pixel_count, square.area() - kSpeckPlus);
  EXPECT_EQ(dropped.RegionAt(speck.x + 1, speck.y + 1), 0);
  EXPECT_EQ(dropped.RegionAt(speck.x, speck.y), 1);  // a corner of the speck
  EXPECT_EQ(drop.last_report().small_regions_dropped, 2);
  EXPECT_EQ(drop.last_report().dropped_pixels, kSpeckPlus + island.area());

  // min_region_pixels = 1 keeps all three.
  settings.min_region_pixels = 1;
  EXPECT_EQ(RegionLabeler(settings).Label(colour, depth).region_count(), 3);
}

TEST(RegionLabeler, InteriorMaskFollowsTheEdgeRuleExactly) {
  // Random blocky colours and depths, with noise, holes (0), NaN and inf: the vectorised pass
  // must agree pixel for pixel with EdgeTest, the rule's single definition.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> level(0, 255);
  std::normal_distribution<double> jitter(0.0, 4.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int width = 97, height = 61;
  cv::Mat colour(height, width, CV_8UC3), depth(height, width, CV_32FC1);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      std::mt19937 block(static_cast<unsigned>((v / 7) * 1000 + u / 9));
      for (int ch = 0; ch < 3; ++ch) {
        const double base = std::uniform_int_distribution<int>(20, 235)(block);
        colour.at<cv::Vec3b>(v, u)[ch] = static_cast<std::uint8_t>(std::clamp(base + jitter(rng), 0.0, 255.0));
      }
      float z = static_cast<float>(0.05 + 0.002 * ((u / 13 + v / 11) % 3) + 0.0003 * unit(rng));
      const double r = unit(rng);
      if (r < 0.02)
        z = 0.0f;
      else if (r < 0.025)
        z = std::numeric_limits<float>::quiet_NaN();
      else if (r < 0.03)
        z = std::numeric_limits<float>::infinity();
      depth.at<float>(v, u) = z;
    }
  }
  // A depth step equal to its tolerance 0.2 mm + 0.003·0.05 m, where single precision cannot
  // decide and EdgeTest must. (The colour rule is exact integer arithmetic in both.)
  for (int v = 0; v < 4; ++v) {
    colour.at<cv::Vec3b>(v, 5) = colour.at<cv::Vec3b>(v, 6) = cv::Vec3b(90, 90, 90);
    depth.at<float>(v, 5) = 0.05f;
    depth.at<float>(v, 6) = 0.05035f;
  }
  RegionLabeler labeler;
  labeler.Label(colour, depth);
  const EdgeTest edge(labeler.config().edges);
  cv::Mat lab, scratch;
  ToEdgeLab8(colour, lab, scratch);
  auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < width && y < height; };
  int mismatches = 0, creased = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      bool interior = HasSurface(depth.at<float>(v, u));
      const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
      for (int i = 0; i < 4; ++i) {
        const int x = u + du[i], y = v + dv[i];
        if (!in(x, y)) continue;
        if (edge.Separated(lab.ptr<std::uint8_t>(v) + 3 * u, lab.ptr<std::uint8_t>(y) + 3 * x, depth.at<float>(v, u),
                           depth.at<float>(y, x))) {
          interior = false;
        }
        // The crease rule needs the pixels beyond both ends.
        const int bx = u - du[i], by = v - dv[i], fx = x + du[i], fy = y + dv[i];
        if (in(bx, by) && in(fx, fy) &&
            edge.Creased(depth.at<float>(by, bx), depth.at<float>(v, u), depth.at<float>(y, x),
                         depth.at<float>(fy, fx))) {
          interior = false;
          ++creased;
        }
      }
      mismatches += interior != (labeler.interior_mask().at<std::uint8_t>(v, u) != 0);
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(creased, 0);  // the depth blocks' corners bend: the crease rule was exercised
}

TEST(RegionLabeler, EdgeRuleSeesLightnessSaturationAndHueAboveT) {
  // ΔE*ab of 8-bit Lab is exact: 2601·ΔE² = 400·ΔL8² + 2601·(Δa8² + Δb8²) (lab_colour.h). At the
  // threshold T = 6 (2601·36 = 93636): a step of 6 in a8 alone is not separating, 7 is; in L8
  // alone (ΔL* = ΔL8·100/255), 15 is not (ΔE 5.88), 16 is (ΔE 6.27).
  const EdgeTest edge{EdgeTolerances{}};
  const std::uint8_t base[3] = {150, 128, 128};
  const std::uint8_t a6[3] = {150, 134, 128}, a7[3] = {150, 135, 128};
  const std::uint8_t l15[3] = {165, 128, 128}, l16[3] = {166, 128, 128};
  EXPECT_EQ(ScaledDeltaE2(base, a6), 2601 * 36);
  EXPECT_FALSE(edge.ColourSeparated(base, a6));
  EXPECT_TRUE(edge.ColourSeparated(base, a7));
  EXPECT_FALSE(edge.ColourSeparated(base, l15));
  EXPECT_TRUE(edge.ColourSeparated(base, l16));
  EXPECT_FALSE(edge.ColourSeparated(base, base));
  EXPECT_NEAR(DeltaE76(base, l16), 16 * 100.0 / 255.0, 1e-12);
  // The colour pairs, from sRGB: each far above T (its ΔE from the CIE formulas: white
  // 0.9 vs grey 0.5: 37.7; pale yellow vs pink: 16.9; each within 0.8 of those after rounding).
  const cv::Vec3b white = Lab8FromRgb(0.9, 0.9, 0.9), grey = Lab8FromRgb(0.5, 0.5, 0.5);
  const cv::Vec3b pale = Lab8FromRgb(0.95, 0.93, 0.85), pink = Lab8FromRgb(0.85, 0.75, 0.70);
  EXPECT_NEAR(DeltaE76(white.val, grey.val), 37.7, 0.8);
  EXPECT_NEAR(DeltaE76(pale.val, pink.val), 16.9, 0.8);
  EXPECT_TRUE(edge.ColourSeparated(white.val, grey.val));
  EXPECT_TRUE(edge.ColourSeparated(pale.val, pink.val));
  EXPECT_FALSE(edge.DepthSeparated(0.1f, 0.1f + 0.49e-3f));  // tolerance 0.2 mm + 0.3 mm
  EXPECT_TRUE(edge.DepthSeparated(0.1f, 0.1f + 0.51e-3f));
  EXPECT_TRUE(edge.DepthSeparated(0.0f, 0.0f));  // no surface
  EXPECT_TRUE(edge.DepthSeparated(0.1f, std::numeric_limits<float>::quiet_NaN()));
}

TEST(RegionLabeler, SmoothlyShadedTubeIsOneRegion) {
  // A 3 mm-radius tube across the view under the default headlight: lightness falls from full to
  // the ambient floor toward its silhouette, by ≤ T per pixel except at grazing angles, where the
  // depth rule already makes boundary pixels. One region, the tube.
  const std::vector<Shape> smooth = {Capsule(Mm(-20, 0, 60), Mm(20, 0, 60), 3 * kMm, kBrainstem, 1, 0)};
  const View view = Render(smooth, Camera640());
  const RegionMap map = RegionLabeler().Label(view.colour, view.depth);
  ASSERT_EQ(map.region_count(), 1);
  ExpectAccepted(map, view.ids, "smooth tube");
}

TEST(RegionLabeler, IdsFollowRasterOrderAndCallsAreRepeatable) {
  const View view = Render(SurgicalScene(false), Camera640(), Light{}, Look{0.05, 3e-3, 1.5, 9});
  RegionLabeler labeler;
  RegionMap map;
  labeler.Label(view.colour, view.depth, &map);
  // First pixels in raster order carry increasing ids.
  int next = 1;
  int out_of_order = 0;
  for (int v = 0; v < map.labels.rows; ++v) {
    for (int u = 0; u < map.labels.cols; ++u) {
      const int id = map.labels.at<int>(v, u);
      if (id == next) ++next;
      out_of_order += id >= next;
    }
  }
  EXPECT_EQ(out_of_order, 0);
  EXPECT_EQ(next - 1, map.region_count());
  // A second call into the same map gives the same labels; a shallow copy held elsewhere is not
  // overwritten by a call on another view.
  const cv::Mat held = map.labels;
  const cv::Mat snapshot = map.labels.clone();
  labeler.Label(view.colour, view.depth, &map);
  EXPECT_EQ(cv::countNonZero(map.labels != snapshot), 0);
  const View other = Render({Sphere(Mm(0, 0, 60), 5 * kMm, kVessel, 1)}, Camera640());
  labeler.Label(other.colour, other.depth, &map);
  EXPECT_EQ(cv::countNonZero(held != snapshot), 0);
  EXPECT_EQ(map.region_count(), 1);
}

TEST(RegionLabeler, ConfigAndImagesAreValidated) {
  auto with = [](const std::function<void(RegionLabelerConfig&)>& change) {
    RegionLabelerConfig s;
    change(s);
    return InvalidMessage([&] { RegionLabeler labeler(s); });
  };
  const auto contains = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  EXPECT_TRUE(contains(with([](auto& s) { s.edges.delta_e = -0.1; }),
                       "RegionLabelerConfig: edges.delta_e must be in [0, 400]"));
  EXPECT_TRUE(contains(with([](auto& s) { s.edges.delta_e = 401; }), "delta_e"));
  EXPECT_TRUE(contains(with([](auto& s) { s.edges.delta_e = NAN; }), "delta_e"));
  EXPECT_TRUE(contains(with([](auto& s) { s.edges.depth_abs_m = NAN; }), "depth_abs_m"));
  EXPECT_TRUE(contains(with([](auto& s) { s.edges.depth_rel = -1; }), "depth_rel"));
  EXPECT_TRUE(contains(with([](auto& s) { s.min_region_pixels = 0; }), "min_region_pixels"));
  EXPECT_TRUE(contains(with([](auto& s) { s.small_regions = static_cast<SmallRegionPolicy>(7); }), "small_regions"));
  EXPECT_EQ(with([](auto&) {}), "<no throw>");
  EXPECT_TRUE(contains(InvalidMessage([] {
                         EdgeTest e(EdgeTolerances{-1, 0, 0});
                       }),
                       "EdgeTolerances: delta_e must be"));

  RegionLabeler labeler;
  const cv::Mat rgb(4, 5, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat z(4, 5, CV_32FC1, cv::Scalar(0.1f));
  EXPECT_TRUE(contains(InvalidMessage([&] { labeler.Label(cv::Mat(), z); }), "empty"));
  EXPECT_TRUE(contains(InvalidMessage([&] { labeler.Label(cv::Mat(4, 5, CV_8UC1), z); }), "CV_8UC3"));
  EXPECT_TRUE(contains(InvalidMessage([&] { labeler.Label(rgb, cv::Mat(4, 5, CV_64FC1)); }), "CV_32FC1"));
  EXPECT_TRUE(contains(InvalidMessage([&] { labeler.Label(rgb, cv::Mat(5, 4, CV_32FC1)); }), "5x4"));
  EXPECT_TRUE(contains(InvalidMessage([&] { labeler.Label(rgb, z, nullptr); }), "null"));
  // Degenerate sizes work: one pixel, one row, one column.
  EXPECT_EQ(RegionLabeler(RegionLabelerConfig{EdgeTolerances{}, 1, SmallRegionPolicy::kMergeIntoNeighbour})
                .Label(rgb(cv::Rect(0, 0, 1, 1)), z(cv::Rect(0, 0, 1, 1)))
                .region_count(),
            1);
  EXPECT_EQ(labeler.Label(rgb.row(0), z.row(0)).region_count(), 0);  // 5 pixels < 50: dropped, no neighbour
  EXPECT_EQ(RegionLabeler(RegionLabelerConfig{EdgeTolerances{}, 1, SmallRegionPolicy::kMergeIntoNeighbour})
                .Label(rgb.col(2), z.col(2))
                .region(1)
                .pixel_count,
            4);
}

TEST(RegionStats, ComputeRegionStatsRejectsBadLabels) {
  const cv::Mat rgb(3, 3, CV_8UC3, cv::Scalar(9, 9, 9));
  const cv::Mat z(3, 3, CV_32FC1, cv::Scalar(0.1f));
  cv::Mat labels(3, 3, CV_32SC1, cv::Scalar(0));
  labels.at<int>(1, 1) = 2;  // id 1 missing
  EXPECT_NE(InvalidMessage([&] { ComputeRegionStats(labels, rgb, z); }).find("label 1 does not occur"),
            std::string::npos);
  labels.at<int>(1, 1) = -1;
  EXPECT_NE(InvalidMessage([&] { ComputeRegionStats(labels, rgb, z); }).find("negative"), std::string::npos);
  labels.at<int>(1, 1) = 1;
  cv::Mat hole = z.clone();
  hole.at<float>(1, 1) = 0.0f;
  EXPECT_NE(InvalidMessage([&] { ComputeRegionStats(labels, rgb, hole); }).find("no surface"), std::string::npos);
  EXPECT_NE(InvalidMessage([&] { ComputeRegionStats(labels, rgb, z.colRange(0, 2)); }).find("size"), std::string::npos);
  labels.at<int>(1, 1) = 1000;
  EXPECT_NE(InvalidMessage([&] { ComputeRegionStats(labels, rgb, z); }).find("exceeds"), std::string::npos);
}

}  // namespace
}  // namespace hapnav::perception
