#pragma once
// The slave side of the simulator (docs/design.md §2 "one tick"): a Bullet world holding the slave arm,
// the tissue colliders, the tool's own collision shape and the satellite spheres, stepped at a
// fixed 1 ms, with a contact monitor that counts the tool's contacts with tissue.
//
// Bullet settings and why:
//  - World: btDefaultCollisionConfiguration, btCollisionDispatcher, btDbvtBroadphase,
//    btMultiBodyConstraintSolver, btMultiBodyDynamicsWorld, gravity (0, 0, −9.81) m/s².
//    Step() = robot.ApplyJointControl(); stepSimulation(1e-3, 0): maxSubSteps = 0 makes exactly
//    one internal step of 1 ms (no interpolation, no accumulator), so runs are deterministic
//    (docs/design.md §2: same steps → same bytes). btScalar is float (the packaged single-precision
//    build): positions Bullet holds are float-rounded (≈ 6e-8 relative).
//  - Collision filters (groups below). The paper's slave is position controlled: its "errors"
//    are the contacts we count, not a physical response, and tissue is static. So no pair of
//    {robot link, tissue, tool object, satellite} ever reaches the constraint solver:
//      tissue      group kTissueGroup,    mask kToolGroup | kSatelliteGroup
//      tool object group kToolGroup,      mask 0
//      satellites  group kSatelliteGroup, mask 0
//    A broadphase pair needs (g_a & m_b) && (g_b & m_a); the robot's link colliders (group
//    DefaultFilter, base StaticFilter; sim/robot/bullet_robot.h) are outside the tissue mask and the
//    tool and satellites have empty masks, so the world never makes a contact between them —
//    the robot may pass through tissue and is never pushed. The tissue mask still admits
//    explicit queries (contactTest with a callback in kToolGroup / kSatelliteGroup, e.g. a
//    benchmark of satellite spheres against the tissue, docs/design.md §9). Tool and satellite objects
//    are also kinematic with CF_NO_CONTACT_RESPONSE, as a second guard.
//  - Margins (docs/design.md §12: Bullet's 0.04 m default is larger than a nerve): tissue meshes get
//    kTissueMarginM = 0.1 mm (Bullet grows each triangle by it); the tool cylinder gets
//    kToolMarginM = 0.1 mm, which btCylinderShape keeps inside its extents (only the rims are
//    rounded by it); a capsule's margin is its radius (Bullet's convention), exact as well.
//  - Contact monitor: after each step, the tool's real surface is read against every tissue's own
//    signed distance field (haptics/tool_surface_distance.h): penetration = max(0, −min φ over a
//    dense sample of the tool surface), placed with the tissue at X_WO. Bullet's own depth between
//    a cylinder and a triangle-mesh shell is not used: each triangle gives the way out of *that*
//    triangle, so it under-reads thin tubes (a nerve of 1.5 mm read about 5 µm with the tool
//    0.5 mm in). The field reading is exact up to the field's own accuracy (trilinear
//    interpolation of an exact EDT, haptics/voxel_distance_field.h, or an analytic field) and the
//    surface sample (1.2 µm on a 1 mm rim).
//  - Tissue: one btBvhTriangleMeshShape per mesh (float copy of the vertices, quantised BVH),
//    a static collision object; SetTissuePose makes it kinematic (CF_KINEMATIC_OBJECT, never
//    deactivated) and moves it. Concave meshes may not be dynamic in Bullet, and need not be.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "haptics/distance_field.h"
#include "haptics/moving_field.h"
#include "haptics/satellite_layout.h"
#include "haptics/tool_shape.h"
#include "haptics/tool_surface_distance.h"
#include "haptics/triangle_mesh.h"
#include "sim/robot/bullet_robot.h"
#include "sim/robot/robot_model.h"

class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btDbvtBroadphase;
class btMultiBodyConstraintSolver;
class btCollisionObject;
class btStridingMeshInterface;

namespace hapnav::sim {

/// One contact of the tool with one tissue object: from the first step with penetration > 0 to
/// the first step without (or Finish()). Times are the world time after the step, s.
struct ContactEvent {
  std::string tissue;      ///< the name given to AddTissue
  double start_s = 0.0;    ///< time of the first step in contact
  double end_s = 0.0;      ///< time of the first step out of contact, or of Finish()
  double deepest_m = 0.0;  ///< largest penetration of the tool's surface into the tissue, m
};

struct SlaveWorldConfig {
  Pose X_WB = Pose::Identity();  ///< pose of the robot's root link in the world
  std::string tool_link;         ///< URDF link carrying the tool
  Pose X_LT = Pose::Identity();  ///< tool frame T in that link: origin at the tip, +z up the shaft
  haptics::ToolShape tool;       ///< the tool's real geometry, in T (haptics/tool_shape.h)
  /// Radius of the satellite display spheres, m (they never collide; only drawn / queried).
  double satellite_radius_m = 0.25e-3;
  double gravity_z_m_per_s2 = -9.81;
};

class SlaveWorld {
 public:
  static constexpr double kStepS = 1e-3;          ///< fixed physics step, s (docs/design.md §2)
  static constexpr double kTissueMarginM = 1e-4;  ///< margin of tissue meshes, m
  static constexpr double kToolMarginM = 1e-4;    ///< margin of the tool cylinder, m
  static constexpr int kTissueGroup = 64;         ///< collision filter groups (custom bits)
  static constexpr int kToolGroup = 128;
  static constexpr int kSatelliteGroup = 256;
  /// Contact events reserved at construction, so that opening one does not allocate.
  static constexpr std::size_t kReservedContactEvents = 1024;

  /// Builds the world, the robot (BulletRobot of `model` at config.X_WB), the tool object and
  /// one sphere per satellite of `satellites` (positions in T), all placed at the robot's
  /// initial state. Throws std::invalid_argument when config.tool_link is not a link of the
  /// model, the tool shape is invalid (haptics::ToolShape::Validate), X_WB / X_LT are not finite,
  /// the satellite radius is not finite and > 0, or a satellite position is not finite; and
  /// what BulletRobot's constructor throws.
  SlaveWorld(const RobotModel& model, const SlaveWorldConfig& config, const haptics::SatelliteSet& satellites = {});
  ~SlaveWorld();
  SlaveWorld(const SlaveWorld&) = delete;
  SlaveWorld& operator=(const SlaveWorld&) = delete;

  BulletRobot& robot() { return *robot_; }
  const BulletRobot& robot() const { return *robot_; }
  btMultiBodyDynamicsWorld* world() const { return world_.get(); }
  const SlaveWorldConfig& config() const { return config_; }

  /// Adds a tissue collider. `mesh_O` (the Bullet shape) and `field_O` (its signed distance
  /// field, which the contact monitor reads) are in the object's own frame O, which starts at
  /// X_WO = identity (so geometry given in world coordinates stays where it is until
  /// SetTissuePose). Returns its 0-based id. Not for the 1 kHz path (builds a BVH).
  /// Throws std::invalid_argument for an empty name, a name already used, no field, a mesh
  /// without triangles, or an invalid mesh (haptics::ValidateMesh).
  int AddTissue(std::string name, const haptics::TriangleMesh& mesh_O,
                std::shared_ptr<const haptics::DistanceField> field_O);
  /// Scripted tissue motion: places object `id` (collider and field) at X_WO (rigid). The first
  /// call makes the collider kinematic. Takes effect for the contact reading of the next Step() (or Refresh()).
  /// Throws std::out_of_range for a bad id, std::invalid_argument for a non-finite pose.
  void SetTissuePose(int id, const Pose& X_WO);
  /// The tissue's pose as Bullet holds it (float-rounded). Throws std::out_of_range.
  Pose TissuePose(int id) const;
  int tissue_count() const { return static_cast<int>(tissues_.size()); }
  /// Throws std::out_of_range for a bad id.
  const std::string& tissue_name(int id) const;

  /// One 1 ms tick: ApplyJointControl, one Bullet step, then the tool object and satellite
  /// spheres are moved to ToolPose() and the contact monitor reads every tissue at the new time.
  /// Allocates nothing (tests/sim/scenario/slave_tick_alloc_test.cc), except that opening more than
  /// kReservedContactEvents contact events grows contacts(), and an event copies its tissue's
  /// name (a heap copy only for names longer than the library's short-string buffer).
  void Step();
  /// Moves the tool and satellite objects to the current ToolPose() and re-reads contacts at the
  /// current time without stepping (after robot().SetJointPositions or SetTissuePose).
  void Refresh();
  /// Closes the open contact events at the current time (end of a run). Idempotent.
  void Finish();

  /// World time: steps taken × kStepS, s.
  double time_s() const { return static_cast<double>(steps_) * kStepS; }
  long steps() const { return steps_; }

  /// X_WT = LinkPose(tool_link) · X_LT, from Bullet's current state.
  Pose ToolPose() const;
  /// World positions of the satellite spheres as Bullet holds them (float), in layout order.
  std::vector<haptics::Vec3> SatellitePositions() const;
  /// The same into *p_W (resized; no allocation once it has the capacity), for per-tick callers.
  void SatellitePositions(std::vector<haptics::Vec3>* p_W) const;
  /// The pose of the tool's collision object as Bullet holds it: X_WT · (0, 0, L/2) (the
  /// shape's centre).
  Pose ToolObjectPose() const;

  /// Depth of the tool's surface in tissue `id` at the last reading, m (0 without contact).
  /// Throws std::out_of_range for a bad id.
  double CurrentPenetration(int id) const;
  /// Events so far, in the order they opened (events still open have end_s = their start
  /// until they close).
  const std::vector<ContactEvent>& contacts() const { return events_; }

 private:
  struct Tissue;
  void CheckTissue(int id, const char* function) const;
  void PlaceToolObjects();
  void ReadContacts();

  SlaveWorldConfig config_;
  int tool_link_ = -1;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<BulletRobot> robot_;

  std::unique_ptr<btCollisionShape> tool_shape_;
  std::unique_ptr<btCollisionObject> tool_object_;
  std::unique_ptr<btCollisionShape> satellite_shape_;
  std::vector<haptics::Vec3> satellites_T_;
  std::vector<std::unique_ptr<btCollisionObject>> satellite_objects_;
  std::vector<std::unique_ptr<Tissue>> tissues_;

  haptics::ToolSurfaceDistance tool_distance_;
  std::vector<ContactEvent> events_;
  long steps_ = 0;
};

}  // namespace hapnav::sim
