#include "apps/live/scene_view.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include <fmt/format.h>

#include "haptics/triangle_mesh.h"

namespace hapnav::apps {
namespace {

using haptics::Pose;
using haptics::Vec3;

constexpr double kMaxPitch = 1.5;

// A URDF geometry as a part of `link` (its mesh in O and O in the link frame). A mesh file goes
// through the loader the physics uses; LoadGeometryMesh throws MeshLoadError when it cannot read it.
ArmPart MakePart(int link, bool visual, const sim::RobotGeometry& g) {
  ArmPart part;
  part.link = link;
  part.visual = visual;
  part.kind = g.kind;
  Pose X_GO = Pose::Identity();
  switch (g.kind) {
    case sim::RobotGeometry::kBox:
      part.mesh = haptics::MakeBoxMesh(0.5 * g.size);
      break;
    case sim::RobotGeometry::kCylinder:
      // MakeCylinderMesh runs from z = 0 to the length; URDF's cylinder is centred.
      part.mesh = haptics::MakeCylinderMesh(g.size.x(), g.size.y(), 24);
      X_GO.translation() = Vec3(0, 0, -0.5 * g.size.y());
      break;
    case sim::RobotGeometry::kSphere:
      part.mesh = haptics::MakeUvSphereMesh(g.size.x(), 16, 8);
      break;
    case sim::RobotGeometry::kMesh:
      part.mesh_file = g.mesh_path;
      part.mesh = sim::LoadGeometryMesh(g).mesh;
      break;
  }
  part.X_LO = g.X_LG * X_GO;
  if (g.colour_rgb) part.albedo = g.colour_rgb->cast<float>();
  return part;
}

}  // namespace

perception::PinholeCamera OrbitCamera::Camera(int width, int height) const {
  perception::PinholeCamera c;
  c.intrinsics = perception::IntrinsicsFromFieldOfView(width, height, fov_y_rad);
  const Vec3 dir(std::cos(pitch_rad) * std::cos(yaw_rad), std::cos(pitch_rad) * std::sin(yaw_rad), std::sin(pitch_rad));
  c.X_WC = perception::LookAt(target_W + distance_m * dir, target_W, Vec3::UnitZ());
  c.near_m = 0.05 * distance_m;
  c.far_m = 20.0 * distance_m + 1.0;
  return c;
}

void OrbitCamera::Orbit(double dx_px, double dy_px) {
  yaw_rad -= 0.01 * dx_px;
  pitch_rad = std::clamp(pitch_rad + 0.01 * dy_px, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::Pan(double dx_px, double dy_px, int height) {
  const perception::PinholeCamera c = Camera(height, height);
  const double m_per_px = distance_m / c.intrinsics.fy;
  const haptics::Mat3 R = c.X_WC.linear();
  target_W -= m_per_px * (dx_px * R.col(0) + dy_px * R.col(1));
}

void OrbitCamera::Zoom(double notches) { distance_m = std::clamp(distance_m * std::pow(0.85, notches), 0.005, 2.0); }

SceneView::SceneView(std::vector<perception::RenderObject> tissue, sim::RobotModel model, const Pose& X_WB,
                     const haptics::ToolShape& tool, int width, int height, bool idle)
    : tissue_(std::move(tissue)),
      model_(std::move(model)),
      X_WB_(X_WB),
      tool_(tool),
      width_(width),
      height_(height),
      idle_(idle) {
  for (std::size_t l = 0; l < model_.links.size(); ++l) {
    const sim::RobotLink& link = model_.links[l];
    // Its <visual> geometries; where one cannot be read, the link is drawn from its <collision>
    // ones instead (which the run has already read for its physics), so it does not vanish.
    const bool visual = !link.visuals.empty();
    const std::size_t first = parts_.size();
    // Each geometry of the kind asked for, and the messages of those that cannot be read.
    const auto add = [&](bool as_visual, std::vector<std::string>* unread) {
      for (const sim::RobotGeometry& g : as_visual ? link.visuals : link.collisions) {
        try {
          parts_.push_back(MakePart(static_cast<int>(l), as_visual, g));
        } catch (const sim::MeshLoadError& e) {
          unread->push_back(e.what());
        }
      }
    };
    std::vector<std::string> unread, unread_collision;
    add(visual, &unread);
    if (unread.empty()) continue;
    const bool fall_back = visual && !link.collisions.empty();
    if (fall_back) {
      parts_.resize(first);
      add(false, &unread_collision);
    }
    const char* kind = visual ? "visual" : "collision";
    for (const std::string& why : unread) {
      warnings_.push_back(fmt::format(
          "link '{}' <{}>: {} ({})", link.name, kind, why,
          fall_back ? "the 3D view draws the link's <collision> geometry instead" : "not drawn in the 3D view"));
    }
    for (const std::string& why : unread_collision)
      warnings_.push_back(fmt::format("link '{}' <collision>: {} (not drawn in the 3D view)", link.name, why));
  }
  thread_ = std::thread([this] { Run(); });
}

std::vector<Pose> SceneView::PartPoses(const std::vector<double>& q) const {
  std::vector<Pose> X_WL, X_WO;
  PartPoses(q, &X_WL, &X_WO);
  return X_WO;
}

void SceneView::PartPoses(const std::vector<double>& q, std::vector<Pose>* X_WL, std::vector<Pose>* X_WO) const {
  sim::LinkPoses(model_, q, X_WL);
  X_WO->resize(parts_.size());
  for (std::size_t p = 0; p < parts_.size(); ++p)
    (*X_WO)[p] = X_WB_ * (*X_WL)[static_cast<std::size_t>(parts_[p].link)] * parts_[p].X_LO;
}

SceneView::~SceneView() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void SceneView::Request(const perception::PinholeCamera& camera, const std::vector<double>& q, const Pose& X_WT,
                        const std::vector<bool>& tinted) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = Job{camera, q, X_WT, tinted, ++requested_};
  }
  wake_.notify_all();
}

bool SceneView::WaitForNewest(double timeout_s) {
  sched_param normal{};
  normal.sched_priority = 0;
  pthread_setschedparam(thread_.native_handle(), SCHED_OTHER, &normal);
  std::unique_lock<std::mutex> lock(mutex_);
  if (requested_ == 0) return false;
  return drawn_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] {
    return drawn_request_ == requested_ || !error_.empty();
  }) && error_.empty();
}

bool SceneView::TakeFrame(cv::Mat* rgb, perception::PinholeCamera* camera) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fresh_) return false;
  fresh_ = false;
  *rgb = frame_;
  *camera = frame_camera_;
  return true;
}

std::string SceneView::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

std::int64_t SceneView::frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_;
}

void SceneView::Run() {
  // The view yields to the 1 kHz loop (and to everything else): SCHED_IDLE runs it only on a core
  // nothing else wants; on two cores the scheduler would otherwise share them evenly with the loop.
  if (idle_) {
    sched_param idle{};
    idle.sched_priority = 0;
    pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);
  }
  try {
    perception::OffscreenRenderer renderer(width_, height_);
    // The scene: the tissue (ids 1..N), then the arm's parts, then the tool.
    std::vector<perception::RenderObject> scene = tissue_;
    const std::size_t tissues = scene.size();
    for (const ArmPart& part : parts_) {
      perception::RenderObject o;
      o.mesh = part.mesh;
      o.albedo = part.albedo;
      o.object_id = static_cast<std::uint16_t>(scene.size() + 1);
      o.material.specular = 0.3f;
      scene.push_back(std::move(o));
    }
    perception::RenderObject tool;
    tool.mesh = haptics::MakeCylinderMesh(tool_.radius_m, tool_.length_m, 24);
    tool.albedo = Eigen::Vector3f(0.85f, 0.85f, 0.9f);
    tool.material.specular = 0.5f;
    const std::uint16_t tool_id = static_cast<std::uint16_t>(scene.size() + 1);
    tool.object_id = tool_id;
    scene.push_back(std::move(tool));
    renderer.SetObjects(scene);

    perception::LightConfig light;
    light.ambient = 0.35f;
    std::vector<bool> tinted_now(tissues, false);
    std::vector<Pose> X_WL, X_WO;
    perception::RenderedView view;
    while (true) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
        if (stop_) return;
        job = std::move(*job_);
        job_.reset();
      }
      // The untouchable tint as the microscope's (perception::TintRegions's colour, half and half).
      job.tinted.resize(tissues, false);
      if (job.tinted != tinted_now) {
        tinted_now = job.tinted;
        for (std::size_t i = 0; i < tissues; ++i) {
          const Eigen::Vector3f tint(0.0f, 0.9f, 1.0f);
          scene[i].albedo = tinted_now[i] ? Eigen::Vector3f(0.5f * (tissue_[i].albedo + tint)) : tissue_[i].albedo;
        }
        renderer.SetObjects(scene);
      }
      if (job.q.size() == model_.joints.size()) {
        PartPoses(job.q, &X_WL, &X_WO);
        for (std::size_t p = 0; p < parts_.size(); ++p)
          renderer.SetObjectPose(static_cast<std::uint16_t>(tissues + p + 1), X_WO[p]);
      }
      renderer.SetObjectPose(tool_id, job.X_WT);
      renderer.RenderInto(job.camera, light, view);
      std::lock_guard<std::mutex> lock(mutex_);
      frame_ = view.colour.clone();
      frame_camera_ = job.camera;
      fresh_ = true;
      ++frames_;
      drawn_request_ = job.id;
      drawn_.notify_all();
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = e.what();
    drawn_.notify_all();
  }
}

}  // namespace hapnav::apps
