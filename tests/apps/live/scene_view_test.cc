#include "apps/live/scene_view.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "sim/io/mesh_writer.h"

namespace hapnav::apps {
namespace {

namespace fs = std::filesystem;
using haptics::Pose;
using haptics::Vec3;

// The camera's pose is a LookAt of millimetre-to-decimetre numbers: a handful of roundings, 1e-9 px.
constexpr double kPixelTol = 1e-9;

TEST(OrbitCamera, LooksAtItsTargetFromItsDistance) {
  OrbitCamera orbit;
  orbit.target_W = Vec3(0.02, 0.003, 0.01);
  const perception::PinholeCamera c = orbit.Camera(480, 480);
  const auto centre = perception::ProjectToPixel(c, orbit.target_W);
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x(), c.intrinsics.cx, kPixelTol);
  EXPECT_NEAR(centre->y(), c.intrinsics.cy, kPixelTol);
  EXPECT_NEAR((c.X_WC.translation() - orbit.target_W).norm(), orbit.distance_m, 1e-12);
  EXPECT_LT(c.near_m, orbit.distance_m);
  EXPECT_GT(c.far_m, orbit.distance_m);
}

TEST(OrbitCamera, OrbitKeepsThePitchOffThePolesAndZoomWithinItsRange) {
  OrbitCamera orbit;
  const double yaw = orbit.yaw_rad;
  orbit.Orbit(100, 0);  // 100 px right: 1 rad about z
  EXPECT_NEAR(orbit.yaw_rad, yaw - 1.0, 1e-12);
  orbit.Orbit(0, 1e6);
  EXPECT_EQ(orbit.pitch_rad, 1.5);
  orbit.Orbit(0, -1e6);
  EXPECT_EQ(orbit.pitch_rad, -1.5);
  const double d = orbit.distance_m;
  orbit.Zoom(1);
  EXPECT_NEAR(orbit.distance_m, 0.85 * d, 1e-15);
  orbit.Zoom(1000);
  EXPECT_EQ(orbit.distance_m, 0.005);
  orbit.Zoom(-1000);
  EXPECT_EQ(orbit.distance_m, 2.0);
}

TEST(OrbitCamera, PanMovesTheTargetWithThePointer) {
  OrbitCamera orbit;
  const perception::PinholeCamera before = orbit.Camera(480, 480);
  const Vec3 p = orbit.target_W;
  orbit.Pan(10, 0, 480);
  // The old target now sits 10 px right of the centre: it moved with the pointer's drag.
  const auto moved = perception::ProjectToPixel(orbit.Camera(480, 480), p);
  ASSERT_TRUE(moved.has_value());
  EXPECT_NEAR(moved->x(), before.intrinsics.cx + 10, 1e-6);
  EXPECT_NEAR(moved->y(), before.intrinsics.cy, 1e-6);
}

// A small arm written in a temporary folder, its files meant to exercise each way a link is drawn:
//  - `base`: a collision box and no visual (drawn: the collision box);
//  - `housing` (revolute joint j1 about z): a visual STL in millimetres with scale 0.001 at an
//    origin off the link's, coloured by its material, and a collision box elsewhere (drawn: the
//    visual mesh only, in its colour);
//  - `tip` (fixed): a collision OBJ in metres and no visual (drawn: the collision mesh);
//  - `broken` (fixed): a visual mesh file that is not a mesh and no collision (left out, one
//    warning);
//  - `patched` (fixed): the same unreadable visual beside a collision box (drawn: the collision
//    box instead, one warning that says so).
class GeneratedArm : public ::testing::Test {
 protected:
  // The housing's mesh: a box x ∈ [0, 40], y ∈ [−5, 5], z ∈ [−10, 20] mm, integers (exact in
  // an STL's floats), off-centre so that a missed scale or origin moves its bounds.
  static constexpr double kLo_mm[3] = {0, -5, -10}, kHi_mm[3] = {40, 5, 20};
  static constexpr double kScale = 0.001;
  static constexpr double kVisualYaw = 0.5;
  const Vec3 kVisualXyz{0.01, 0.0, 0.02};
  const Vec3 kCollisionXyz{-0.08, 0.0, 0.0};  // the housing's collision box, not drawn
  const Vec3 kTipHalf{0.004, 0.004, 0.004};

  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hapnav_scene_view_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // The box as an ASCII STL in mm: MakeBoxMesh's outward triangles, moved to [lo, hi].
    const Vec3 lo(kLo_mm[0], kLo_mm[1], kLo_mm[2]), hi(kHi_mm[0], kHi_mm[1], kHi_mm[2]);
    const haptics::TriangleMesh box = haptics::MakeBoxMesh(0.5 * (hi - lo));
    std::ofstream stl(dir_ / "housing_mm.stl");
    stl << "solid housing\n";
    for (const auto& t : box.triangles) {
      stl << "facet normal 0 0 0\nouter loop\n";
      for (int c = 0; c < 3; ++c) {
        const Vec3 v = box.vertices[static_cast<std::size_t>(t[c])] + 0.5 * (hi + lo);
        stl << "vertex " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
      }
      stl << "endloop\nendfacet\n";
    }
    stl << "endsolid housing\n";
    stl.close();
    sim::WriteObj(haptics::MakeBoxMesh(kTipHalf), "tip", dir_ / "tip.obj");
    std::ofstream(dir_ / "broken.stl") << "this is not a mesh\n";
    const std::string inertial =
        "<inertial><mass value=\"0.1\"/><inertia ixx=\"1e-4\" iyy=\"1e-4\" izz=\"1e-4\" ixy=\"0\" ixz=\"0\" "
        "iyz=\"0\"/></inertial>";
    std::ofstream urdf(dir_ / "arm.urdf");
    urdf << "<robot name=\"generated\">\n"
         << "<link name=\"base\"><collision><geometry><box size=\"0.02 0.02 0.02\"/></geometry></collision></link>\n"
         << "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"housing\"/>"
         << "<origin xyz=\"0 0 0.05\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" "
            "velocity=\"1\"/></joint>\n"
         << "<link name=\"housing\">" << inertial << "<visual><origin xyz=\"" << kVisualXyz.transpose()
         << "\" rpy=\"0 0 " << kVisualYaw << "\"/><geometry><mesh filename=\"housing_mm.stl\" scale=\"" << kScale << ' '
         << kScale << ' ' << kScale << "\"/></geometry><material name=\"copper\"><color rgba=\"0.75 0.375 0.25 1\"/>"
         << "</material></visual>"
         << "<collision><origin xyz=\"" << kCollisionXyz.transpose()
         << "\"/><geometry><box size=\"0.01 0.01 0.01\"/></geometry></collision></link>\n"
         << "<joint name=\"j2\" type=\"fixed\"><parent link=\"housing\"/><child link=\"tip\"/>"
         << "<origin xyz=\"0 0 0.1\"/></joint>\n"
         << "<link name=\"tip\">" << inertial
         << "<collision><geometry><mesh filename=\"tip.obj\"/></geometry></collision></link>\n"
         << "<joint name=\"j3\" type=\"fixed\"><parent link=\"housing\"/><child link=\"broken\"/>"
         << "<origin xyz=\"0 0.05 0\"/></joint>\n"
         << "<link name=\"broken\">" << inertial
         << "<visual><geometry><mesh filename=\"broken.stl\"/></geometry></visual></link>\n"
         << "<joint name=\"j4\" type=\"fixed\"><parent link=\"housing\"/><child link=\"patched\"/>"
         << "<origin xyz=\"0 -0.05 0\"/></joint>\n"
         << "<link name=\"patched\">" << inertial
         << "<visual><geometry><mesh filename=\"broken.stl\"/></geometry></visual>"
         << "<collision><geometry><box size=\"0.005 0.005 0.005\"/></geometry></collision></link>\n"
         << "</robot>\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The arm's base, off the world's origin and turned, so that a missed X_WB shows.
  static Pose Base() {
    Pose X_WB = Pose::Identity();
    X_WB.translation() = Vec3(0.1, -0.2, 0.3);
    X_WB.linear() = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
    return X_WB;
  }
  // The housing's mesh corners in the world, from the URDF's numbers alone: X_WB · X_WL(q) · the
  // visual's origin · (scale × the file's corner in mm).
  std::vector<Vec3> HousingCorners_W(const sim::RobotModel& model, const std::vector<double>& q) const {
    Pose X_LG = Pose::Identity();
    X_LG.translation() = kVisualXyz;
    X_LG.linear() = Eigen::AngleAxisd(kVisualYaw, Vec3::UnitZ()).toRotationMatrix();
    const Pose X_WG = Base() * sim::LinkPoses(model, q)[static_cast<std::size_t>(model.FindLink("housing"))] * X_LG;
    std::vector<Vec3> corners;
    for (int i = 0; i < 8; ++i) {
      const Vec3 c_mm((i & 1) ? kHi_mm[0] : kLo_mm[0], (i & 2) ? kHi_mm[1] : kLo_mm[1],
                      (i & 4) ? kHi_mm[2] : kLo_mm[2]);
      corners.push_back(X_WG * (kScale * c_mm));
    }
    return corners;
  }

  fs::path dir_;
};

// Bounds of points: (min, max).
std::pair<Vec3, Vec3> Bounds(const std::vector<Vec3>& points) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

std::vector<Vec3> World(const ArmPart& part, const Pose& X_WO) {
  std::vector<Vec3> out;
  for (const Vec3& v : part.mesh.vertices) out.push_back(X_WO * v);
  return out;
}

const ArmPart* FindPart(const SceneView& view, const sim::RobotModel& model, const std::string& link) {
  for (const ArmPart& p : view.parts())
    if (p.link == model.FindLink(link)) return &p;
  return nullptr;
}

TEST_F(GeneratedArm, DrawsTheVisualMeshScaledAtItsLinkPoseAndTheCollisionWhereNoVisual) {
  const sim::RobotModel model = sim::LoadRobotModel(dir_ / "arm.urdf");
  const SceneView view({}, model, Base(), haptics::ToolShape{}, 32, 32, /*idle=*/false);
  // base: its collision box; housing: its visual mesh (not its collision box); tip: its collision
  // OBJ; broken: nothing, said once with the file's name; patched: its collision box, said once.
  ASSERT_EQ(view.parts().size(), 4u);
  const ArmPart* base = FindPart(view, model, "base");
  const ArmPart* housing = FindPart(view, model, "housing");
  const ArmPart* tip = FindPart(view, model, "tip");
  const ArmPart* patched = FindPart(view, model, "patched");
  ASSERT_TRUE(base && housing && tip && patched);
  EXPECT_FALSE(patched->visual);
  EXPECT_EQ(patched->kind, sim::RobotGeometry::kBox);
  EXPECT_EQ(FindPart(view, model, "broken"), nullptr);
  EXPECT_FALSE(base->visual);
  EXPECT_EQ(base->kind, sim::RobotGeometry::kBox);
  EXPECT_TRUE(housing->visual);
  EXPECT_EQ(housing->kind, sim::RobotGeometry::kMesh);
  // Its material's colour (exact in float: multiples of 1/8); every other part the default grey.
  EXPECT_EQ(housing->albedo, Eigen::Vector3f(0.75f, 0.375f, 0.25f));
  for (const ArmPart* p : {base, tip, patched}) EXPECT_EQ(p->albedo, ArmPart::kArmGrey);
  EXPECT_EQ(housing->mesh_file.filename(), "housing_mm.stl");
  // The STL's 12 facets, their 36 corners welded into the box's 8.
  EXPECT_EQ(housing->mesh.triangles.size(), 12u);
  EXPECT_EQ(housing->mesh.vertices.size(), 8u);
  EXPECT_FALSE(tip->visual);
  EXPECT_EQ(tip->kind, sim::RobotGeometry::kMesh);
  EXPECT_EQ(tip->mesh.triangles.size(), haptics::MakeBoxMesh(kTipHalf).triangles.size());
  ASSERT_EQ(view.warnings().size(), 2u);
  EXPECT_NE(view.warnings()[0].find("link 'broken' <visual>"), std::string::npos) << view.warnings()[0];
  EXPECT_NE(view.warnings()[0].find((dir_ / "broken.stl").string()), std::string::npos) << view.warnings()[0];
  EXPECT_NE(view.warnings()[0].find("not drawn"), std::string::npos) << view.warnings()[0];
  EXPECT_NE(view.warnings()[1].find("link 'patched' <visual>"), std::string::npos) << view.warnings()[1];
  EXPECT_NE(view.warnings()[1].find("<collision> geometry instead"), std::string::npos) << view.warnings()[1];

  // Where the view puts the housing's triangles at q = (0.7): the corners the URDF's numbers give.
  // The file's corners are integers in mm, exact in float; scaling, the origin and three poses are
  // each a few double roundings of coordinates below 0.5 m (≈ 1e-16 m each), and welding keeps
  // exactly equal corners: 1e-12 m bounds it all with room.
  constexpr double kTol_m = 1e-12;
  const std::vector<double> q = {0.7, 0, 0, 0};
  const std::vector<Pose> X_WO = view.PartPoses(q);
  ASSERT_EQ(X_WO.size(), view.parts().size());
  const std::size_t h = static_cast<std::size_t>(housing - view.parts().data());
  const auto [lo, hi] = Bounds(World(*housing, X_WO[h]));
  const auto [want_lo, want_hi] = Bounds(HousingCorners_W(model, q));
  EXPECT_LT((lo - want_lo).cwiseAbs().maxCoeff(), kTol_m) << lo.transpose() << " vs " << want_lo.transpose();
  EXPECT_LT((hi - want_hi).cwiseAbs().maxCoeff(), kTol_m) << hi.transpose() << " vs " << want_hi.transpose();
  // The size the scale gives: the file's 40 × 10 × 30 mm box is 40 × 10 × 30 mm in the link frame.
  const auto [mlo, mhi] = Bounds(housing->mesh.vertices);
  EXPECT_LT(((mhi - mlo) - kScale * Vec3(40, 10, 30)).cwiseAbs().maxCoeff(), kTol_m);
}

TEST_F(GeneratedArm, AnOffscreenFrameShowsTheMeshWhereItIsAndNothingWhereNoPartIs) {
  const sim::RobotModel model = sim::LoadRobotModel(dir_ / "arm.urdf");
  constexpr int kSize = 160;
  // Not SCHED_IDLE: under ctest -j2 an idle thread might wait for a free core for minutes.
  SceneView view({}, model, Base(), haptics::ToolShape{}, kSize, kSize, /*idle=*/false);
  const std::vector<double> q = {0.7, 0, 0, 0};
  const std::vector<Vec3> corners = HousingCorners_W(model, q);
  Vec3 centre_W = Vec3::Zero();
  for (const Vec3& c : corners) centre_W += c / 8.0;
  OrbitCamera orbit;
  orbit.target_W = centre_W;
  orbit.distance_m = 0.35;
  const perception::PinholeCamera camera = orbit.Camera(kSize, kSize);
  // The tool far beyond the far plane (20 × 0.35 + 1 m): out of the frame.
  Pose X_WT = Pose::Identity();
  X_WT.translation() = Vec3(0, 0, 100);
  view.Request(camera, q, X_WT, {});
  cv::Mat rgb;
  perception::PinholeCamera got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!view.TakeFrame(&rgb, &got)) {
    ASSERT_EQ(view.error(), "");
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no frame in 120 s";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(rgb.rows, kSize);
  ASSERT_EQ(rgb.type(), CV_8UC3);

  // An arm pixel has at least ambient × albedo = 0.35 × 0.55 of full scale in red (≈ 49 levels;
  // the grey's red is 0.55, the housing's material 0.75),
  // the background 0.05 (≈ 13): the midpoint, 31, tells them apart.
  constexpr int kArm = 31;
  const auto is_arm = [&](int u, int v) { return rgb.at<cv::Vec3b>(v, u)[0] >= kArm; };
  // Each drawn part's projected bounds, 1 px wider for the rasteriser's sub-pixel rounding: a
  // convex part's pixels lie within its projected corners' bounds.
  struct Box {
    double u0, v0, u1, v1;
  };
  std::vector<Box> boxes;
  const std::vector<Pose> X_WO = view.PartPoses(q);
  for (std::size_t p = 0; p < view.parts().size(); ++p) {
    Box b{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (const Vec3& v : World(view.parts()[p], X_WO[p])) {
      const auto px = perception::ProjectToPixel(camera, v);
      ASSERT_TRUE(px.has_value());
      b = {std::min(b.u0, px->x() - 1), std::min(b.v0, px->y() - 1), std::max(b.u1, px->x() + 1),
           std::max(b.v1, px->y() + 1)};
    }
    boxes.push_back(b);
  }
  const auto in_a_part = [&](double u, double v) {
    for (const Box& b : boxes)
      if (u >= b.u0 && u <= b.u1 && v >= b.v0 && v <= b.v1) return true;
    return false;
  };
  int arm_pixels = 0, stray = 0;
  for (int v = 0; v < kSize; ++v) {
    for (int u = 0; u < kSize; ++u) {
      if (!is_arm(u, v)) continue;
      ++arm_pixels;
      if (!in_a_part(u, v)) ++stray;
    }
  }
  EXPECT_GT(arm_pixels, 0);
  EXPECT_EQ(stray, 0) << "arm pixels where no drawn part projects (the housing's collision box?)";
  // The mesh's centre (inside the box, so inside its silhouette) is an arm pixel.
  const auto c = perception::ProjectToPixel(camera, centre_W);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(is_arm(static_cast<int>(std::lround(c->x())), static_cast<int>(std::lround(c->y()))));
  // The housing's collision box, which is not drawn, projects off every drawn part: background.
  const Vec3 collision_W =
      Base() * sim::LinkPoses(model, q)[static_cast<std::size_t>(model.FindLink("housing"))] * kCollisionXyz;
  const auto k = perception::ProjectToPixel(camera, collision_W);
  ASSERT_TRUE(k.has_value());
  ASSERT_TRUE(k->x() >= 0 && k->x() < kSize && k->y() >= 0 && k->y() < kSize) << k->transpose();
  ASSERT_FALSE(in_a_part(k->x(), k->y())) << "the test's layout puts the collision box behind a drawn part";
  EXPECT_FALSE(is_arm(static_cast<int>(std::lround(k->x())), static_cast<int>(std::lround(k->y()))));
}

// The real KUKA iiwa: every link has a visual OBJ and a collision STL; the view draws the visuals,
// every triangle sim::LoadGeometryMesh reads of them.
TEST(SceneViewRealArm, DrawsTheKukaVisualMeshesAsTheLoaderReadsThem) {
  const fs::path urdf = fs::path(HAPNAV_REAL_DATA_DIR) / "kuka_iiwa/model.urdf";
  if (!fs::exists(urdf)) GTEST_SKIP() << "real data absent: " << urdf << " (../shared/data/real not checked out)";
  const sim::RobotModel model = sim::LoadRobotModel(urdf);
  const SceneView view({}, model, Pose::Identity(), haptics::ToolShape{}, 32, 32, /*idle=*/false);
  EXPECT_TRUE(view.warnings().empty());
  ASSERT_EQ(view.parts().size(), model.links.size());
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const ArmPart& part = view.parts()[l];
    EXPECT_EQ(part.link, static_cast<int>(l));
    EXPECT_TRUE(part.visual);
    EXPECT_EQ(part.mesh_file.extension(), ".obj");
    const sim::LoadedMesh loaded = sim::LoadGeometryMesh(model.links[l].visuals[0]);
    EXPECT_EQ(part.mesh.triangles.size(), loaded.mesh.triangles.size()) << part.mesh_file;
    EXPECT_EQ(part.mesh.vertices, loaded.mesh.vertices) << part.mesh_file;
    EXPECT_GT(part.mesh.triangles.size(), 100u) << part.mesh_file;  // a real mesh, not a placeholder
  }
  // Each part where its link and the OBJ's own numbers put it, at a pose with every joint turned:
  // the bounds of the file's `v` lines (read here, in double) through X_WL · X_LG. assimp reads
  // them as floats (2⁻²⁴ relative: below 1e-7 m on coordinates within 1.5 m), and the poses add a
  // few double roundings: 1e-6 m bounds it.
  constexpr double kTol_m = 1e-6;
  std::vector<double> q(model.joints.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = 0.3 + 0.1 * static_cast<double>(j);
  const std::vector<Pose> X_WL = sim::LinkPoses(model, q);
  const std::vector<Pose> X_WO = view.PartPoses(q);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const ArmPart& part = view.parts()[l];
    std::ifstream obj(part.mesh_file);
    std::vector<Vec3> file_W;
    for (std::string line; std::getline(obj, line);) {
      if (line.rfind("v ", 0) != 0) continue;
      std::istringstream in(line.substr(2));
      Vec3 v;
      in >> v.x() >> v.y() >> v.z();
      file_W.push_back(X_WL[l] * model.links[l].visuals[0].X_LG * v);
    }
    ASSERT_FALSE(file_W.empty()) << part.mesh_file;
    const auto [lo, hi] = Bounds(World(part, X_WO[l]));
    const auto [want_lo, want_hi] = Bounds(file_W);
    EXPECT_LT((lo - want_lo).cwiseAbs().maxCoeff(), kTol_m) << part.mesh_file;
    EXPECT_LT((hi - want_hi).cwiseAbs().maxCoeff(), kTol_m) << part.mesh_file;
  }
}

// A screenshot's wait: nothing to wait for before a request; after two, the thread (SCHED_IDLE
// until the wait raises it, which under ctest -j2 may not run it for minutes) draws the newest.
TEST_F(GeneratedArm, WaitForNewestDrawsTheLatestRequestEvenFromAnIdleThread) {
  const sim::RobotModel model = sim::LoadRobotModel(dir_ / "arm.urdf");
  constexpr int kSize = 32;
  SceneView view({}, model, Base(), haptics::ToolShape{}, kSize, kSize, /*idle=*/true);
  EXPECT_FALSE(view.WaitForNewest(0.0));
  const std::vector<double> q = {0.7, 0, 0, 0};
  OrbitCamera orbit;
  orbit.distance_m = 0.35;
  view.Request(orbit.Camera(kSize, kSize), q, Pose::Identity(), {});
  orbit.distance_m = 0.5;
  const perception::PinholeCamera newest = orbit.Camera(kSize, kSize);
  view.Request(newest, q, Pose::Identity(), {});
  ASSERT_TRUE(view.WaitForNewest(120.0)) << view.error();
  cv::Mat rgb;
  perception::PinholeCamera got;
  ASSERT_TRUE(view.TakeFrame(&rgb, &got));
  EXPECT_TRUE(got.X_WC.isApprox(newest.X_WC, 0.0)) << "the frame is not of the newest request";
  EXPECT_GE(view.frames(), 1);
}

}  // namespace
}  // namespace hapnav::apps
