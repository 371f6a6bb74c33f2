#include "sim/robot/bullet_robot.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/io/mesh_loader.h"

namespace hapnav::sim {
namespace {

btVector3 ToBt(const Vec3& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
Vec3 FromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

btQuaternion ToBtQuat(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}

btTransform ToBt(const Pose& X) { return btTransform(ToBtQuat(X.linear()), ToBt(X.translation())); }

Pose FromBt(const btMatrix3x3& R, const btVector3& p) {
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = R[r][c];
  X.translation() = FromBt(p);
  return X;
}

// Principal frame of a link: rotation whose columns are the inertia's eigenvectors (right-handed),
// origin at the centre of mass; `moments` receives the principal moments.
Pose PrincipalFrame(const RobotLink& link, Vec3& moments) {
  Pose X_LC = Pose::Identity();
  X_LC.translation() = link.com_L;
  moments.setZero();
  if (link.mass <= 0) return X_LC;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (link.inertia + link.inertia.transpose()));
  Mat3 V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  X_LC.linear() = V;
  moments = eig.eigenvalues().cwiseMax(0.0);
  return X_LC;
}

void CheckVector(const std::vector<double>& v, std::size_t n, const char* what, bool non_negative) {
  if (v.size() != n)
    throw std::invalid_argument(
        fmt::format("BulletRobot::SetJointTargets: {} has {} entries, expected {}", what, v.size(), n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i]) || (non_negative && v[i] < 0))
      throw std::invalid_argument(fmt::format("BulletRobot::SetJointTargets: {}[{}] = {} is invalid", what, i, v[i]));
}

}  // namespace

struct BulletRobot::ForwardKinematicsScratch {
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
};

BulletRobot::BulletRobot(const RobotModel& model, btMultiBodyDynamicsWorld* world, const Pose& X_WRoot)
    : model_(model), world_(world), fk_scratch_(std::make_unique<ForwardKinematicsScratch>()) {
  if (!world_) throw std::invalid_argument("BulletRobot: world is null");
  const int n = static_cast<int>(model_.joints.size());
  X_LC_.assign(model_.links.size(), Pose::Identity());
  std::vector<Vec3> moments(model_.links.size(), Vec3::Zero());
  for (std::size_t k = 1; k < model_.links.size(); ++k) X_LC_[k] = PrincipalFrame(model_.links[k], moments[k]);

  // The base is fixed: its inertial does not enter, so it is given none and keeps the link frame.
  body_ = new btMultiBody(n, 0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false);
  body_->setBaseWorldTransform(ToBt(X_WRoot));
  for (int j = 0; j < n; ++j) {
    const RobotJoint& joint = model_.joints[static_cast<std::size_t>(j)];
    const auto c = static_cast<std::size_t>(joint.child_link), p = static_cast<std::size_t>(joint.parent_link);
    const RobotLink& link = model_.links[c];
    if (joint.type != RobotJoint::kFixed && link.mass <= 0)
      throw std::invalid_argument(
          fmt::format("BulletRobot: link '{}' (child of movable joint '{}') has zero mass", link.name, joint.name));
    const Pose X_CpJ = X_LC_[p].inverse() * joint.X_PJ;  // joint frame in the parent's COM frame
    const Pose X_CcJ = X_LC_[c].inverse();               // child link frame = J at q = 0
    const btQuaternion rot_parent_to_this = ToBtQuat(X_CcJ.linear() * X_CpJ.linear().transpose());
    const btVector3 parent_com_to_pivot = ToBt(X_CpJ.translation());
    const btVector3 pivot_to_com = ToBt(-X_CcJ.translation());
    const btVector3 axis = ToBt(X_CcJ.linear() * joint.axis_J);
    const int parent = model_.links[p].parent_joint;
    const auto mass = btScalar(std::max(0.0, link.mass));
    const btVector3 inertia = ToBt(moments[c]);
    switch (joint.type) {
      case RobotJoint::kFixed:
        body_->setupFixed(j, mass, inertia, parent, rot_parent_to_this, parent_com_to_pivot, pivot_to_com);
        break;
      case RobotJoint::kRevolute:
      case RobotJoint::kContinuous:
        body_->setupRevolute(j, mass, inertia, parent, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com,
                             true);
        ++dof_;
        break;
      case RobotJoint::kPrismatic:
        body_->setupPrismatic(j, mass, inertia, parent, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com,
                              true);
        ++dof_;
        break;
    }
  }
  body_->finalizeMultiDof();
  body_->setHasSelfCollision(false);
  body_->setLinearDamping(0);
  body_->setAngularDamping(0);
  world_->addMultiBody(body_);

  // One compound collider per link. Bullet assigns multibody constraints (limits, gears) to the
  // simulation islands of registered colliders: a link without a registered collider leaves them
  // unsolved (and an unregistered one corrupts the island search). A link without geometry thus
  // gets a placeholder (a sphere of one margin) with an empty collision mask: it never collides.
  for (std::size_t k = 0; k < model_.links.size(); ++k) {
    const RobotLink& link = model_.links[k];
    auto compound = std::make_unique<btCompoundShape>();
    compound->setMargin(btScalar(kCollisionMarginM));
    for (const RobotGeometry& g : link.collisions)
      compound->addChildShape(ToBt(X_LC_[k].inverse() * g.X_LG), MakeShape(g));
    const bool placeholder = link.collisions.empty();
    if (placeholder) {
      RobotGeometry dot;
      dot.kind = RobotGeometry::kSphere;
      dot.size = Vec3(kCollisionMarginM, 0, 0);
      compound->addChildShape(btTransform::getIdentity(), MakeShape(dot));
    }
    const int bullet_link = static_cast<int>(k) - 1;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body_, bullet_link);
    collider->setCollisionShape(compound.get());
    shapes_.push_back(std::move(compound));
    const bool base = bullet_link < 0;
    if (base)
      body_->setBaseCollider(collider.get());
    else
      body_->getLink(bullet_link).m_collider = collider.get();
    const int group = base ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter;
    const int mask = placeholder ? 0
                     : base      ? btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter
                                 : btBroadphaseProxy::AllFilter;
    world_->addCollisionObject(collider.get(), group, mask);
    colliders_.push_back(std::move(collider));
  }

  for (int j = 0; j < n; ++j) {
    const RobotJoint& joint = model_.joints[static_cast<std::size_t>(j)];
    if (joint.type == RobotJoint::kRevolute || joint.type == RobotJoint::kPrismatic)
      constraints_.push_back(
          std::make_unique<btMultiBodyJointLimitConstraint>(body_, j, btScalar(joint.lower), btScalar(joint.upper)));
    if (joint.has_mimic) {
      auto gear = std::make_unique<btMultiBodyGearConstraint>(body_, j, body_, joint.mimic_master, btVector3(0, 0, 0),
                                                              btVector3(0, 0, 0), btMatrix3x3::getIdentity(),
                                                              btMatrix3x3::getIdentity());
      gear->setGearRatio(btScalar(-joint.multiplier));
      gear->setRelativePositionTarget(btScalar(joint.offset));
      gear->setErp(1);
      // Effectively rigid: large against any impulse a 1 ms step of an arm needs.
      gear->setMaxAppliedImpulse(btScalar(1e6));
      constraints_.push_back(std::move(gear));
    }
  }
  for (auto& c : constraints_) world_->addMultiBodyConstraint(c.get());

  std::vector<double> q0(model_.joints.size(), 0.0);
  for (std::size_t j = 0; j < q0.size(); ++j) q0[j] = std::clamp(0.0, model_.joints[j].lower, model_.joints[j].upper);
  SetJointPositions(q0);
}

BulletRobot::~BulletRobot() {
  for (auto& c : constraints_) world_->removeMultiBodyConstraint(c.get());
  for (auto& c : colliders_) world_->removeCollisionObject(c.get());
  world_->removeMultiBody(body_);
  delete body_;
}

btCollisionShape* BulletRobot::MakeShape(const RobotGeometry& g) {
  std::unique_ptr<btCollisionShape> shape;
  switch (g.kind) {
    case RobotGeometry::kBox:
      shape = std::make_unique<btBoxShape>(ToBt(0.5 * g.size));
      break;
    case RobotGeometry::kCylinder:
      shape = std::make_unique<btCylinderShapeZ>(
          btVector3(btScalar(g.size.x()), btScalar(g.size.x()), btScalar(0.5 * g.size.y())));
      break;
    case RobotGeometry::kSphere:
      shape = std::make_unique<btSphereShape>(btScalar(g.size.x()));
      break;
    case RobotGeometry::kMesh: {
      const LoadedMesh loaded = LoadGeometryMesh(g);
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Vec3& v : loaded.mesh.vertices) hull->addPoint(ToBt(v), false);
      hull->optimizeConvexHull();
      hull->setMargin(btScalar(kCollisionMarginM));  // before the cached AABB is computed
      hull->recalcLocalAabb();
      shape = std::move(hull);
      break;
    }
  }
  if (g.kind != RobotGeometry::kSphere) shape->setMargin(btScalar(kCollisionMarginM));
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

void BulletRobot::SetJointPositions(const std::vector<double>& q) {
  if (q.size() != model_.joints.size())
    throw std::invalid_argument(
        fmt::format("BulletRobot::SetJointPositions: q has {} entries, expected {}", q.size(), model_.joints.size()));
  body_->clearForcesAndTorques();
  body_->clearVelocities();
  for (std::size_t j = 0; j < q.size(); ++j) {
    if (model_.joints[j].type == RobotJoint::kFixed) continue;
    const int i = static_cast<int>(j);
    body_->setJointPos(i, btScalar(EffectiveJointPosition(model_, q, i)));
    body_->setJointVel(i, 0);
  }
  body_->forwardKinematics(fk_scratch_->world_to_local, fk_scratch_->local_origin);
  body_->updateCollisionObjectWorldTransforms(fk_scratch_->world_to_local, fk_scratch_->local_origin);
}

std::vector<double> BulletRobot::JointPositions() const {
  std::vector<double> q;
  JointPositions(&q);
  return q;
}

void BulletRobot::JointPositions(std::vector<double>* q_out) const {
  std::vector<double>& q = *q_out;
  q.assign(model_.joints.size(), 0.0);
  for (std::size_t j = 0; j < q.size(); ++j)
    if (model_.joints[j].type != RobotJoint::kFixed) q[j] = body_->getJointPos(static_cast<int>(j));
}

std::vector<double> BulletRobot::JointVelocities() const {
  std::vector<double> v(model_.joints.size(), 0.0);
  for (std::size_t j = 0; j < v.size(); ++j)
    if (model_.joints[j].type != RobotJoint::kFixed) v[j] = body_->getJointVel(static_cast<int>(j));
  return v;
}

Pose BulletRobot::LinkPose(int link_index) const {
  if (link_index < 0 || link_index >= static_cast<int>(model_.links.size()))
    throw std::out_of_range(fmt::format("BulletRobot::LinkPose: link index {} out of range", link_index));
  if (link_index == 0) {
    const btTransform X = body_->getBaseWorldTransform();
    return FromBt(X.getBasis(), X.getOrigin());
  }
  const int i = link_index - 1;
  const Pose X_WC =
      FromBt(body_->localFrameToWorld(i, btMatrix3x3::getIdentity()), body_->localPosToWorld(i, btVector3(0, 0, 0)));
  return X_WC * X_LC_[static_cast<std::size_t>(link_index)].inverse();
}

std::vector<double> BulletRobot::GravityCompensation() const {
  std::vector<double> G;
  GravityCompensation(&G);
  return G;
}

void BulletRobot::GravityCompensation(std::vector<double>* G_out) const {
  const std::size_t nl = model_.links.size();
  std::vector<Pose>& X_WL = X_WL_scratch_;
  X_WL.resize(nl);
  for (std::size_t k = 0; k < nl; ++k) X_WL[k] = LinkPose(static_cast<int>(k));
  const Vec3 g_W = FromBt(world_->getGravity());
  std::vector<double>& G = *G_out;
  G.assign(model_.joints.size(), 0.0);
  for (std::size_t k = 1; k < nl; ++k) {
    const RobotLink& link = model_.links[k];
    if (link.mass <= 0) continue;
    const Vec3 p_WCom = X_WL[k] * link.com_L;
    const Vec3 F_W = link.mass * g_W;
    // The weight of link k loads every joint between it and the root.
    for (int j = link.parent_joint; j >= 0;
         j = model_.links[static_cast<std::size_t>(model_.joints[static_cast<std::size_t>(j)].parent_link)]
                 .parent_joint) {
      const RobotJoint& joint = model_.joints[static_cast<std::size_t>(j)];
      if (joint.type == RobotJoint::kFixed) continue;
      const Pose& X_WJ = X_WL[static_cast<std::size_t>(joint.child_link)];
      const Vec3 axis_W = X_WJ.linear() * joint.axis_J;
      const double generalized =
          joint.type == RobotJoint::kPrismatic ? axis_W.dot(F_W) : axis_W.dot((p_WCom - X_WJ.translation()).cross(F_W));
      G[static_cast<std::size_t>(j)] -= generalized;
    }
  }
}

void BulletRobot::SetJointTargets(const std::vector<double>& q, const std::vector<double>& kp,
                                  const std::vector<double>& kd) {
  const std::size_t n = model_.joints.size();
  CheckVector(q, n, "q", false);
  CheckVector(kp, n, "kp", true);
  CheckVector(kd, n, "kd", true);
  // Copy-assignment reuses the buffers' capacity (and q may be target_q_ itself: self-assignment).
  target_q_ = q;
  kp_ = kp;
  kd_ = kd;
  has_targets_ = true;
}

void BulletRobot::ApplyJointControl() {
  if (!has_targets_) return;
  GravityCompensation(&gravity_torque_);
  const std::vector<double>& G = gravity_torque_;
  for (std::size_t j = 0; j < model_.joints.size(); ++j) {
    const RobotJoint& joint = model_.joints[j];
    if (joint.type == RobotJoint::kFixed) continue;
    const int i = static_cast<int>(j);
    double tau = G[j];
    if (!joint.has_mimic) tau += kp_[j] * (target_q_[j] - body_->getJointPos(i)) - kd_[j] * body_->getJointVel(i);
    tau = std::clamp(tau, -joint.effort, joint.effort);
    body_->addJointTorque(i, btScalar(tau));
  }
}

}  // namespace hapnav::sim
