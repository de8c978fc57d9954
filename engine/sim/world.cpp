#include "engine/sim/world.h"

#include <algorithm>
#include <map>

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include "engine/common/error.h"

namespace pushtamp::sim {

namespace internal {
// what a bullet body stands for (named here, not in an anonymous namespace: World::Impl holds it)
enum class Role { kFloor, kWall, kBlock, kPlate, kRobot };
}  // namespace internal
using internal::Role;

namespace {

btTransform ToBullet(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
}

Eigen::Isometry3d FromBullet(const btTransform& T) {
  const btQuaternion q = T.getRotation();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z());
  return X;
}

Eigen::Vector3d FromBullet(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

struct World::Impl {
  struct Body {
    std::string name;
    Role role = Role::kBlock;
    int link = -1;  // robot link index for kRobot
    std::vector<std::unique_ptr<btCollisionShape>> shapes;  // shapes[0] is the body's own shape
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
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
  btSequentialImpulseConstraintSolver solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<std::unique_ptr<Body>> bodies;
  const robot::KinematicTree* robot = nullptr;
  Eigen::VectorXd q;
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

  void AddBox(const scene::Box& box, Role role) {
    Add(box.name, role, BoxShape(box.size_m), box.mass_kg, box.friction, box.X_WB());
  }

  void AddRobotLink(int link_index) {
    const robot::Link& link = robot->links()[link_index];
    if (link.collisions.empty()) return;
    auto compound = std::make_unique<btCompoundShape>();
    std::vector<std::unique_ptr<btCollisionShape>> children;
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
      compound->addChildShape(ToBullet(s.X_LS), child.get());
      children.push_back(std::move(child));
    }
    Body& b = Add(link.name, Role::kRobot, std::move(compound), 0.0, 0.5, Eigen::Isometry3d::Identity());
    for (auto& c : children) b.shapes.push_back(std::move(c));
    b.link = link_index;
    b.body->setCollisionFlags(b.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    b.body->setActivationState(DISABLE_DEACTIVATION);
    if (link.parent_joint < 0) robot_base_body = b.body->getUserIndex();
  }

  const Body& BodyOf(const btCollisionObject* o) const { return *bodies[o->getUserIndex()]; }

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
      best[key] = Contact{a.name, b.name, p.getDistance(), FromBullet(p.getPositionWorldOnB())};
    }
  }
};

World::World(const scene::Scene& scene, const robot::KinematicTree* robot, const WorldOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.options = options;
  w.world = std::make_unique<btDiscreteDynamicsWorld>(&w.dispatcher, &w.broadphase, &w.solver, &w.config);
  w.world->setGravity(btVector3(0, 0, -options.gravity_mps2));
  w.world->getSolverInfo().m_numIterations = options.solver_iterations;

  w.Add("floor", Role::kFloor, std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0), 0.0, 1.0,
        Eigen::Isometry3d::Identity());
  for (const scene::Box& wall : scene.walls) w.AddBox(wall, Role::kWall);
  for (const scene::Box& block : scene.blocks) w.AddBox(block, Role::kBlock);
  w.AddBox(scene.plate, Role::kPlate);
  if (options.start_asleep) {
    for (auto& b : w.bodies) {
      if (b->role == Role::kBlock || b->role == Role::kWall) b->body->setActivationState(ISLAND_SLEEPING);
    }
  }
  if (robot) {
    w.robot = robot;
    for (int i = 0; i < static_cast<int>(robot->links().size()); ++i) w.AddRobotLink(i);
    w.q = Eigen::VectorXd::Zero(robot->num_positions());
    SetRobotPositions(w.q);
  }
}

World::~World() {
  for (auto& b : impl_->bodies) impl_->world->removeRigidBody(b->body.get());
}

void World::SetRobotPositions(const Eigen::VectorXd& q) {
  Impl& w = *impl_;
  if (!w.robot) throw Error("sim: this world has no robot");
  const std::vector<Eigen::Isometry3d> X_WL = w.robot->LinkPoses(q);
  w.q = q;
  // robot links, then the blocks they hold, at once and at rest
  auto place = [&](Impl::Body& b, const Eigen::Isometry3d& X_WB) {
    const btTransform T = ToBullet(X_WB);
    b.motion->setWorldTransform(T);
    b.body->setWorldTransform(T);
    b.body->setInterpolationWorldTransform(T);
    b.body->setLinearVelocity(btVector3(0, 0, 0));
    b.body->setAngularVelocity(btVector3(0, 0, 0));
    w.world->updateSingleAabb(b.body.get());
  };
  for (auto& b : w.bodies) {
    if (b->role == Role::kRobot) place(*b, X_WL[b->link]);
  }
  for (auto& b : w.bodies) {
    if (b->attach_link >= 0) place(*b, X_WL[b->attach_link] * b->X_LB);
  }
}

void World::MoveRobotTo(const Eigen::VectorXd& q) {
  Impl& w = *impl_;
  if (!w.robot) throw Error("sim: this world has no robot");
  const std::vector<Eigen::Isometry3d> X_WL = w.robot->LinkPoses(q);
  w.q = q;
  // only the motion state: bullet derives the link velocity from the last step's transform
  for (auto& b : w.bodies) {
    if (b->role == Role::kRobot) b->motion->setWorldTransform(ToBullet(X_WL[b->link]));
    if (b->attach_link >= 0) b->motion->setWorldTransform(ToBullet(X_WL[b->attach_link] * b->X_LB));
  }
}

void World::Attach(const std::string& block, const std::string& link, const Eigen::Isometry3d& X_LB) {
  Impl& w = *impl_;
  if (!w.robot) throw Error("sim: this world has no robot");
  Impl::Body& b = w.Find(block);
  if (b.role != Role::kBlock) throw Error("sim: only blocks can be attached, not '" + block + "'");
  if (b.attach_link >= 0) throw Error("sim: block '" + block + "' is already attached");
  const int l = w.robot->LinkIndex(link);
  w.world->removeRigidBody(b.body.get());
  b.body->setMassProps(0.0, btVector3(0, 0, 0));
  b.body->setCollisionFlags(b.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  b.body->setActivationState(DISABLE_DEACTIVATION);
  b.body->setLinearVelocity(btVector3(0, 0, 0));
  b.body->setAngularVelocity(btVector3(0, 0, 0));
  b.attach_link = l;
  b.X_LB = X_LB;
  b.gripper_link = w.GripperLinks(l);
  w.world->addRigidBody(b.body.get());
  const btTransform T = ToBullet(w.robot->LinkPose(w.q, l) * X_LB);
  b.motion->setWorldTransform(T);
  b.body->setWorldTransform(T);
  b.body->setInterpolationWorldTransform(T);
  w.world->updateSingleAabb(b.body.get());
}

void World::Detach(const std::string& block) {
  Impl& w = *impl_;
  Impl::Body& b = w.Find(block);
  if (b.attach_link < 0) throw Error("sim: block '" + block + "' is not attached");
  w.world->removeRigidBody(b.body.get());
  btVector3 inertia(0, 0, 0);
  b.shapes[0]->calculateLocalInertia(b.mass_kg, inertia);
  b.body->setCollisionFlags(b.body->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
  b.body->setMassProps(b.mass_kg, inertia);
  b.body->updateInertiaTensor();
  b.body->setLinearVelocity(btVector3(0, 0, 0));
  b.body->setAngularVelocity(btVector3(0, 0, 0));
  b.attach_link = -1;
  b.gripper_link.clear();
  w.world->addRigidBody(b.body.get());
  b.body->forceActivationState(ACTIVE_TAG);
  b.body->activate(true);
}

bool World::IsAttached(const std::string& block) const {
  for (const auto& b : impl_->bodies) {
    if (b->name == block) return b->attach_link >= 0;
  }
  throw Error("sim: no body named '" + block + "'");
}

const Eigen::VectorXd& World::robot_positions() const { return impl_->q; }

void World::Step(int steps) {
  Impl& w = *impl_;
  for (int i = 0; i < steps; ++i) {
    w.world->stepSimulation(static_cast<btScalar>(w.options.time_step_s), 1, static_cast<btScalar>(w.options.time_step_s));
    w.time_s += w.options.time_step_s;
  }
}

double World::time_s() const { return impl_->time_s; }
const WorldOptions& World::options() const { return impl_->options; }

double World::FastestBodySpeed() const {
  double fastest = 0.0;
  for (const auto& b : impl_->bodies) {
    if (b->role != Role::kBlock && b->role != Role::kWall) continue;
    // a point on the body's edge moves at most |v| + |omega| * half-diagonal
    btVector3 aabb_min, aabb_max;
    b->shapes[0]->getAabb(btTransform::getIdentity(), aabb_min, aabb_max);
    const double radius = 0.5 * (aabb_max - aabb_min).length();
    fastest = std::max<double>(fastest, b->body->getLinearVelocity().length() +
                                           b->body->getAngularVelocity().length() * radius);
  }
  return fastest;
}

SettleResult World::Settle(double max_time_s, double speed_tolerance_mps) {
  Impl& w = *impl_;
  SettleResult r;
  constexpr int kQuietStepsNeeded = 12;
  int quiet = 0;
  while (r.simulated_s < max_time_s) {
    Step(1);
    r.simulated_s += w.options.time_step_s;
    const double fastest = FastestBodySpeed();
    r.max_speed_mps = fastest;
    quiet = fastest < speed_tolerance_mps ? quiet + 1 : 0;
    if (quiet >= kQuietStepsNeeded) {
      r.settled = true;
      break;
    }
  }
  return r;
}

void World::ReadBack(scene::Scene& scene) const {
  auto read = [&](scene::Box& box) { box.set_X_WB(BodyPose(box.name)); };
  for (scene::Box& b : scene.blocks) read(b);
  for (scene::Box& wall : scene.walls) read(wall);
}

Eigen::Isometry3d World::BodyPose(const std::string& name) const {
  for (const auto& b : impl_->bodies) {
    if (b->name == name) return FromBullet(b->body->getWorldTransform());
  }
  throw Error("sim: no body named '" + name + "'");
}

std::vector<Contact> World::RobotContacts(double max_distance_m) {
  if (!impl_->robot) return {};
  return RobotContacts(MakeCollisionFilter({}, {}, {}, max_distance_m));
}

CollisionFilter World::MakeCollisionFilter(const std::vector<std::string>& ignore_bodies,
                                           const std::vector<std::string>& skip_links,
                                           const std::vector<std::pair<std::string, std::string>>& self_pairs,
                                           double max_distance_m) const {
  const Impl& w = *impl_;
  auto index = [&](const std::string& name, bool robot_only) {
    for (size_t i = 0; i < w.bodies.size(); ++i) {
      if (w.bodies[i]->name == name && (!robot_only || w.bodies[i]->role == Role::kRobot)) return static_cast<int>(i);
    }
    throw Error("sim: no " + std::string(robot_only ? "robot link with collision geometry" : "body") + " named '" +
                name + "'");
  };
  CollisionFilter f;
  f.ignored_body.assign(w.bodies.size(), 0);
  f.skipped_link.assign(w.bodies.size(), 0);
  f.max_distance_m = max_distance_m;
  for (const std::string& n : ignore_bodies) f.ignored_body[index(n, false)] = 1;
  for (const std::string& n : skip_links) f.skipped_link[index(n, true)] = 1;
  for (const auto& [a, b] : self_pairs) f.self_pairs.emplace_back(index(a, true), index(b, true));
  return f;
}

namespace {

// collects the contacts that pass a filter, the deepest per body pair
struct FilteredCallback : btCollisionWorld::ContactResultCallback {
  const World::Impl* w = nullptr;
  const CollisionFilter* filter = nullptr;
  bool self_pair = false;
  int querying = -1;  // the robot body whose contacts are being collected
  std::map<std::pair<int, int>, Contact> best;
  // the same rules as addSingleResult, before bullet runs the narrow phase on a pair
  bool needsCollision(btBroadphaseProxy* proxy) const override;
  btScalar addSingleResult(btManifoldPoint& p, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override;
};

}  // namespace

bool FilteredCallback::needsCollision(btBroadphaseProxy* proxy) const {
  if (!ContactResultCallback::needsCollision(proxy)) return false;
  if (self_pair || querying < 0) return true;
  const int ib = static_cast<const btCollisionObject*>(proxy->m_clientObject)->getUserIndex();
  if (ib < 0 || ib >= static_cast<int>(w->bodies.size())) return true;
  if (filter->ignored_body[ib] || filter->ignored_body[querying]) return false;
  const World::Impl::Body& A = *w->bodies[querying];
  const World::Impl::Body& B = *w->bodies[ib];
  if (A.role == Role::kRobot && B.role == Role::kRobot) return false;
  if (World::Impl::RobotLike(A) && World::Impl::RobotLike(B)) {
    if (A.attach_link >= 0 && B.attach_link >= 0) return false;
    const World::Impl::Body& held = A.attach_link >= 0 ? A : B;
    const World::Impl::Body& link = A.attach_link >= 0 ? B : A;
    if (held.gripper_link[link.link]) return false;
  }
  const int base = w->robot_base_body;
  if ((querying == base && B.role == Role::kFloor) || (ib == base && A.role == Role::kFloor)) return false;
  // the floor is the plane z = 0: a body whose bounding box lies higher than the counted
  // distance cannot come that close (skips a compound-vs-plane narrow phase per link and query)
  if (B.role == Role::kFloor) {
    btVector3 lo, hi;
    A.body->getAabb(lo, hi);
    if (lo.z() > filter->max_distance_m) return false;
  }
  return true;
}

btScalar FilteredCallback::addSingleResult(btManifoldPoint& p, const btCollisionObjectWrapper* a, int, int,
                                           const btCollisionObjectWrapper* b, int, int) {
  if (p.getDistance() >= filter->max_distance_m) return 0;
  const int ia = a->getCollisionObject()->getUserIndex(), ib = b->getCollisionObject()->getUserIndex();
  const World::Impl::Body& A = *w->bodies[ia];
  const World::Impl::Body& B = *w->bodies[ib];
  if (!self_pair) {
    if (filter->ignored_body[ia] || filter->ignored_body[ib]) return 0;
    if (A.role == Role::kRobot && B.role == Role::kRobot) return 0;
    if (World::Impl::RobotLike(A) && World::Impl::RobotLike(B)) {
      // a held block against the robot: only links outside the gripper count
      if (A.attach_link >= 0 && B.attach_link >= 0) return 0;
      const World::Impl::Body& held = A.attach_link >= 0 ? A : B;
      const World::Impl::Body& link = A.attach_link >= 0 ? B : A;
      if (held.gripper_link[link.link]) return 0;
    }
    // the base stands on the floor
    const int base = w->robot_base_body;
    if ((ia == base && B.role == Role::kFloor) || (ib == base && A.role == Role::kFloor)) return 0;
  }
  World::Impl::Keep(best, ia, ib, A, B, p);
  return 0;
}

namespace {

// world contacts of every checked link, then the self pairs whose boxes overlap; stop_at_first
// ends the query at the first contact found
std::map<std::pair<int, int>, Contact> QueryRobot(World::Impl& w, const CollisionFilter& filter, bool stop_at_first) {
  FilteredCallback callback;
  callback.w = &w;
  callback.filter = &filter;
  for (auto& b : w.bodies) {
    const int i = b->body->getUserIndex();
    if (!World::Impl::RobotLike(*b) || filter.skipped_link[i] || filter.ignored_body[i]) continue;
    callback.querying = i;
    w.world->contactTest(b->body.get(), callback);
    if (stop_at_first && !callback.best.empty()) return callback.best;
  }
  callback.self_pair = true;
  for (const auto& [ia, ib] : filter.self_pairs) {
    btVector3 amin, amax, bmin, bmax;
    w.bodies[ia]->body->getAabb(amin, amax);
    w.bodies[ib]->body->getAabb(bmin, bmax);
    if (!TestAabbAgainstAabb2(amin, amax, bmin, bmax)) continue;
    w.world->contactPairTest(w.bodies[ia]->body.get(), w.bodies[ib]->body.get(), callback);
    if (stop_at_first && !callback.best.empty()) return callback.best;
  }
  return callback.best;
}

}  // namespace

std::vector<Contact> World::RobotContacts(const CollisionFilter& filter) {
  return impl_->ToContacts(QueryRobot(*impl_, filter, false));
}

bool World::RobotInCollision(const CollisionFilter& filter) { return !QueryRobot(*impl_, filter, true).empty(); }

std::vector<std::string> World::robot_link_bodies() const {
  std::vector<std::string> names;
  for (const auto& b : impl_->bodies) {
    if (b->role == Role::kRobot) names.push_back(b->name);
  }
  return names;
}

std::vector<Contact> World::RobotContactsAt(const Eigen::VectorXd& q) {
  SetRobotPositions(q);
  return RobotContacts();
}

std::vector<Contact> World::Contacts(double max_distance_m) {
  Impl& w = *impl_;
  w.world->performDiscreteCollisionDetection();
  std::map<std::pair<int, int>, Contact> best;
  btDispatcher* dispatcher = w.world->getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const int ia = manifold->getBody0()->getUserIndex(), ib = manifold->getBody1()->getUserIndex();
    const Impl::Body& A = *w.bodies[ia];
    const Impl::Body& B = *w.bodies[ib];
    if (Impl::RobotLike(A) || Impl::RobotLike(B)) continue;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& p = manifold->getContactPoint(c);
      if (p.getDistance() < max_distance_m) Impl::Keep(best, ia, ib, A, B, p);
    }
  }
  return w.ToContacts(best);
}

std::optional<RayHit> World::RayCast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const {
  const btVector3 from(from_W.x(), from_W.y(), from_W.z()), to(to_W.x(), to_W.y(), to_W.z());
  btCollisionWorld::ClosestRayResultCallback callback(from, to);
  // the gjk cast is exact on boxes; the default subsimplex cast can stop millimetres short
  callback.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  impl_->world->rayTest(from, to, callback);
  if (!callback.hasHit()) return std::nullopt;
  return RayHit{impl_->BodyOf(callback.m_collisionObject).name, FromBullet(callback.m_hitPointWorld)};
}

std::vector<std::string> World::body_names() const {
  std::vector<std::string> names;
  for (const auto& b : impl_->bodies) names.push_back(b->name);
  return names;
}

}  // namespace pushtamp::sim
