#include "engine/sim/world.h"

#include <algorithm>
#include <map>

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>
#include <LinearMath/btGeometryUtil.h>

#include "engine/sim/world_impl.h"

namespace pushtamp::sim {

std::unique_ptr<btCollisionShape> World::Impl::HullShape(const scene::ConvexPart& part, const std::string& body) const {
  // btGeometryUtil's tolerances are absolute (faces of 1e-2 square units, 1e-2 units off a plane):
  // made for shapes a metre across, so it works in millimetres here
  constexpr btScalar kUnitsPerMetre = 1000;
  btAlignedObjectArray<btVector3> points, planes, shrunk;
  for (const Eigen::Vector3d& v : part.vertices_B) points.push_back(kUnitsPerMetre * btVector3(v.x(), v.y(), v.z()));
  btGeometryUtil::getPlaneEquationsFromVertices(points, planes);
  const btScalar margin = static_cast<btScalar>(options.collision_margin_m);
  for (int i = 0; i < planes.size(); ++i) planes[i][3] += margin * kUnitsPerMetre;
  btGeometryUtil::getVerticesFromPlaneEquations(planes, shrunk);
  if (shrunk.size() < 4) {
    throw Error("sim: object '" + body + "': a convex part of its mesh is thinner than twice the collision margin");
  }
  for (int i = 0; i < shrunk.size(); ++i) shrunk[i] /= kUnitsPerMetre;
  auto hull = std::make_unique<btConvexHullShape>(&shrunk[0].getX(), shrunk.size(), sizeof(btVector3));
  hull->setMargin(margin);
  hull->optimizeConvexHull();
  return hull;
}

std::unique_ptr<btCollisionShape> World::Impl::ObjectShape(const scene::Box& object,
                                                           std::vector<std::unique_ptr<btCollisionShape>>& children) const {
  switch (object.shape.kind) {
    case scene::Shape::Kind::kBox: return BoxShape(object.size_m);
    case scene::Shape::Kind::kCylinder: {
      // btCylinderShape keeps its margin inside the radius and length it is given
      const double r = object.shape.radius_m, h = object.shape.length_m / 2.0;
      auto shape = std::make_unique<btCylinderShapeZ>(btVector3(r, r, h));
      shape->setMargin(options.collision_margin_m);
      return shape;
    }
    case scene::Shape::Kind::kMesh: {
      if (!object.shape.mesh) throw Error("sim: object '" + object.name + "' is a mesh with no mesh read");
      const std::vector<scene::ConvexPart>& parts = object.shape.mesh->parts;
      if (parts.size() == 1) return HullShape(parts[0], object.name);
      auto compound = std::make_unique<btCompoundShape>();
      for (const scene::ConvexPart& part : parts) {
        children.push_back(HullShape(part, object.name));
        compound->addChildShape(btTransform::getIdentity(), children.back().get());
      }
      return compound;
    }
  }
  throw Error("sim: object '" + object.name + "' has an unknown shape");
}

World::World(const scene::Scene& scene, const robot::KinematicTree* robot, const WorldOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.options = options;
  // a multibody world only for the dynamic robot: every other world keeps bullet's plain solver
  if (options.robot_dynamics && robot) {
    auto solver = std::make_unique<btMultiBodyConstraintSolver>();
    w.world = std::make_unique<btMultiBodyDynamicsWorld>(&w.dispatcher, &w.broadphase, solver.get(), &w.config);
    w.solver = std::move(solver);
    // two friction directions at every contact point: a cube held between two pads resists
    // turning about the closing axis (bullet's default is one, along the sliding velocity)
    w.world->getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  } else {
    w.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    w.world = std::make_unique<btDiscreteDynamicsWorld>(&w.dispatcher, &w.broadphase, w.solver.get(), &w.config);
  }
  w.world->setGravity(btVector3(0, 0, -options.gravity_mps2));
  w.world->getSolverInfo().m_numIterations = options.solver_iterations;
  w.world->getSolverInfo().m_splitImpulsePenetrationThreshold = -options.split_impulse_depth_m;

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
    w.q = Eigen::VectorXd::Zero(robot->num_positions());
    if (options.robot_dynamics) {
      w.BuildMultibody();
    } else {
      for (int i = 0; i < static_cast<int>(robot->links().size()); ++i) w.AddRobotLink(i);
    }
    SetRobotPositions(w.q);
  }
}

World::~World() {
  Impl& w = *impl_;
  if (w.multibody) {
    for (auto& m : w.motors) {
      if (m) w.multibody_world().removeMultiBodyConstraint(m.get());
    }
    for (auto& l : w.limits) w.multibody_world().removeMultiBodyConstraint(l.get());
    w.multibody_world().removeMultiBody(w.multibody.get());
  }
  for (auto& b : w.bodies) {
    if (b->body) {
      w.world->removeRigidBody(b->body.get());
    } else {
      w.world->removeCollisionObject(b->object);
    }
  }
}

void World::SetRobotPositions(const Eigen::VectorXd& q) {
  Impl& w = *impl_;
  if (!w.robot) throw Error("sim: this world has no robot");
  if (w.multibody) {
    w.ResetMultibody(q);
    return;
  }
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
  if (w.multibody) throw Error("sim: MoveRobotTo places kinematic links; a dynamic robot is driven (DriveRobot)");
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
  if (w.multibody) throw Error("sim: a dynamic robot holds a block with its fingers, not by Attach");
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

const Eigen::VectorXd& World::robot_positions() const {
  if (impl_->multibody) impl_->ReadMultibody();
  return impl_->q;
}

void World::Step(int steps) {
  Impl& w = *impl_;
  for (int i = 0; i < steps; ++i) {
    if (w.multibody) w.CoupleMimics();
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
  return Settle(max_time_s, speed_tolerance_mps, {});
}

SettleResult World::Settle(double max_time_s, double speed_tolerance_mps, const std::function<void()>& after_step) {
  Impl& w = *impl_;
  SettleResult r;
  constexpr int kQuietStepsNeeded = 12;
  int quiet = 0;
  while (r.simulated_s < max_time_s) {
    Step(1);
    if (after_step) after_step();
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
    if (b->name != name) continue;
    // a collider's frame is its link's centre of mass
    if (b->collider) return FromBullet(b->object->getWorldTransform()) * Eigen::Translation3d(-b->p_LCom);
    return FromBullet(b->object->getWorldTransform());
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
    World::Impl::Aabb(A, lo, hi);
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
    const int i = b->object->getUserIndex();
    if (!World::Impl::RobotLike(*b) || filter.skipped_link[i] || filter.ignored_body[i]) continue;
    callback.querying = i;
    w.world->contactTest(b->object, callback);
    if (stop_at_first && !callback.best.empty()) return callback.best;
  }
  callback.self_pair = true;
  for (const auto& [ia, ib] : filter.self_pairs) {
    btVector3 amin, amax, bmin, bmax;
    World::Impl::Aabb(*w.bodies[ia], amin, amax);
    World::Impl::Aabb(*w.bodies[ib], bmin, bmax);
    if (!TestAabbAgainstAabb2(amin, amax, bmin, bmax)) continue;
    w.world->contactPairTest(w.bodies[ia]->object, w.bodies[ib]->object, callback);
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

std::vector<Contact> World::StepContacts(double max_distance_m) const {
  const Impl& w = *impl_;
  std::map<std::pair<int, int>, Contact> best;
  std::map<std::pair<int, int>, double> impulse;
  std::map<std::pair<int, int>, int> points;
  btDispatcher* dispatcher = w.world->getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const int ia = manifold->getBody0()->getUserIndex(), ib = manifold->getBody1()->getUserIndex();
    if (ia < 0 || ib < 0) continue;
    const Impl::Body& A = *w.bodies[ia];
    const Impl::Body& B = *w.bodies[ib];
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& p = manifold->getContactPoint(c);
      if (p.getDistance() >= max_distance_m) continue;
      Impl::Keep(best, ia, ib, A, B, p);
      const auto key = ia < ib ? std::make_pair(ia, ib) : std::make_pair(ib, ia);
      impulse[key] += p.getAppliedImpulse();
      ++points[key];
    }
  }
  for (auto& [key, c] : best) {
    c.normal_force_n = impulse[key] / w.options.time_step_s;
    c.points = points[key];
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

int World::ConvexParts(const std::string& name) const {
  for (const auto& b : impl_->bodies) {
    if (b->name != name) continue;
    const btCollisionShape* shape = b->object->getCollisionShape();
    if (!shape->isCompound()) return shape->isConvex() ? 1 : 0;
    return static_cast<const btCompoundShape*>(shape)->getNumChildShapes();
  }
  throw Error("sim: no body named '" + name + "'");
}

std::vector<std::string> World::body_names() const {
  std::vector<std::string> names;
  for (const auto& b : impl_->bodies) names.push_back(b->name);
  return names;
}

}  // namespace pushtamp::sim
