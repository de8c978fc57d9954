#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace pushtamp::robot {

// a primitive or mesh attached to a link, in the link frame
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;            // cylinder, sphere
  double length_m = 0.0;            // cylinder, along the shape frame's z
  std::string mesh_path;            // absolute path for kMesh
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  Eigen::Vector4d rgba{0.8, 0.8, 0.8, 1.0};
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
};

struct Link {
  std::string name;
  int parent_joint = -1;           // -1 for the root
  std::vector<int> child_joints;
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
  // the urdf's <inertial>: 0 kg where it has none (a frame, or a robot only planned with)
  double mass_kg = 0.0;
  Eigen::Vector3d p_LCom = Eigen::Vector3d::Zero();        // centre of mass in the link frame
  Eigen::Matrix3d I_LCom = Eigen::Matrix3d::Zero();        // inertia about the com, link axes, kg m^2
};

struct Joint {
  enum class Kind { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;
  Kind kind = Kind::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in parent link frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit axis in the joint frame
  double lower = 0.0, upper = 0.0;                         // rad or m
  double max_velocity = 0.0;                               // rad/s or m/s
  double max_effort = 0.0;                                 // the urdf's effort limit: N m or N
  int position_index = -1;   // index into the position vector q; -1 if fixed
  // mimic joints copy another position: value = multiplier * q[mimic_index] + offset
  int mimic_index = -1;
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
};

// a kinematic tree from a urdf (any tree; serial chains are found between two links).
// positions q: one entry per movable, non-mimic joint, in depth-first order from the root.
class KinematicTree {
 public:
  // throws pushtamp::Error naming the file on a missing file or malformed urdf
  static KinematicTree FromUrdfFile(const std::filesystem::path& path);
  static KinematicTree FromUrdfString(const std::string& xml, const std::string& source_name);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int num_positions() const { return static_cast<int>(position_joints_.size()); }
  // the joint that owns position i
  const Joint& position_joint(int i) const { return joints_[position_joints_[i]]; }

  int LinkIndex(const std::string& name) const;   // throws if absent
  int JointIndex(const std::string& name) const;  // throws if absent
  int PositionIndex(const std::string& joint_name) const;  // throws if absent or fixed

  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;
  Eigen::VectorXd MaxVelocities() const;
  // the midpoint of each position's range
  Eigen::VectorXd MidConfiguration() const;

  // X_WL for every link (the root link at the identity)
  std::vector<Eigen::Isometry3d> LinkPoses(const Eigen::VectorXd& q) const;
  Eigen::Isometry3d LinkPose(const Eigen::VectorXd& q, int link) const;

  // position indices of the movable joints on the path from root_link to tip_link
  std::vector<int> ChainPositions(int root_link, int tip_link) const;

  // geometric jacobian of a point p_L fixed in link `link`, world frame, 6 x num_positions:
  // rows 0-2 linear velocity of the point, rows 3-5 angular velocity of the link
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& q, int link,
                           const Eigen::Vector3d& p_L = Eigen::Vector3d::Zero()) const;
  // the same from link poses already computed by LinkPoses(q)
  Eigen::MatrixXd JacobianFromPoses(const std::vector<Eigen::Isometry3d>& X_WL, int link,
                                    const Eigen::Vector3d& p_L = Eigen::Vector3d::Zero()) const;

  // true if every link pair (a, b) is joined by a single joint (for self-collision filtering)
  bool Adjacent(int link_a, int link_b) const;

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> position_joints_;
  std::vector<int> joint_order_;  // joints in topological order
};

}  // namespace pushtamp::robot
