#include <algorithm>

#include "engine/sim/world_impl.h"

namespace pushtamp::sim {

namespace {

// featherstone needs mass and inertia on every link; a frame (the flange, the tool centre) gets a
// negligible one
constexpr double kFrameMass_kg = 1e-4;
constexpr double kFrameInertia_kgm2 = 1e-9;

btVector3 DiagonalInertia(const robot::Link& link) {
  if (link.mass_kg <= 0.0) return btVector3(kFrameInertia_kgm2, kFrameInertia_kgm2, kFrameInertia_kgm2);
  // bullet's multibody takes a diagonal inertia in the com frame (link axes): the products of
  // inertia are dropped, as the urdf importer of pybullet does without an inertial rotation
  const Eigen::Vector3d d = link.I_LCom.diagonal().cwiseMax(kFrameInertia_kgm2);
  return btVector3(d.x(), d.y(), d.z());
}

double LinkMass(const robot::Link& link) { return link.mass_kg > 0.0 ? link.mass_kg : kFrameMass_kg; }

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

}  // namespace

void World::Impl::BuildMultibody() {
  const auto& links = robot->links();
  const auto& joints = robot->joints();
  const int n = static_cast<int>(links.size()) - 1;  // the root is the base
  multibody = std::make_unique<btMultiBody>(n, LinkMass(links[0]), DiagonalInertia(links[0]), true, false);
  multibody->setBaseWorldTransform(ToBullet(Eigen::Isometry3d(Eigen::Translation3d(links[0].p_LCom))));
  multibody->setLinearDamping(0.0);
  multibody->setAngularDamping(0.0);
  multibody->setHasSelfCollision(false);
  multibody->setUseGyroTerm(true);
  // links come depth-first from the root, so a link's parent has a smaller index: multibody link
  // i is tree link i + 1, its parent joint's frame is the link frame (urdf), its com frame the link
  // frame moved to the com
  for (int li = 1; li <= n; ++li) {
    const robot::Link& link = links[li];
    const robot::Joint& j = joints[link.parent_joint];
    const robot::Link& parent = links[j.parent_link];
    const int parent_mb = j.parent_link - 1;
    const btQuaternion rot_parent_to_this = ToBullet(j.X_PJ).getRotation().inverse();
    const btVector3 parent_com_to_pivot = ToBt(j.X_PJ.translation() - parent.p_LCom);
    const btVector3 pivot_to_com = ToBt(link.p_LCom);
    double m = LinkMass(link);
    btVector3 inertia = DiagonalInertia(link);
    if (options.finger_mass_kg > 0.0 && link.name.find("finger") != std::string::npos) {
      inertia *= options.finger_mass_kg / m;
      m = options.finger_mass_kg;
    }
    switch (j.kind) {
      case robot::Joint::Kind::kFixed:
        multibody->setupFixed(li - 1, m, inertia, parent_mb, rot_parent_to_this, parent_com_to_pivot, pivot_to_com);
        break;
      case robot::Joint::Kind::kPrismatic:
        multibody->setupPrismatic(li - 1, m, inertia, parent_mb, rot_parent_to_this, ToBt(j.axis_J), parent_com_to_pivot,
                                  pivot_to_com, true);
        break;
      case robot::Joint::Kind::kRevolute:
      case robot::Joint::Kind::kContinuous:
        multibody->setupRevolute(li - 1, m, inertia, parent_mb, rot_parent_to_this, ToBt(j.axis_J), parent_com_to_pivot,
                                 pivot_to_com, true);
        break;
    }
    multibody->getLink(li - 1).m_jointDamping = 0.0;
    multibody->getLink(li - 1).m_jointFriction = 0.0;
  }
  multibody->finalizeMultiDof();
  auto& mbw = multibody_world();
  mbw.addMultiBody(multibody.get());

  // colliders: the link's primitives in its com frame. not the base's: bullet files a multibody's
  // motors under the island of its base collider, and a fixed base's collider is static (no
  // island), which left the motors solved apart from the contacts they push against (a held
  // finger gave way). the base stands on the floor and nothing reaches it
  for (int li = 1; li <= n; ++li) {
    const robot::Link& link = links[li];
    if (link.collisions.empty()) continue;
    std::vector<std::unique_ptr<btCollisionShape>> children;
    std::unique_ptr<btCompoundShape> compound =
        LinkCompound(link, Eigen::Isometry3d(Eigen::Translation3d(-link.p_LCom)), children);
    auto b = std::make_unique<Body>();
    b->name = link.name;
    b->role = Role::kRobot;
    b->link = li;
    b->p_LCom = link.p_LCom;
    b->collider = std::make_unique<btMultiBodyLinkCollider>(multibody.get(), li - 1);
    b->collider->setCollisionShape(compound.get());
    const bool pad = link.name.find("finger") != std::string::npos;
    b->collider->setFriction(pad ? options.finger_pad_friction : options.robot_link_friction);
    // bullet's few contact points model a pad's patch poorly in torsion: the patch's torsional
    // friction, as a radius (bullet multiplies it with the other body's friction)
    if (pad) b->collider->setSpinningFriction(options.finger_pad_torsion_radius_m);
    // a friction anchor: bullet corrects the pads' contact points back where they stuck, so a held
    // cube does not creep out of the hand step by step under a steady load (pybullet's
    // "frictionAnchor")
    if (pad) b->collider->setCollisionFlags(b->collider->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    b->collider->setRestitution(0.0);
    b->collider->setUserIndex(static_cast<int>(bodies.size()));
    b->object = b->collider.get();
    b->shapes.push_back(std::move(compound));
    for (auto& c : children) b->shapes.push_back(std::move(c));
    mbw.addCollisionObject(b->collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (li == 0) {
      multibody->setBaseCollider(b->collider.get());
      robot_base_body = static_cast<int>(bodies.size());
    } else {
      multibody->getLink(li - 1).m_collider = b->collider.get();
    }
    bodies.push_back(std::move(b));
  }

  // a motor and the urdf's limits on every moving joint
  motors.resize(joints.size());
  for (int ji = 0; ji < static_cast<int>(joints.size()); ++ji) {
    const robot::Joint& j = joints[ji];
    if (j.kind == robot::Joint::Kind::kFixed) continue;
    const int mb_link = j.child_link - 1;
    const double effort = j.mimic_index >= 0 ? options.mimic_coupling_effort : j.max_effort;
    motors[ji] = std::make_unique<btMultiBodyJointMotor>(multibody.get(), mb_link, 0.0, effort * options.time_step_s);
    mbw.addMultiBodyConstraint(motors[ji].get());
    if (j.kind != robot::Joint::Kind::kContinuous) {
      limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(multibody.get(), mb_link, j.lower, j.upper));
      mbw.addMultiBodyConstraint(limits.back().get());
    }
  }
}

void World::Impl::ResetMultibody(const Eigen::VectorXd& q_new) {
  const auto& joints = robot->joints();
  for (const robot::Joint& j : joints) {
    if (j.kind == robot::Joint::Kind::kFixed) continue;
    const double v = j.mimic_index >= 0 ? j.mimic_multiplier * q_new[j.mimic_index] + j.mimic_offset : q_new[j.position_index];
    multibody->setJointPos(j.child_link - 1, v);
    multibody->setJointVel(j.child_link - 1, 0.0);
  }
  q = q_new;
  // the colliders where the joints now put them, and the motors holding there
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  multibody->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  for (auto& b : bodies) {
    if (b->collider) world->updateSingleAabb(b->collider.get());
  }
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    if (!motors[ji]) continue;
    motors[ji]->setPositionTarget(multibody->getJointPos(joints[ji].child_link - 1), position_gain);
    motors[ji]->setVelocityTarget(0.0, velocity_gain);
  }
}

void World::Impl::ReadMultibody() const {
  for (int i = 0; i < robot->num_positions(); ++i) q[i] = multibody->getJointPos(robot->position_joint(i).child_link - 1);
}

void World::DriveRobot(const Eigen::VectorXd& q_target, const Eigen::VectorXd& v_target) {
  Impl& w = *impl_;
  if (!w.multibody) throw Error("sim: DriveRobot needs a dynamic robot (WorldOptions::robot_dynamics)");
  const int n = w.robot->num_positions();
  if (q_target.size() != n || v_target.size() != n) {
    throw Error("sim: DriveRobot takes " + std::to_string(n) + " positions and velocities");
  }
  const auto& joints = w.robot->joints();
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    if (!w.motors[ji]) continue;
    const robot::Joint& j = joints[ji];
    if (j.mimic_index >= 0) continue;  // coupled to its leader at every step (CoupleMimics)
    w.motors[ji]->setPositionTarget(q_target[j.position_index], w.position_gain);
    w.motors[ji]->setVelocityTarget(v_target[j.position_index], w.velocity_gain);
  }
}

void World::SetDriveLimits(const Eigen::VectorXd& max_effort) {
  Impl& w = *impl_;
  if (!w.multibody) throw Error("sim: SetDriveLimits needs a dynamic robot (WorldOptions::robot_dynamics)");
  if (max_effort.size() != w.robot->num_positions()) {
    throw Error("sim: SetDriveLimits takes " + std::to_string(w.robot->num_positions()) + " efforts");
  }
  const auto& joints = w.robot->joints();
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    if (!w.motors[ji]) continue;
    const robot::Joint& j = joints[ji];
    if (j.mimic_index >= 0) continue;  // the coupling's effort (WorldOptions::mimic_coupling_effort)
    const double e = max_effort[j.position_index];
    if (!(e >= 0.0)) throw Error("sim: effort limit of joint '" + j.name + "' must be >= 0");
    w.motors[ji]->setMaxAppliedImpulse(e * w.options.time_step_s);
  }
}

void World::SetDriveSpeedLimits(const Eigen::VectorXd& max_speed) {
  Impl& w = *impl_;
  if (!w.multibody) throw Error("sim: SetDriveSpeedLimits needs a dynamic robot (WorldOptions::robot_dynamics)");
  if (max_speed.size() != w.robot->num_positions()) {
    throw Error("sim: SetDriveSpeedLimits takes " + std::to_string(w.robot->num_positions()) + " speeds");
  }
  const auto& joints = w.robot->joints();
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    if (!w.motors[ji]) continue;
    const robot::Joint& j = joints[ji];
    // the coupling follows its leader at up to twice its speed
    const double v = j.mimic_index >= 0 ? 2.0 * max_speed[j.mimic_index] : max_speed[j.position_index];
    if (!(v > 0.0)) throw Error("sim: speed limit of joint '" + j.name + "' must be > 0");
    w.motors[ji]->setRhsClamp(v);
  }
}

void World::Impl::CoupleMimics() {
  // a mimic joint's motor follows its leader's measured position and speed (the panda hand's
  // fingers share one drive through a rack: bullet's gear constraint did not hold them together
  // under a squeeze, so the mechanism is a stiff motor with its own effort limit)
  const auto& joints = robot->joints();
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    const robot::Joint& j = joints[ji];
    if (j.mimic_index < 0 || !motors[ji] || options.mimic_coupling_effort <= 0.0) continue;
    const int leader = robot->position_joint(j.mimic_index).child_link - 1;
    motors[ji]->setPositionTarget(j.mimic_multiplier * multibody->getJointPos(leader) + j.mimic_offset, 1.0);
    motors[ji]->setVelocityTarget(j.mimic_multiplier * multibody->getJointVel(leader), 1.0);
  }
}

void World::SetDriveGains(double position_gain, double velocity_gain) {
  Impl& w = *impl_;
  if (!w.multibody) throw Error("sim: SetDriveGains needs a dynamic robot (WorldOptions::robot_dynamics)");
  if (!(position_gain >= 0.0 && position_gain <= 1.0 && velocity_gain >= 0.0 && velocity_gain <= 1.0)) {
    throw Error("sim: drive gains must lie in [0, 1]");
  }
  w.position_gain = position_gain;
  w.velocity_gain = velocity_gain;
}

Eigen::VectorXd World::robot_velocities() const {
  const Impl& w = *impl_;
  if (!w.multibody) throw Error("sim: robot_velocities needs a dynamic robot (WorldOptions::robot_dynamics)");
  Eigen::VectorXd v(w.robot->num_positions());
  for (int i = 0; i < v.size(); ++i) v[i] = w.multibody->getJointVel(w.robot->position_joint(i).child_link - 1);
  return v;
}

void World::SetFingerPadAnchors(bool on) {
  Impl& w = *impl_;
  if (!w.multibody) throw Error("sim: SetFingerPadAnchors needs a dynamic robot (WorldOptions::robot_dynamics)");
  for (auto& b : w.bodies) {
    if (b->role != Role::kRobot || !b->collider || b->name.find("finger") == std::string::npos) continue;
    const int flags = b->collider->getCollisionFlags();
    b->collider->setCollisionFlags(on ? flags | btCollisionObject::CF_HAS_FRICTION_ANCHOR
                                      : flags & ~btCollisionObject::CF_HAS_FRICTION_ANCHOR);
    // the pads' cached contact points keep their anchors: they are dropped and found afresh
    w.broadphase.getOverlappingPairCache()->cleanProxyFromPairs(b->collider->getBroadphaseHandle(), &w.dispatcher);
  }
}

Eigen::VectorXd World::RobotEfforts() const {
  const Impl& w = *impl_;
  if (!w.multibody) throw Error("sim: RobotEfforts needs a dynamic robot (WorldOptions::robot_dynamics)");
  Eigen::VectorXd e = Eigen::VectorXd::Zero(w.robot->num_positions());
  const auto& joints = w.robot->joints();
  for (size_t ji = 0; ji < joints.size(); ++ji) {
    if (joints[ji].position_index >= 0) e[joints[ji].position_index] = w.motors[ji]->getAppliedImpulse(0) / w.options.time_step_s;
  }
  return e;
}

bool World::robot_dynamic() const { return impl_->multibody != nullptr; }

}  // namespace pushtamp::sim
