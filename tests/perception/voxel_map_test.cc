#include "perception/voxel_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "haptics/connected_objects.h"
#include "haptics/label_volume.h"
#include "haptics/triangle_mesh.h"
#include "haptics/untouchable_field.h"
#include "haptics/voxel_distance_field.h"
#include "haptics/voxelize.h"
#include "perception/click_marker.h"
#include "perception/offscreen_renderer.h"
#include "perception/region_labeler.h"

namespace hapnav::perception {
namespace {

constexpr double kMm = 1e-3;
constexpr double kVoxel_m = 0.4e-3;

// Camera at the world origin looking along +z; 200×150 px, f = 250 px.
PinholeCamera SceneCamera() {
  PinholeCamera camera;
  camera.intrinsics = {200, 150, 250.0, 250.0, 99.5, 74.5};
  camera.near_m = 0.01;
  camera.far_m = 0.5;
  return camera;
}

// Three objects, apart in the image (background between them) and in 3D (≥ 5 mm, far beyond the
// 1.5-diagonal search radius of 1.04 mm):
//   id 1, red sphere r 8 mm at z 80 mm: radius 25 px in the image, voxel label 1;
//   id 2, green box, half 6 mm, turned 20° about y and 15° about x, at z 85 mm: voxel label 2;
//   id 3, blue sphere r 6 mm at z 72 mm: 21 px radius, rendered but NOT voxelised (empty space).
struct Scene {
  std::vector<RenderObject> objects;
  RenderedView view;
  haptics::LabelVolume volume{haptics::Index3(125, 55, 75), Vec3(-25 * kMm, -16 * kMm, 68 * kMm),
                              Vec3::Constant(kVoxel_m)};
  haptics::ObjectMap object_map;
  std::vector<int> object_of_render_id;  // render id → ObjectMap id (0: none)
};

RenderObject Object(haptics::TriangleMesh mesh, const Pose& X_WO, const Eigen::Vector3f& albedo, std::uint16_t id) {
  RenderObject o;
  o.mesh = std::move(mesh);
  o.X_WO = X_WO;
  o.albedo = albedo;
  o.object_id = id;
  return o;
}

const Scene& TheScene() {
  static const Scene* scene = [] {
    auto* s = new Scene;
    Pose a = Pose::Identity();
    a.translation() = Vec3(-14 * kMm, -4 * kMm, 80 * kMm);
    Pose b = Pose::Identity();
    b.linear() = (Eigen::AngleAxisd(0.35, Vec3::UnitY()) * Eigen::AngleAxisd(0.26, Vec3::UnitX())).toRotationMatrix();
    b.translation() = Vec3(12 * kMm, -6 * kMm, 85 * kMm);
    Pose c = Pose::Identity();
    c.translation() = Vec3(0.0, 14 * kMm, 72 * kMm);
    s->objects.push_back(Object(haptics::MakeUvSphereMesh(8 * kMm, 64, 32), a, {0.8f, 0.2f, 0.2f}, 1));
    s->objects.push_back(Object(haptics::MakeBoxMesh(Vec3::Constant(6 * kMm)), b, {0.2f, 0.7f, 0.3f}, 2));
    s->objects.push_back(Object(haptics::MakeUvSphereMesh(6 * kMm, 64, 32), c, {0.2f, 0.3f, 0.8f}, 3));
    for (int i = 0; i < 2; ++i) {
      const RenderObject& o = s->objects[static_cast<std::size_t>(i)];
      haptics::VoxelizeMeshInto(haptics::TransformMesh(o.mesh, o.X_WO), o.object_id, &s->volume);
    }
    s->object_map = haptics::FindObjects(s->volume);
    s->object_of_render_id.assign(4, 0);
    for (const haptics::VolumeObject& obj : s->object_map.objects) {
      s->object_of_render_id[static_cast<std::size_t>(obj.label)] = obj.id;
    }
    OffscreenRenderer renderer(200, 150);
    renderer.SetObjects(s->objects);
    s->view = renderer.Render(SceneCamera(), LightConfig{});
    return s;
  }();
  return *scene;
}

// The region overlapping most of render object `id`'s pixels, with its IoU against them.
struct Match {
  int region_id = 0;
  int truth_pixels = 0;
  double iou = 0.0;
};
Match BestRegion(const RegionMap& regions, const cv::Mat& ids, int id) {
  std::vector<int> overlap(static_cast<std::size_t>(regions.region_count()) + 1, 0);
  Match m;
  for (int v = 0; v < ids.rows; ++v) {
    for (int u = 0; u < ids.cols; ++u) {
      if (ids.at<std::uint16_t>(v, u) != id) continue;
      ++m.truth_pixels;
      ++overlap[static_cast<std::size_t>(regions.labels.at<int>(v, u))];
    }
  }
  for (int r = 1; r <= regions.region_count(); ++r) {
    if (overlap[static_cast<std::size_t>(r)] > (m.region_id ? overlap[static_cast<std::size_t>(m.region_id)] : 0)) {
      m.region_id = r;
    }
  }
  if (m.region_id != 0) {
    const int inter = overlap[static_cast<std::size_t>(m.region_id)];
    m.iou = static_cast<double>(inter) / (m.truth_pixels + regions.region(m.region_id).pixel_count - inter);
  }
  return m;
}

struct Fields {
  haptics::UntouchableField field;
  std::unordered_map<int, int> index_of_object;
};
std::unique_ptr<Fields> MakeFields(const Scene& s) {
  auto f = std::make_unique<Fields>();
  for (const haptics::VolumeObject& obj : s.object_map.objects) {
    auto field = std::make_shared<haptics::VoxelDistanceField>(
        haptics::VoxelDistanceField::FromObject(s.volume, s.object_map, obj.id));
    f->index_of_object[obj.id] = f->field.AddObject(field, "object " + std::to_string(obj.id));
  }
  return f;
}

TEST(VoxelMapTest, SceneHasTwoVoxelObjects) {
  const Scene& s = TheScene();
  ASSERT_EQ(s.object_map.objects.size(), 2u);
  EXPECT_NE(s.object_of_render_id[1], 0);
  EXPECT_NE(s.object_of_render_id[2], 0);
}

// Share: a pixel of an object's own surface lies within one voxel diagonal of an inside voxel
// centre (voxel_map.h), and the search radius is 1.5 diagonals, so every such pixel meets its
// object; the objects are apart in the image, so no region holds another object's surface. Only
// grazing silhouette pixels (depth rounding ≲ 1 µm, far below 0.4 mm) could miss: 0.9 is margin.
// IoU: the labeler covers each object to its silhouette (region_labeler.h step 3), so errors are
// confined to a one-pixel silhouette ring at most: IoU ≥ 1 − 2/R for a disc of radius R px,
// ≥ 0.9 for R ≥ 20 px (the smallest object here has R ≈ 21 px).
TEST(VoxelMapTest, RegionsLinkToTheirObjects) {
  const Scene& s = TheScene();
  RegionLabeler labeler;
  const RegionMap regions = labeler.Label(s.view.colour, s.view.depth);
  const VoxelMap map = BuildVoxelMap(regions, s.view.depth, SceneCamera(), s.volume, s.object_map);
  ASSERT_EQ(map.links.size(), static_cast<std::size_t>(regions.region_count()));
  for (int id = 1; id <= 3; ++id) {
    SCOPED_TRACE("render object " + std::to_string(id));
    const Match m = BestRegion(regions, s.view.object_ids, id);
    ASSERT_GE(m.truth_pixels, 200);
    ASSERT_NE(m.region_id, 0);
    EXPECT_GE(m.iou, 0.9);
    const RegionLink& link = map.link(m.region_id);
    EXPECT_EQ(link.pixel_count, regions.region(m.region_id).pixel_count);
    EXPECT_EQ(link.no_depth_pixels, 0);
    EXPECT_EQ(link.object_pixels + link.empty_space_pixels, link.pixel_count);
    if (id == 3) {
      EXPECT_TRUE(link.objects.empty());
      EXPECT_EQ(link.empty_space_pixels, link.pixel_count);
      continue;
    }
    ASSERT_FALSE(link.objects.empty());
    EXPECT_EQ(link.objects.front().object_id, s.object_of_render_id[static_cast<std::size_t>(id)]);
    EXPECT_GE(static_cast<double>(link.objects.front().pixel_count) / link.pixel_count, 0.9);
  }
}

TEST(VoxelMapTest, ClickMarksAndReleasesExactlyThatObject) {
  const Scene& s = TheScene();
  RegionLabeler labeler;
  const RegionMap regions = labeler.Label(s.view.colour, s.view.depth);
  const VoxelMap map = BuildVoxelMap(regions, s.view.depth, SceneCamera(), s.volume, s.object_map);
  auto f = MakeFields(s);
  ClickMarker marker(map, f->field, f->index_of_object);
  for (int id = 1; id <= 2; ++id) {
    SCOPED_TRACE("render object " + std::to_string(id));
    const Match m = BestRegion(regions, s.view.object_ids, id);
    ASSERT_GE(m.truth_pixels, 200);
    const cv::Point click = regions.region(m.region_id).representative;
    ASSERT_EQ(s.view.object_ids.at<std::uint16_t>(click.y, click.x), id);  // inside the object
    const int object = s.object_of_render_id[static_cast<std::size_t>(id)];
    const int index = f->index_of_object.at(object);

    const ClickResult first = marker.Click(click.x, click.y);
    EXPECT_EQ(first.outcome, ClickOutcome::kMarked) << first.message;
    EXPECT_TRUE(first.changed());
    EXPECT_EQ(first.object_id, object);
    EXPECT_EQ(first.field_index, index);
    EXPECT_TRUE(f->field.IsMarked(index));
    EXPECT_EQ(f->field.marked_count(), 1);

    const ClickResult second = marker.Click(click.x, click.y);
    EXPECT_EQ(second.outcome, ClickOutcome::kReleased) << second.message;
    EXPECT_FALSE(f->field.IsMarked(index));
    EXPECT_EQ(f->field.marked_count(), 0);
  }
}

TEST(VoxelMapTest, BackgroundAndEmptySpaceChangeNothing) {
  const Scene& s = TheScene();
  RegionLabeler labeler;
  const RegionMap regions = labeler.Label(s.view.colour, s.view.depth);
  const VoxelMap map = BuildVoxelMap(regions, s.view.depth, SceneCamera(), s.volume, s.object_map);
  auto f = MakeFields(s);
  f->field.Mark(0);  // a marked object must stay marked through refused clicks
  ClickMarker marker(map, f->field, f->index_of_object);

  ASSERT_EQ(s.view.object_ids.at<std::uint16_t>(0, 0), 0);
  const ClickResult background = marker.Click(0, 0);
  EXPECT_EQ(background.outcome, ClickOutcome::kBackground);
  EXPECT_FALSE(background.changed());
  EXPECT_NE(background.message.find("background"), std::string::npos) << background.message;

  const Match empty = BestRegion(regions, s.view.object_ids, 3);
  const cv::Point click = regions.region(empty.region_id).representative;
  const ClickResult space = marker.Click(click.x, click.y);
  EXPECT_EQ(space.outcome, ClickOutcome::kEmptySpace);
  EXPECT_FALSE(space.changed());
  EXPECT_NE(space.message.find("empty space"), std::string::npos) << space.message;

  EXPECT_TRUE(f->field.IsMarked(0));
  EXPECT_FALSE(f->field.IsMarked(1));
  EXPECT_EQ(f->field.marked_count(), 1);

  EXPECT_THROW(marker.Click(-1, 0), std::out_of_range);
  EXPECT_THROW(marker.Click(0, 150), std::out_of_range);
}

// A region joined across both voxel objects (labels forced, not from the labeler): its leading
// object holds roughly its area share, ≈ 0.5–0.65 here, so a threshold above that share must
// refuse the click.
TEST(VoxelMapTest, SplitRegionWithoutClearWinnerChangesNothing) {
  const Scene& s = TheScene();
  RegionMap regions;
  regions.labels = cv::Mat(s.view.object_ids.size(), CV_32SC1, cv::Scalar(0));
  for (int v = 0; v < regions.labels.rows; ++v) {
    for (int u = 0; u < regions.labels.cols; ++u) {
      const int id = s.view.object_ids.at<std::uint16_t>(v, u);
      if (id == 1 || id == 2) regions.labels.at<int>(v, u) = 1;
    }
  }
  regions.regions = ComputeRegionStats(regions.labels, s.view.colour, s.view.depth);
  const VoxelMap map = BuildVoxelMap(regions, s.view.depth, SceneCamera(), s.volume, s.object_map);
  const RegionLink& link = map.link(1);
  ASSERT_EQ(link.objects.size(), 2u);
  const double share = static_cast<double>(link.objects.front().pixel_count) / link.object_pixels;
  ASSERT_LT(share, 0.95);

  auto f = MakeFields(s);
  ClickConfig settings;
  settings.min_share = std::max(0.6, share + 0.05);
  ClickMarker marker(map, f->field, f->index_of_object, settings);
  const cv::Point click = regions.region(1).representative;
  const ClickResult r = marker.Click(click.x, click.y);
  EXPECT_EQ(r.outcome, ClickOutcome::kNoWinner);
  EXPECT_NE(r.message.find("no clear winner"), std::string::npos) << r.message;
  EXPECT_EQ(f->field.marked_count(), 0);
  EXPECT_EQ(marker.winner(1), 0);
}

TEST(VoxelMapTest, Deterministic) {
  const Scene& s = TheScene();
  RegionLabeler a, b;
  const VoxelMap first =
      BuildVoxelMap(a.Label(s.view.colour, s.view.depth), s.view.depth, SceneCamera(), s.volume, s.object_map);
  const VoxelMap second =
      BuildVoxelMap(b.Label(s.view.colour, s.view.depth), s.view.depth, SceneCamera(), s.volume, s.object_map);
  EXPECT_EQ(first.links, second.links);
  EXPECT_EQ(cv::countNonZero(first.regions.labels != second.regions.labels), 0);
}

TEST(VoxelMapTest, RejectsBadInput) {
  const Scene& s = TheScene();
  RegionLabeler labeler;
  const RegionMap regions = labeler.Label(s.view.colour, s.view.depth);
  PinholeCamera wrong = SceneCamera();
  wrong.intrinsics.width = 201;
  EXPECT_THROW(BuildVoxelMap(regions, s.view.depth, wrong, s.volume, s.object_map), std::invalid_argument);
  EXPECT_THROW(BuildVoxelMap(regions, cv::Mat(150, 200, CV_64FC1), SceneCamera(), s.volume, s.object_map),
               std::invalid_argument);
  VoxelMapConfig bad;
  bad.search_radius_voxel_diagonals = -1.0;
  EXPECT_THROW(BuildVoxelMap(regions, s.view.depth, SceneCamera(), s.volume, s.object_map, bad), std::invalid_argument);
  const VoxelMap map = BuildVoxelMap(regions, s.view.depth, SceneCamera(), s.volume, s.object_map);
  haptics::UntouchableField field;
  EXPECT_THROW(ClickMarker(map, field, {{1, 0}}), std::invalid_argument);  // no field index 0
  EXPECT_THROW(ClickMarker(map, field, {{7, 0}}), std::invalid_argument);  // no object 7
  EXPECT_THROW(map.link(0), std::out_of_range);
}

}  // namespace
}  // namespace hapnav::perception
