#pragma once
// A RobotModel as a fixed-base Featherstone btMultiBody in a caller-owned Bullet world.
//
// Mapping: RobotModel joint j ↔ Bullet multibody link j, whose child is URDF link j + 1 (the model
// is in depth-first order, sim/robot/robot_model.h); the root URDF link is the multibody base.
// Every joint (fixed ones too) is one Bullet link, so dof() counts only the movable ones while
// the q vectors of this class have one entry per RobotModel joint (fixed entries ignored).
//
// Bullet places a link's frame at its centre of mass, along the principal axes. Each URDF link's
// inertia tensor is diagonalised (eigen-decomposition, right-handed) and the resulting rotation
// is kept as X_LC (link frame L → principal COM frame C); link poses and collision shapes are
// mapped back through it, so nothing is approximated. The root (fixed base) keeps its link frame.
//
// Collision: per link a btCompoundShape holding one child per <collision> geometry at its origin:
// box → btBoxShape, cylinder → btCylinderShapeZ (URDF cylinders run along z), sphere →
// btSphereShape, mesh → btConvexHullShape of the mesh's vertices (sim::LoadGeometryMesh, scaled):
// **link meshes become their convex hulls**. Bullet's default margin (0.04 m) is larger than a
// nerve (docs/design.md §12): every shape gets kCollisionMarginM = 0.1 mm. A convex hull's margin lies
// outside its vertices (the hull grows by 0.1 mm); box and cylinder keep their extents (Bullet
// subtracts the margin inside); a sphere's margin is its whole radius (Bullet's convention).
// A link without <collision> gets a placeholder collider (a sphere of one margin, empty collision
// mask: it never collides), because Bullet only solves limits and gears of links whose colliders
// are registered in the world. Self-collision is off. URDF <dynamics> damping/friction are not applied; Bullet's
// default link damping (0.04) is set to zero so that the dynamics are those of the URDF.
//
// Joint limits: one btMultiBodyJointLimitConstraint per revolute and prismatic joint.
// Mimic: a btMultiBodyGearConstraint between the mimic joint (A) and its master (B) with ratio
// −multiplier, so that q̇_A − multiplier·q̇_B = 0, and relative position target = offset with the
// gear's own ERP 1: each step the solver removes a fraction erp_world (btContactSolverInfo::m_erp,
// 0.2 by default) of the error (q_A − multiplier·q_B − offset), i.e. the error decays as
// (1 − erp_world)^steps when nothing else loads the pair.
//
// Control: computed PD torques with gravity compensation (not btMultiBodyJointMotor), applied by
// ApplyJointControl() before each physics step:
//   τ_j = kp_j (q*_j − q_j) − kd_j q̇_j + G_j(q),
// with G_j the torque that holds the subtree beyond joint j against the world's gravity, from the
// link masses and the current Bullet link poses. Mimic joints get G_j only (the gear drives
// them). The torque is an explicit force in Bullet's semi-implicit Euler step of length h: it is
// stable when kd_j·h / I_j < 2 and kp_j·h² / I_j ≪ 1 for the effective inertia I_j of each joint,
// so choose gains for the lightest distal joint. Torques are clamped to the URDF effort limit.

#include <memory>
#include <vector>

#include "sim/robot/robot_model.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyConstraint;
class btMultiBodyLinkCollider;
class btCollisionShape;

namespace hapnav::sim {

class BulletRobot {
 public:
  /// Margin of every collision shape, m (0.1 mm; docs/design.md §12).
  static constexpr double kCollisionMarginM = 1e-4;

  /// Builds the multibody, its colliders and constraints and adds them to `world`, which must
  /// outlive this object (the destructor removes everything it added). The base (root link)
  /// is fixed at X_WRoot. Starts at q = 0 clamped into the limits, at rest.
  /// Throws std::invalid_argument for a null world or a movable joint whose child link has zero
  /// mass (Bullet's articulated inertia would be singular), and sim::MeshLoadError for a mesh
  /// that cannot be loaded.
  BulletRobot(const RobotModel& model, btMultiBodyDynamicsWorld* world, const Pose& X_WRoot = Pose::Identity());
  ~BulletRobot();
  BulletRobot(const BulletRobot&) = delete;
  BulletRobot& operator=(const BulletRobot&) = delete;

  /// Movable (non-fixed) joints, mimic joints included.
  int dof() const { return dof_; }
  const RobotModel& model() const { return model_; }
  btMultiBody* multibody() const { return body_; }

  /// Resets the state: positions q (one per model joint; mimic joints set to
  /// multiplier·q_master + offset, fixed entries ignored), zero velocities, no pending torques.
  /// Throws std::invalid_argument on a wrong size or a non-finite entry used.
  void SetJointPositions(const std::vector<double>& q);
  /// Current positions from Bullet, one per model joint (0 for fixed joints).
  std::vector<double> JointPositions() const;
  /// The same into *q (resized; no allocation once it has the capacity), for per-tick callers.
  void JointPositions(std::vector<double>* q) const;
  /// Current velocities from Bullet, one per model joint (0 for fixed joints), rad/s or m/s.
  std::vector<double> JointVelocities() const;
  /// World pose X_WL of URDF link `link_index` (model.links order), from Bullet's state.
  /// Throws std::out_of_range for a bad index.
  Pose LinkPose(int link_index) const;

  /// Sets PD targets (per model joint; entries of fixed and mimic joints ignored): q* (rad or m),
  /// kp (N·m/rad or N/m, ≥ 0), kd (N·m·s/rad or N·s/m, ≥ 0). Gravity compensation is always on
  /// once targets are set. Throws std::invalid_argument on wrong sizes, non-finite or negative
  /// gains (and then keeps the previous targets). Copies into kept buffers: no allocation after
  /// the first call.
  void SetJointTargets(const std::vector<double>& q, const std::vector<double>& kp, const std::vector<double>& kd);
  /// Adds this step's control torques to the multibody; call before every single physics step
  /// (Bullet clears applied torques after each stepSimulation). No-op until targets are set.
  /// Allocates nothing (gravity compensation into kept buffers).
  void ApplyJointControl();
  /// The gravity-compensation torques G(q) for the current Bullet state and world gravity, per
  /// model joint (0 for fixed joints): N·m or N.
  std::vector<double> GravityCompensation() const;
  /// The same into *G (resized; no allocation once it has the capacity). Not thread-safe (uses a
  /// kept buffer of link poses).
  void GravityCompensation(std::vector<double>* G) const;

 private:
  btCollisionShape* MakeShape(const RobotGeometry& g);

  RobotModel model_;
  btMultiBodyDynamicsWorld* world_;
  btMultiBody* body_ = nullptr;
  int dof_ = 0;
  std::vector<Pose> X_LC_;  // per URDF link: principal COM frame in the link frame
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
  std::vector<double> target_q_, kp_, kd_;
  bool has_targets_ = false;
  // Per-tick scratch, kept so that control and state updates do not allocate.
  mutable std::vector<Pose> X_WL_scratch_;
  std::vector<double> gravity_torque_;
  struct ForwardKinematicsScratch;  // Bullet's arrays for forwardKinematics
  std::unique_ptr<ForwardKinematicsScratch> fk_scratch_;
};

}  // namespace hapnav::sim
