#pragma once

// the only place that touches roscpp. debian's ros 1 message headers do not compile as c++20
// (they rebind std::allocator<void>), so ros_io.cpp is built as c++17 in its own library and
// this header holds plain types only: the bridge and the sim (c++20, engine types) talk to ros
// through it. times are ros time in seconds.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "engine/ros/gripper_goal.h"
#include "engine/ros/ros_config.h"

namespace pushtamp::ros_bridge {

struct DepthMsg {
  cv::Mat depth;  // CV_16U millimetres or CV_32F metres
  double stamp_s = 0.0;
  std::string frame_id;
};

struct InfoMsg {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // K
  double stamp_s = 0.0;
  std::string frame_id;
};

struct JointsMsg {
  std::vector<std::string> names;
  std::vector<double> positions;
  double stamp_s = 0.0;
};

struct TrajectoryMsg {
  std::vector<std::string> names;
  std::vector<std::vector<double>> positions;  // one per point, in names' order
  std::vector<double> t_s;                     // time from start of each point
};

struct MarkerMsg {
  enum class Kind { kCube, kArrow, kLineStrip, kDeleteAll };
  Kind kind = Kind::kCube;
  std::string ns;
  int id = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_W = Eigen::Quaterniond::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.01);
  std::vector<Eigen::Vector3d> points_W;  // arrow: from, to; line strip: the points
  float r = 1, g = 1, b = 1, a = 1;
};

// a point cloud: x y z (metres, float) of each point in frame_id (sensor_msgs/PointCloud2)
struct PointsMsg {
  std::vector<float> xyz;
  double stamp_s = 0.0;
  std::string frame_id;
};

// a sensor_msgs/Image's fields -> cv::Mat (a copy): 16UC1 (or mono16) -> CV_16U, 32FC1 -> CV_32F;
// throws pushtamp::Error naming the encoding, size or step that is wrong
cv::Mat DepthFromBytes(const std::string& encoding, std::uint32_t width, std::uint32_t height, std::uint32_t step,
                       bool big_endian, const std::vector<std::uint8_t>& data);

// which side of the topics a node is on
enum class RosRole { kBridge, kSim };

class RosIo {
 public:
  // ros::init (once per process; no sigint handler: the caller's ends the loop)
  static void Init(int& argc, char** argv, const std::string& node_name);
  RosIo(const RosConfig& config, RosRole role);
  ~RosIo();
  RosIo(const RosIo&) = delete;
  RosIo& operator=(const RosIo&) = delete;

  static bool ok();
  static void Shutdown();
  void SpinOnce();
  static double Now();       // ros time
  static double WallNow();   // wall clock

  // callbacks (set before spinning)
  std::function<void(const DepthMsg&)> on_depth;
  std::function<void(const InfoMsg&)> on_info;
  std::function<void(const JointsMsg&)> on_joints;
  std::function<void()> on_request;
  std::function<void(const TrajectoryMsg&)> on_trajectory;
  std::function<void(const GripperGoal&)> on_gripper;
  std::function<void(const std::string&)> on_fault;

  // bridge side
  void PublishTrajectory(const TrajectoryMsg& trajectory);
  void PublishGripper(const GripperGoal& goal);  // on the move or the grasp topic
  void PublishStatus(const std::string& text);
  void PublishMarkers(const std::vector<MarkerMsg>& markers);
  // X_parent_child from tf; false with the reason when there is none
  bool LookupTransform(const std::string& parent, const std::string& child, Eigen::Isometry3d* X, std::string* error);
  // sim side
  void PublishDepth(const DepthMsg& depth);
  void PublishInfo(const InfoMsg& info);
  void PublishJoints(const JointsMsg& joints);
  void PublishReport(const std::string& json);
  // rviz: the depth camera's points and the true scene, each only worth making while someone listens
  bool PointsWanted() const;
  void PublishPoints(const PointsMsg& points);
  bool SceneWanted() const;
  void PublishSceneMarkers(const std::vector<MarkerMsg>& markers);
  static void SetParam(const std::string& name, const std::string& value);
  void BroadcastStaticTransform(const std::string& parent, const std::string& child, const Eigen::Isometry3d& X);

  // rosconsole: info, warn, error
  static void LogInfo(const std::string& text);
  static void LogWarn(const std::string& text);
  static void LogError(const std::string& text);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushtamp::ros_bridge
