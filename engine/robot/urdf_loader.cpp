// kinematic tree construction from a urdf, through urdfdom
#include <functional>
#include <map>
#include <mutex>
#include <cmath>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/robot/kinematic_tree.h"

namespace pushtamp::robot {

namespace {

// collects urdfdom's console messages so they can go into the error we throw
class CapturingOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

Shape ToShape(const urdf::Geometry& geometry, const urdf::Pose& origin, const std::string& source,
              const std::string& link) {
  Shape s;
  s.X_LS = ToIsometry(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      s.kind = Shape::Kind::kBox;
      s.box_size_m = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(geometry);
      s.kind = Shape::Kind::kCylinder;
      s.radius_m = cyl.radius;
      s.length_m = cyl.length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      s.kind = Shape::Kind::kSphere;
      s.radius_m = static_cast<const urdf::Sphere&>(geometry).radius;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      s.kind = Shape::Kind::kMesh;
      std::filesystem::path path = mesh.filename;
      const std::string prefix = "package://";
      if (mesh.filename.rfind(prefix, 0) == 0) {
        path = AssetRoot() / mesh.filename.substr(prefix.size());
      } else if (path.is_relative() && !source.empty()) {
        path = std::filesystem::path(source).parent_path() / path;
      }
      s.mesh_path = path.string();
      s.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
    default:
      throw FileError(source, "link '" + link + "': unsupported geometry type");
  }
  return s;
}

}  // namespace

KinematicTree KinematicTree::FromUrdfFile(const std::filesystem::path& path) {
  return FromUrdfString(ReadTextFile(path), path.string());
}

KinematicTree KinematicTree::FromUrdfString(const std::string& xml, const std::string& source) {
  // urdfdom reports through a global console handler: serialise and capture
  static std::mutex parse_mutex;
  urdf::ModelInterfaceSharedPtr model;
  CapturingOutput capture;
  {
    std::lock_guard<std::mutex> lock(parse_mutex);
    console_bridge::useOutputHandler(&capture);
    model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
  }
  if (!model) {
    throw FileError(source, "malformed urdf: " + (capture.messages.empty() ? "parse failed" : capture.messages));
  }

  KinematicTree tree;
  tree.name_ = model->getName();

  // depth-first from the root so positions come in chain order
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit = [&](const urdf::LinkConstSharedPtr& ul,
                                                                          int parent_joint) {
    const int li = static_cast<int>(tree.links_.size());
    Link link;
    link.name = ul->name;
    link.parent_joint = parent_joint;
    for (const auto& c : ul->collision_array) {
      if (c && c->geometry) link.collisions.push_back(ToShape(*c->geometry, c->origin, source, ul->name));
    }
    for (const auto& v : ul->visual_array) {
      if (!v || !v->geometry) continue;
      Shape s = ToShape(*v->geometry, v->origin, source, ul->name);
      if (v->material) {
        const auto& c = v->material->color;
        s.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
      }
      link.visuals.push_back(s);
    }
    if (ul->inertial) {
      const urdf::Inertial& in = *ul->inertial;
      if (!(in.mass >= 0.0)) throw FileError(source, "link '" + ul->name + "': negative mass");
      link.mass_kg = in.mass;
      const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
      Eigen::Matrix3d I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      link.p_LCom = X_LI.translation();
      link.I_LCom = X_LI.linear() * I_I * X_LI.linear().transpose();
    }
    tree.links_.push_back(link);
    for (const auto& uj : ul->child_joints) {
      const int ji = static_cast<int>(tree.joints_.size());
      Joint j;
      j.name = uj->name;
      j.parent_link = li;
      j.X_PJ = ToIsometry(uj->parent_to_joint_origin_transform);
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: j.kind = Joint::Kind::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.kind = Joint::Kind::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.kind = Joint::Kind::kPrismatic; break;
        case urdf::Joint::FIXED: j.kind = Joint::Kind::kFixed; break;
        default: throw FileError(source, "joint '" + uj->name + "': only fixed, revolute, continuous and prismatic joints are supported");
      }
      if (j.kind != Joint::Kind::kFixed) {
        j.axis_J = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
        if (j.axis_J.norm() < 1e-9) throw FileError(source, "joint '" + uj->name + "': zero axis");
        j.axis_J.normalize();
        if (j.kind == Joint::Kind::kContinuous) {
          j.lower = -M_PI;
          j.upper = M_PI;
        } else {
          if (!uj->limits) throw FileError(source, "joint '" + uj->name + "': missing <limit>");
          j.lower = uj->limits->lower;
          j.upper = uj->limits->upper;
          if (j.lower > j.upper) throw FileError(source, "joint '" + uj->name + "': limit lower > upper");
        }
        j.max_velocity = uj->limits ? uj->limits->velocity : 0.0;
        j.max_effort = uj->limits ? uj->limits->effort : 0.0;
      }
      tree.joints_.push_back(j);
      tree.joint_order_.push_back(ji);
      urdf::LinkConstSharedPtr child = model->getLink(uj->child_link_name);
      if (!child) throw FileError(source, "joint '" + uj->name + "': unknown child link '" + uj->child_link_name + "'");
      tree.joints_[ji].child_link = static_cast<int>(tree.links_.size());
      visit(child, ji);
    }
  };
  if (!model->getRoot()) throw FileError(source, "urdf has no root link");
  visit(model->getRoot(), -1);
  for (int li = 0; li < static_cast<int>(tree.links_.size()); ++li) {
    const int pj = tree.links_[li].parent_joint;
    if (pj >= 0) tree.links_[tree.joints_[pj].parent_link].child_joints.push_back(pj);
  }

  // positions: movable non-mimic joints in depth-first order; then resolve mimics
  std::map<std::string, int> joint_index;
  for (int ji = 0; ji < static_cast<int>(tree.joints_.size()); ++ji) joint_index[tree.joints_[ji].name] = ji;
  for (int ji : tree.joint_order_) {
    Joint& j = tree.joints_[ji];
    const auto& uj = model->getJoint(j.name);
    if (j.kind == Joint::Kind::kFixed || (uj->mimic && !uj->mimic->joint_name.empty())) continue;
    j.position_index = static_cast<int>(tree.position_joints_.size());
    tree.position_joints_.push_back(ji);
  }
  for (Joint& j : tree.joints_) {
    const auto& uj = model->getJoint(j.name);
    if (j.kind == Joint::Kind::kFixed || !uj->mimic || uj->mimic->joint_name.empty()) continue;
    auto it = joint_index.find(uj->mimic->joint_name);
    if (it == joint_index.end() || tree.joints_[it->second].position_index < 0) {
      throw FileError(source, "joint '" + j.name + "': mimics unknown or fixed joint '" + uj->mimic->joint_name + "'");
    }
    j.mimic_index = tree.joints_[it->second].position_index;
    j.mimic_multiplier = uj->mimic->multiplier;
    j.mimic_offset = uj->mimic->offset;
  }
  return tree;
}

}  // namespace pushtamp::robot
