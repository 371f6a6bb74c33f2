#include "sim/robot/slave_world.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btTriangleMesh.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace hapnav::sim {
namespace {

btVector3 ToBt(const Vec3& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
Vec3 FromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

btTransform ToBt(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                     ToBt(X.translation()));
}

Pose FromBt(const btTransform& X) {
  Pose P = Pose::Identity();
  const btMatrix3x3& R = X.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) P.linear()(r, c) = R[r][c];
  P.translation() = FromBt(X.getOrigin());
  return P;
}

// Tool and satellite objects: moved by us every step, never pushed, never pushing.
void MakeKinematicProbe(btCollisionObject* object) {
  object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT |
                            btCollisionObject::CF_NO_CONTACT_RESPONSE);
  object->setActivationState(DISABLE_DEACTIVATION);
}

}  // namespace

struct SlaveWorld::Tissue {
  std::string name;
  std::unique_ptr<btTriangleMesh> mesh;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  std::unique_ptr<btCollisionObject> object;
  std::unique_ptr<haptics::MovingField> field;  // the contact monitor's reading, placed at X_WO
  bool kinematic = false;
  double penetration_m = 0.0;
  int open_event = -1;  // index into events_, −1 when not in contact
};

SlaveWorld::SlaveWorld(const RobotModel& model, const SlaveWorldConfig& config, const haptics::SatelliteSet& satellites)
    : config_(config), tool_distance_(config.tool) {
  tool_link_ = model.FindLink(config_.tool_link);
  if (tool_link_ < 0)
    throw std::invalid_argument(
        fmt::format("SlaveWorld: tool_link '{}' is not a link of robot '{}'", config_.tool_link, model.name));
  config_.tool.Validate();
  if (!config_.X_WB.matrix().allFinite()) throw std::invalid_argument("SlaveWorld: X_WB is not finite");
  if (!config_.X_LT.matrix().allFinite()) throw std::invalid_argument("SlaveWorld: X_LT is not finite");
  if (!std::isfinite(config_.satellite_radius_m) || config_.satellite_radius_m <= 0)
    throw std::invalid_argument(
        fmt::format("SlaveWorld: satellite_radius_m = {} must be finite and > 0", config_.satellite_radius_m));
  if (!std::isfinite(config_.gravity_z_m_per_s2))
    throw std::invalid_argument("SlaveWorld: gravity_z_m_per_s2 is not finite");
  for (std::size_t i = 0; i < satellites.points.size(); ++i) {
    if (!satellites.points[i].p_T.allFinite())
      throw std::invalid_argument(fmt::format("SlaveWorld: satellite {} position is not finite", i));
    satellites_T_.push_back(satellites.points[i].p_T);
  }

  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                      collision_config_.get());
  world_->setGravity(btVector3(0, 0, btScalar(config_.gravity_z_m_per_s2)));
  robot_ = std::make_unique<BulletRobot>(model, world_.get(), config_.X_WB);

  const haptics::ToolShape& tool = config_.tool;
  if (tool.kind == haptics::ToolShapeKind::kCylinder) {
    tool_shape_ = std::make_unique<btCylinderShapeZ>(
        btVector3(btScalar(tool.radius_m), btScalar(tool.radius_m), btScalar(0.5 * tool.length_m)));
    tool_shape_->setMargin(btScalar(kToolMarginM));  // btCylinderShape keeps its extents
  } else {
    // btCapsuleShapeZ(radius, height of the straight part): the margin is the radius.
    tool_shape_ =
        std::make_unique<btCapsuleShapeZ>(btScalar(tool.radius_m), btScalar(tool.length_m - 2 * tool.radius_m));
  }
  tool_object_ = std::make_unique<btCollisionObject>();
  tool_object_->setCollisionShape(tool_shape_.get());
  MakeKinematicProbe(tool_object_.get());
  world_->addCollisionObject(tool_object_.get(), kToolGroup, 0);

  satellite_shape_ = std::make_unique<btSphereShape>(btScalar(config_.satellite_radius_m));
  for (std::size_t i = 0; i < satellites_T_.size(); ++i) {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(satellite_shape_.get());
    MakeKinematicProbe(object.get());
    world_->addCollisionObject(object.get(), kSatelliteGroup, 0);
    satellite_objects_.push_back(std::move(object));
  }
  events_.reserve(kReservedContactEvents);
  PlaceToolObjects();
}

SlaveWorld::~SlaveWorld() {
  for (auto& t : tissues_) world_->removeCollisionObject(t->object.get());
  for (auto& s : satellite_objects_) world_->removeCollisionObject(s.get());
  world_->removeCollisionObject(tool_object_.get());
  robot_.reset();  // removes its own bodies, colliders and constraints from the world
}

int SlaveWorld::AddTissue(std::string name, const haptics::TriangleMesh& mesh_O,
                          std::shared_ptr<const haptics::DistanceField> field_O) {
  if (name.empty()) throw std::invalid_argument("SlaveWorld::AddTissue: empty tissue name");
  if (!field_O)
    throw std::invalid_argument(fmt::format("SlaveWorld::AddTissue: tissue '{}' has no distance field", name));
  for (const auto& t : tissues_)
    if (t->name == name)
      throw std::invalid_argument(fmt::format("SlaveWorld::AddTissue: tissue '{}' already exists", name));
  if (mesh_O.triangles.empty())
    throw std::invalid_argument(fmt::format("SlaveWorld::AddTissue: tissue '{}' has no triangles", name));
  haptics::ValidateMesh(mesh_O, "SlaveWorld::AddTissue");

  auto tissue = std::make_unique<Tissue>();
  tissue->name = std::move(name);
  tissue->field = std::make_unique<haptics::MovingField>(std::move(field_O));
  tissue->mesh = std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true, /*use4componentVertices=*/false);
  for (const auto& tri : mesh_O.triangles) {
    tissue->mesh->addTriangle(ToBt(mesh_O.vertices[static_cast<std::size_t>(tri[0])]),
                              ToBt(mesh_O.vertices[static_cast<std::size_t>(tri[1])]),
                              ToBt(mesh_O.vertices[static_cast<std::size_t>(tri[2])]),
                              /*removeDuplicateVertices=*/false);
  }
  tissue->shape = std::make_unique<btBvhTriangleMeshShape>(tissue->mesh.get(), /*useQuantizedAabbCompression=*/true);
  tissue->shape->setMargin(btScalar(kTissueMarginM));
  tissue->object = std::make_unique<btCollisionObject>();
  tissue->object->setCollisionShape(tissue->shape.get());
  tissue->object->setWorldTransform(btTransform::getIdentity());
  tissue->object->setCollisionFlags(tissue->object->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
  world_->addCollisionObject(tissue->object.get(), kTissueGroup, kToolGroup | kSatelliteGroup);
  tissues_.push_back(std::move(tissue));
  return static_cast<int>(tissues_.size()) - 1;
}

void SlaveWorld::CheckTissue(int id, const char* function) const {
  if (id < 0 || id >= tissue_count())
    throw std::out_of_range(
        fmt::format("SlaveWorld::{}: tissue id {} out of range (count {})", function, id, tissue_count()));
}

void SlaveWorld::SetTissuePose(int id, const Pose& X_WO) {
  CheckTissue(id, "SetTissuePose");
  if (!X_WO.matrix().allFinite())
    throw std::invalid_argument(fmt::format("SlaveWorld::SetTissuePose: pose of tissue '{}' is not finite",
                                            tissues_[static_cast<std::size_t>(id)]->name));
  Tissue& t = *tissues_[static_cast<std::size_t>(id)];
  if (!t.kinematic) {
    int flags = t.object->getCollisionFlags();
    flags &= ~btCollisionObject::CF_STATIC_OBJECT;
    t.object->setCollisionFlags(flags | btCollisionObject::CF_KINEMATIC_OBJECT);
    t.object->setActivationState(DISABLE_DEACTIVATION);
    t.kinematic = true;
  }
  t.object->setWorldTransform(ToBt(X_WO));
  world_->updateSingleAabb(t.object.get());
  t.field->set_X_WO(X_WO);
}

Pose SlaveWorld::TissuePose(int id) const {
  CheckTissue(id, "TissuePose");
  return FromBt(tissues_[static_cast<std::size_t>(id)]->object->getWorldTransform());
}

const std::string& SlaveWorld::tissue_name(int id) const {
  CheckTissue(id, "tissue_name");
  return tissues_[static_cast<std::size_t>(id)]->name;
}

double SlaveWorld::CurrentPenetration(int id) const {
  CheckTissue(id, "CurrentPenetration");
  return tissues_[static_cast<std::size_t>(id)]->penetration_m;
}

Pose SlaveWorld::ToolPose() const { return robot_->LinkPose(tool_link_) * config_.X_LT; }

Pose SlaveWorld::ToolObjectPose() const { return FromBt(tool_object_->getWorldTransform()); }

std::vector<haptics::Vec3> SlaveWorld::SatellitePositions() const {
  std::vector<haptics::Vec3> p_W;
  SatellitePositions(&p_W);
  return p_W;
}

void SlaveWorld::SatellitePositions(std::vector<haptics::Vec3>* p_W) const {
  p_W->resize(satellite_objects_.size());
  for (std::size_t i = 0; i < satellite_objects_.size(); ++i)
    (*p_W)[i] = FromBt(satellite_objects_[i]->getWorldTransform().getOrigin());
}

void SlaveWorld::PlaceToolObjects() {
  const Pose X_WT = ToolPose();
  Pose X_WC = X_WT;  // the shape's centre: half way up the body
  X_WC.translation() = X_WT * Vec3(0, 0, 0.5 * config_.tool.length_m);
  tool_object_->setWorldTransform(ToBt(X_WC));
  world_->updateSingleAabb(tool_object_.get());
  for (std::size_t i = 0; i < satellite_objects_.size(); ++i) {
    btTransform X = btTransform::getIdentity();
    X.setOrigin(ToBt(X_WT * satellites_T_[i]));
    satellite_objects_[i]->setWorldTransform(X);
    world_->updateSingleAabb(satellite_objects_[i].get());
  }
}

void SlaveWorld::ReadContacts() {
  const double now = time_s();
  const Pose X_WT = ToolPose();
  for (auto& tp : tissues_) {
    Tissue& t = *tp;
    t.penetration_m = tool_distance_.Depth(X_WT, *t.field);
    const bool touching = t.penetration_m > 0;
    if (touching && t.open_event < 0) {
      events_.push_back(ContactEvent{t.name, now, now, t.penetration_m});
      t.open_event = static_cast<int>(events_.size()) - 1;
    } else if (touching) {
      ContactEvent& e = events_[static_cast<std::size_t>(t.open_event)];
      e.deepest_m = std::max(e.deepest_m, t.penetration_m);
    } else if (t.open_event >= 0) {
      events_[static_cast<std::size_t>(t.open_event)].end_s = now;
      t.open_event = -1;
    }
  }
}

void SlaveWorld::Refresh() {
  PlaceToolObjects();
  ReadContacts();
}

void SlaveWorld::Step() {
  robot_->ApplyJointControl();
  world_->stepSimulation(btScalar(kStepS), 0);
  ++steps_;
  Refresh();
}

void SlaveWorld::Finish() {
  const double now = time_s();
  for (auto& t : tissues_) {
    if (t->open_event < 0) continue;
    events_[static_cast<std::size_t>(t->open_event)].end_s = now;
    t->open_event = -1;
  }
}

}  // namespace hapnav::sim
