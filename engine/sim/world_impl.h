#pragma once

// the bullet state behind sim::World, shared by world.cpp, robot_drive.cpp and contacts.cpp only
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "engine/common/error.h"
#include "engine/scene/shape_mesh.h"
#include "engine/sim/world.h"

namespace pushtamp::sim {

namespace internal {
// what a bullet body stands for (named here, not in an anonymous namespace: World::Impl holds it)
enum class Role { kFloor, kWall, kBlock, kPlate, kRobot };

inline btTransform ToBullet(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
}

inline Eigen::Isometry3d FromBullet(const btTransform& T) {
  const btQuaternion q = T.getRotation();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z());
  return X;
}

inline Eigen::Vector3d FromBullet(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace internal
using internal::FromBullet;
using internal::Role;
using internal::ToBullet;

struct World::Impl {
  struct Body {
    std::string name;
    Role role = Role::kBlock;
    int link = -1;  // robot link index for kRobot
    std::vector<std::unique_ptr<btCollisionShape>> shapes;  // shapes[0] is the body's own shape
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;  // every body but a dynamic robot's links
    // a dynamic robot's link: its collider in the multibody (frames at the link's com)
    std::unique_ptr<btMultiBodyLinkCollider> collider;
    Eigen::Vector3d p_LCom = Eigen::Vector3d::Zero();
    btCollisionObject* object = nullptr;  // body or collider
    double mass_kg = 0.0;
    // a held block: the link it follows (-1 when free), its pose there, the links it may touch
    int attach_link = -1;
    Eigen::Isometry3d X_LB = Eigen::Isometry3d::Identity();
    std::vector<char> gripper_link;  // per tree link index
  };

  // robot links, and blocks held by the robot
  static bool RobotLike(const Body& b) { return b.role == Role::kRobot || b.attach_link >= 0; }

  Body& Find(const std::string& name) {
    for (auto& b : bodies) {
      if (b->name == name) return *b;
    }
    throw Error("sim: no body named '" + name + "'");
  }

  // links that belong with the gripper of `link`: up through fixed joints to the last moving
  // joint's child, then that link's whole subtree
  std::vector<char> GripperLinks(int link) const {
    const auto& links = robot->links();
    const auto& joints = robot->joints();
    int root = link;
    while (links[root].parent_joint >= 0 && joints[links[root].parent_joint].kind == robot::Joint::Kind::kFixed) {
      root = joints[links[root].parent_joint].parent_link;
    }
    std::vector<char> out(links.size(), 0);
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      out[l] = 1;
      for (int j : links[l].child_joints) stack.push_back(joints[j].child_link);
    }
    return out;
  }

  // bullet's default pools hold 4096 manifolds and 4096 algorithms (~4.5 MB, every element
  // written when the world is made); a scene has a few hundred pairs at most, and past the pool
  // bullet allocates on the heap, so smaller pools change nothing but the cost of a world
  static btDefaultCollisionConstructionInfo PoolSizes() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 512;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 512;
    return info;
  }

  WorldOptions options;
  btDefaultCollisionConfiguration config{PoolSizes()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  // the dynamic robot (options.robot_dynamics): one multibody, a motor and a limit per moving joint
  std::unique_ptr<btMultiBody> multibody;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;          // per tree joint (null: fixed)
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  void CoupleMimics();
  double position_gain = 0.2, velocity_gain = 1.0;
  void BuildMultibody();
  void ResetMultibody(const Eigen::VectorXd& q_new);
  void ReadMultibody() const;  // q from the multibody's joints
  btMultiBodyDynamicsWorld& multibody_world() { return static_cast<btMultiBodyDynamicsWorld&>(*world); }
  std::vector<std::unique_ptr<Body>> bodies;
  const robot::KinematicTree* robot = nullptr;
  mutable Eigen::VectorXd q;
  double time_s = 0.0;
  int robot_base_body = -1;

  Body& Add(std::string name, Role role, std::unique_ptr<btCollisionShape> shape, double mass_kg, double friction,
            const Eigen::Isometry3d& X_WB) {
    auto b = std::make_unique<Body>();
    b->name = std::move(name);
    b->role = role;
    btVector3 inertia(0, 0, 0);
    if (mass_kg > 0) shape->calculateLocalInertia(mass_kg, inertia);
    b->motion = std::make_unique<btDefaultMotionState>(ToBullet(X_WB));
    btRigidBody::btRigidBodyConstructionInfo info(mass_kg, b->motion.get(), shape.get(), inertia);
    info.m_friction = friction;
    info.m_restitution = 0.0;
    b->body = std::make_unique<btRigidBody>(info);
    b->mass_kg = mass_kg;
    b->body->setUserIndex(static_cast<int>(bodies.size()));
    b->object = b->body.get();
    b->shapes.push_back(std::move(shape));
    world->addRigidBody(b->body.get());
    bodies.push_back(std::move(b));
    return *bodies.back();
  }

  std::unique_ptr<btCollisionShape> BoxShape(const Eigen::Vector3d& size_m) const {
    auto shape = std::make_unique<btBoxShape>(btVector3(size_m.x() / 2, size_m.y() / 2, size_m.z() / 2));
    shape->setMargin(options.collision_margin_m);
    return shape;
  }

  // a convex part's hull, shrunk by the collision margin so that the margin bullet adds around
  // it puts the surface back where the mesh has it (as btBoxShape does inside its size)
  std::unique_ptr<btCollisionShape> HullShape(const scene::ConvexPart& part, const std::string& body) const;

  // a scene object's shape: a box, a cylinder, or a mesh's convex hulls (one part: the hull
  // itself; several: a compound of them, its children in `children`)
  std::unique_ptr<btCollisionShape> ObjectShape(const scene::Box& object,
                                                std::vector<std::unique_ptr<btCollisionShape>>& children) const;

  void AddBox(const scene::Box& box, Role role) {
    std::vector<std::unique_ptr<btCollisionShape>> children;
    std::unique_ptr<btCollisionShape> shape = ObjectShape(box, children);
    Body& b = Add(box.name, role, std::move(shape), box.mass_kg, box.friction, box.X_WB());
    for (auto& c : children) b.shapes.push_back(std::move(c));
  }

  // a link's collision primitives as one compound, in the frame X_FL * (link frame); the children
  // go to `children` (the compound does not own them)
  std::unique_ptr<btCompoundShape> LinkCompound(const robot::Link& link, const Eigen::Isometry3d& X_FL,
                                                std::vector<std::unique_ptr<btCollisionShape>>& children) const {
    auto compound = std::make_unique<btCompoundShape>();
    for (const robot::Shape& s : link.collisions) {
      std::unique_ptr<btCollisionShape> child;
      switch (s.kind) {
        case robot::Shape::Kind::kBox: child = BoxShape(s.box_size_m); break;
        case robot::Shape::Kind::kCylinder:
          child = std::make_unique<btCylinderShapeZ>(btVector3(s.radius_m, s.radius_m, s.length_m / 2));
          break;
        case robot::Shape::Kind::kSphere: child = std::make_unique<btSphereShape>(s.radius_m); break;
        case robot::Shape::Kind::kMesh:
          throw Error("sim: link '" + link.name + "' has a mesh collision shape; use primitives");
      }
      child->setMargin(options.collision_margin_m);
      compound->addChildShape(ToBullet(X_FL * s.X_LS), child.get());
      children.push_back(std::move(child));
    }
    return compound;
  }

  void AddRobotLink(int link_index) {
    const robot::Link& link = robot->links()[link_index];
    if (link.collisions.empty()) return;
    std::vector<std::unique_ptr<btCollisionShape>> children;
    std::unique_ptr<btCompoundShape> compound = LinkCompound(link, Eigen::Isometry3d::Identity(), children);
    Body& b = Add(link.name, Role::kRobot, std::move(compound), 0.0, 0.5, Eigen::Isometry3d::Identity());
    for (auto& c : children) b.shapes.push_back(std::move(c));
    b.link = link_index;
    b.body->setCollisionFlags(b.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    b.body->setActivationState(DISABLE_DEACTIVATION);
    if (link.parent_joint < 0) robot_base_body = b.body->getUserIndex();
  }

  const Body& BodyOf(const btCollisionObject* o) const { return *bodies[o->getUserIndex()]; }
  // a body's world box (bodies and colliders alike)
  static void Aabb(const Body& b, btVector3& lo, btVector3& hi) {
    b.object->getCollisionShape()->getAabb(b.object->getWorldTransform(), lo, hi);
  }

  std::vector<Contact> ToContacts(const std::map<std::pair<int, int>, Contact>& best) const {
    std::vector<Contact> out;
    for (const auto& [key, c] : best) out.push_back(c);
    std::sort(out.begin(), out.end(), [](const Contact& a, const Contact& b) { return a.distance_m < b.distance_m; });
    return out;
  }

  static void Keep(std::map<std::pair<int, int>, Contact>& best, int ia, int ib, const Body& a, const Body& b,
                   const btManifoldPoint& p) {
    const std::pair<int, int> key = ia < ib ? std::make_pair(ia, ib) : std::make_pair(ib, ia);
    auto it = best.find(key);
    if (it == best.end() || p.getDistance() < it->second.distance_m) {
      best[key] = Contact{a.name, b.name, p.getDistance(), FromBullet(p.getPositionWorldOnB()), 0.0};
    }
  }
};

}  // namespace pushtamp::sim
