#pragma once
// The live window's free 3D view (docs/live.md "The 3D view"): the tissue as the microscope sees
// it (its untouchable objects tinted), the slave arm's links (their URDF visual geometries, or
// their collision ones for a link without a visual: boxes, cylinders, spheres and mesh files) at
// the joint positions of the latest tick, and the tool — drawn by the
// offscreen renderer (perception/offscreen_renderer.h, EGL) on a thread of its own, so that its
// context never meets the window's and a slow frame never holds up the window. The window asks
// for frames (Request: the latest wins) and takes them when they are ready (TakeFrame).
//
// OrbitCamera is the view's camera: it turns about a target point (yaw about the world's z,
// pitch above the xy plane), pans the target in the image plane and zooms by distance.

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "haptics/tool_shape.h"
#include "perception/offscreen_renderer.h"
#include "perception/pinhole_camera.h"
#include "sim/robot/robot_model.h"

namespace hapnav::apps {

struct OrbitCamera {
  haptics::Vec3 target_W = haptics::Vec3::Zero();
  double yaw_rad = -2.2;     ///< about the world's z, from +x
  double pitch_rad = 0.6;    ///< above the world's xy plane, in (−π/2, π/2)
  double distance_m = 0.12;  ///< from the target, > 0
  double fov_y_rad = 0.7;

  /// The camera for a width × height image (near 5 % of the distance, far 20× it).
  perception::PinholeCamera Camera(int width, int height) const;
  /// Left drag: turn by the pointer's motion (0.01 rad a pixel), the pitch kept within ±1.5 rad.
  void Orbit(double dx_px, double dy_px);
  /// Right drag: move the target with the pointer in the image plane at the target's depth.
  void Pan(double dx_px, double dy_px, int height);
  /// Wheel: each notch forward brings the camera 15 % nearer, within [5 mm, 2 m].
  void Zoom(double notches);
};

/// One drawn part of the arm: a URDF geometry of a link as a triangle mesh in a frame O fixed to
/// the link.
struct ArmPart {
  int link = -1;        ///< index into RobotModel::links
  bool visual = false;  ///< a <visual> geometry; false: a <collision> one (no visual, or one unreadable)
  sim::RobotGeometry::Kind kind = sim::RobotGeometry::kBox;
  std::filesystem::path mesh_file;                 ///< kMesh: the file drawn
  haptics::TriangleMesh mesh;                      ///< in O, metres
  haptics::Pose X_LO = haptics::Pose::Identity();  ///< O in the link frame
  /// Its colour (rgb in [0, 1]): the visual's URDF material colour, or kArmGrey without one.
  Eigen::Vector3f albedo = kArmGrey;
  static inline const Eigen::Vector3f kArmGrey{0.55f, 0.57f, 0.62f};
};

class SceneView {
 public:
  /// What the view draws: the tissue (object ids 1..N), the robot `model` placed at X_WB (its
  /// parts(), built here, before the thread starts), the tool. Starts the rendering thread, which
  /// makes the renderer (width × height); if it cannot (no EGL), error() says why and no frame
  /// ever comes. The thread runs SCHED_IDLE, on a core nothing else wants, unless `idle` is false
  /// (a test that wants its frame on a loaded machine).
  SceneView(std::vector<perception::RenderObject> tissue, sim::RobotModel model, const haptics::Pose& X_WB,
            const haptics::ToolShape& tool, int width, int height, bool idle = true);
  /// Stops the thread and joins it.
  ~SceneView();
  SceneView(const SceneView&) = delete;
  SceneView& operator=(const SceneView&) = delete;

  /// Asks for a frame of the arm at joint positions `q` (model.joints order) with the tool at
  /// X_WT, seen by `camera` (its size the view's), the tissue objects whose `tinted` entry is true
  /// (by index) tinted. Replaces a request not yet taken up.
  void Request(const perception::PinholeCamera& camera, const std::vector<double>& q, const haptics::Pose& X_WT,
               const std::vector<bool>& tinted);
  /// The newest frame (RGB8) and its camera, once per frame drawn; false when none is new.
  bool TakeFrame(cv::Mat* rgb, perception::PinholeCamera* camera);
  /// For a last frame that must show the view (a screenshot, once the loop has ended): raises the
  /// thread from SCHED_IDLE to normal priority, which a loaded machine would otherwise never give
  /// it, and waits until the newest Request is drawn, at most `timeout_s`. False when it was not
  /// (no request, a timeout, or error()).
  bool WaitForNewest(double timeout_s);
  /// Why the view draws nothing ("" while it works).
  std::string error() const;
  std::int64_t frames() const;

  /// The arm's parts, in the order drawn: per link (model.links order) its <visual> geometries,
  /// or its <collision> ones when it has none or one cannot be read (warnings()); boxes, cylinders and spheres as meshes,
  /// mesh files through sim::LoadGeometryMesh (the one reading BulletRobot hulls: <mesh scale>
  /// applied, the file's coordinates taken as metres), every triangle of the file drawn (no
  /// decimation: the renderer has no triangle budget, and the view's thread is the only one that
  /// pays). Fixed at construction.
  const std::vector<ArmPart>& parts() const { return parts_; }
  /// One line per mesh file that cannot be read ("link 'L' <visual>: ", LoadMesh's message, which
  /// names the file, and what the view does instead). A link with an unreadable <visual> mesh is
  /// drawn from its <collision> geometries (all of them, in place of all its visuals), or not at
  /// all when it has none. The run itself loads the collision meshes before it starts and refuses
  /// an unreadable one.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// The world pose of each part's frame O (parts() order) with the arm at joint positions `q`
  /// (model.joints order): X_WB · X_WL(q) · X_LO. Throws as sim::LinkPoses.
  std::vector<haptics::Pose> PartPoses(const std::vector<double>& q) const;

 private:
  struct Job {
    perception::PinholeCamera camera;
    std::vector<double> q;
    haptics::Pose X_WT = haptics::Pose::Identity();
    std::vector<bool> tinted;
    std::int64_t id = 0;  // its Request's count
  };
  void Run();

  void PartPoses(const std::vector<double>& q, std::vector<haptics::Pose>* X_WL,
                 std::vector<haptics::Pose>* X_WO) const;

  std::vector<perception::RenderObject> tissue_;
  sim::RobotModel model_;
  haptics::Pose X_WB_;
  haptics::ToolShape tool_;
  int width_, height_;
  bool idle_;
  std::vector<ArmPart> parts_;  // immutable once built: read by both threads without the lock
  std::vector<std::string> warnings_;
  mutable std::mutex mutex_;  // guards everything below (the window's thread and the view's)
  std::condition_variable wake_;
  std::condition_variable drawn_;  // signalled by the view's thread after each frame
  std::optional<Job> job_;
  std::int64_t requested_ = 0, drawn_request_ = 0;  // Request's count, and that of the job drawn last
  cv::Mat frame_;
  perception::PinholeCamera frame_camera_;
  bool fresh_ = false, stop_ = false;
  std::string error_;
  std::int64_t frames_ = 0;
  std::thread thread_;
};

}  // namespace hapnav::apps
