// built as c++17 (see ros_io.h): roscpp, the message types and tf2 behind plain types
#include "engine/ros/ros_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include "engine/common/error.h"

namespace pushtamp::ros_bridge {

cv::Mat DepthFromBytes(const std::string& encoding, std::uint32_t width, std::uint32_t height, std::uint32_t step,
                       bool big_endian, const std::vector<std::uint8_t>& data) {
  int type = -1;
  size_t bytes = 0;
  if (encoding == "16UC1" || encoding == "mono16") {
    type = CV_16U;
    bytes = 2;
  } else if (encoding == "32FC1") {
    type = CV_32F;
    bytes = 4;
  } else {
    throw pushtamp::Error("depth image: encoding '" + encoding + "' (expected 16UC1 millimetres or 32FC1 metres)");
  }
  if (width == 0 || height == 0) {
    throw pushtamp::Error("depth image: empty (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  }
  if (step < width * bytes || data.size() < static_cast<size_t>(step) * height) {
    throw pushtamp::Error("depth image: step " + std::to_string(step) + " and " + std::to_string(data.size()) +
                          " bytes do not hold " + std::to_string(width) + " x " + std::to_string(height) + " " + encoding);
  }
  cv::Mat out(static_cast<int>(height), static_cast<int>(width), type);
  for (int v = 0; v < out.rows; ++v) std::memcpy(out.ptr(v), &data[static_cast<size_t>(v) * step], width * bytes);
  if (big_endian) {
    for (int v = 0; v < out.rows; ++v) {
      std::uint8_t* p = out.ptr(v);
      for (size_t i = 0; i < width; ++i) std::reverse(p + i * bytes, p + (i + 1) * bytes);
    }
  }
  return out;
}

namespace {

geometry_msgs::Point Point(const Eigen::Vector3d& p) {
  geometry_msgs::Point g;
  g.x = p.x();
  g.y = p.y();
  g.z = p.z();
  return g;
}

}  // namespace

struct RosIo::Impl {
  RosConfig config;
  ros::NodeHandle nh;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> tf_static;
  std::vector<ros::Subscriber> subs;
  ros::Publisher trajectory, gripper_move, gripper_grasp, status, markers, depth, info, joints, report, points, scene;
};

namespace {

visualization_msgs::MarkerArray MarkerArrayOf(const std::vector<MarkerMsg>& markers, const std::string& frame) {
  visualization_msgs::MarkerArray array;
  for (const MarkerMsg& mk : markers) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = ros::Time::now();
    m.ns = mk.ns;
    m.id = mk.id;
    m.action = mk.kind == MarkerMsg::Kind::kDeleteAll ? static_cast<int>(visualization_msgs::Marker::DELETEALL)
                                                      : static_cast<int>(visualization_msgs::Marker::ADD);
    m.type = mk.kind == MarkerMsg::Kind::kArrow       ? static_cast<int>(visualization_msgs::Marker::ARROW)
             : mk.kind == MarkerMsg::Kind::kLineStrip ? static_cast<int>(visualization_msgs::Marker::LINE_STRIP)
                                                      : static_cast<int>(visualization_msgs::Marker::CUBE);
    m.pose.position = Point(mk.p_W);
    const Eigen::Quaterniond q = mk.q_W.normalized();
    m.pose.orientation.w = q.w();
    m.pose.orientation.x = q.x();
    m.pose.orientation.y = q.y();
    m.pose.orientation.z = q.z();
    m.scale.x = mk.scale.x();
    m.scale.y = mk.scale.y();
    m.scale.z = mk.scale.z();
    m.color.r = mk.r;
    m.color.g = mk.g;
    m.color.b = mk.b;
    m.color.a = mk.a;
    for (const Eigen::Vector3d& p : mk.points_W) m.points.push_back(Point(p));
    array.markers.push_back(std::move(m));
  }
  return array;
}

// a gripper goal's json from the topic it came on; a bad one is logged and dropped
void OnGripperGoal(GripperGoal::Kind kind, const std::string& text, const std::function<void(const GripperGoal&)>& on) {
  if (!on) return;
  GripperGoal goal;
  try {
    goal = GripperGoalFromJson(kind, text);
  } catch (const pushtamp::Error& e) {
    ROS_WARN_STREAM("pushtamp: gripper goal ignored: " << e.what());
    return;
  }
  on(goal);
}

}  // namespace

void RosIo::Init(int& argc, char** argv, const std::string& node_name) {
  // rosconsole writes to stdout: line by line, so a log file shows each line as it happens
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ros::init(argc, argv, node_name, ros::init_options::NoSigintHandler);
}

bool RosIo::ok() { return ros::ok(); }
void RosIo::Shutdown() { ros::requestShutdown(); }
double RosIo::Now() { return ros::Time::now().toSec(); }
double RosIo::WallNow() { return ros::WallTime::now().toSec(); }
void RosIo::SpinOnce() { ros::spinOnce(); }
void RosIo::LogInfo(const std::string& text) { ROS_INFO_STREAM(text); }
void RosIo::LogWarn(const std::string& text) { ROS_WARN_STREAM(text); }
void RosIo::LogError(const std::string& text) { ROS_ERROR_STREAM(text); }

RosIo::RosIo(const RosConfig& config, RosRole role) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.config = config;
  const RosTopics& t = config.topics;
  if (role == RosRole::kBridge) {
    m.tf_buffer = std::make_unique<tf2_ros::Buffer>();
    m.tf_listener = std::make_unique<tf2_ros::TransformListener>(*m.tf_buffer);
    m.subs.push_back(m.nh.subscribe<sensor_msgs::Image>(t.depth, 2, [this](const sensor_msgs::ImageConstPtr& msg) {
      if (!on_depth) return;
      DepthMsg d;
      d.stamp_s = msg->header.stamp.toSec();
      d.frame_id = msg->header.frame_id;
      try {
        d.depth = DepthFromBytes(msg->encoding, msg->width, msg->height, msg->step, msg->is_bigendian != 0, msg->data);
      } catch (const pushtamp::Error& e) {
        ROS_WARN_STREAM("pushtamp: depth image ignored: " << e.what());
        return;
      }
      on_depth(d);
    }));
    m.subs.push_back(m.nh.subscribe<sensor_msgs::CameraInfo>(t.camera_info, 2, [this](const sensor_msgs::CameraInfoConstPtr& msg) {
      if (!on_info) return;
      InfoMsg i;
      i.width = static_cast<int>(msg->width);
      i.height = static_cast<int>(msg->height);
      i.fx = msg->K[0];
      i.fy = msg->K[4];
      i.cx = msg->K[2];
      i.cy = msg->K[5];
      i.stamp_s = msg->header.stamp.toSec();
      i.frame_id = msg->header.frame_id;
      on_info(i);
    }));
    m.subs.push_back(m.nh.subscribe<sensor_msgs::JointState>(t.joint_states, 10, [this](const sensor_msgs::JointStateConstPtr& msg) {
      if (!on_joints) return;
      JointsMsg j;
      j.names = msg->name;
      j.positions = msg->position;
      j.stamp_s = msg->header.stamp.toSec();
      on_joints(j);
    }));
    m.subs.push_back(m.nh.subscribe<std_msgs::Empty>(t.request, 1, [this](const std_msgs::EmptyConstPtr&) {
      if (on_request) on_request();
    }));
    m.trajectory = m.nh.advertise<trajectory_msgs::JointTrajectory>(t.trajectory, 1);
    m.gripper_move = m.nh.advertise<std_msgs::String>(t.gripper_move, 1);
    m.gripper_grasp = m.nh.advertise<std_msgs::String>(t.gripper_grasp, 1);
    m.status = m.nh.advertise<std_msgs::String>(t.status, 10, true);
    m.markers = m.nh.advertise<visualization_msgs::MarkerArray>(t.markers, 1, true);
  } else {
    m.tf_static = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    m.subs.push_back(m.nh.subscribe<trajectory_msgs::JointTrajectory>(
        t.trajectory, 2, [this](const trajectory_msgs::JointTrajectoryConstPtr& msg) {
          if (!on_trajectory) return;
          TrajectoryMsg tr;
          tr.names = msg->joint_names;
          for (const auto& p : msg->points) {
            tr.positions.push_back(p.positions);
            tr.t_s.push_back(p.time_from_start.toSec());
          }
          on_trajectory(tr);
        }));
    m.subs.push_back(m.nh.subscribe<std_msgs::String>(t.gripper_move, 2, [this](const std_msgs::StringConstPtr& msg) {
      OnGripperGoal(GripperGoal::Kind::kMove, msg->data, on_gripper);
    }));
    m.subs.push_back(m.nh.subscribe<std_msgs::String>(t.gripper_grasp, 2, [this](const std_msgs::StringConstPtr& msg) {
      OnGripperGoal(GripperGoal::Kind::kGrasp, msg->data, on_gripper);
    }));
    m.subs.push_back(m.nh.subscribe<std_msgs::String>(t.sim_fault, 10, [this](const std_msgs::StringConstPtr& msg) {
      if (on_fault) on_fault(msg->data);
    }));
    m.depth = m.nh.advertise<sensor_msgs::Image>(t.depth, 1);
    m.info = m.nh.advertise<sensor_msgs::CameraInfo>(t.camera_info, 1);
    m.joints = m.nh.advertise<sensor_msgs::JointState>(t.joint_states, 10);
    m.report = m.nh.advertise<std_msgs::String>(t.sim_report, 1, true);
    m.points = m.nh.advertise<sensor_msgs::PointCloud2>(t.points, 1);
    m.scene = m.nh.advertise<visualization_msgs::MarkerArray>(t.sim_scene, 1);
  }
}

RosIo::~RosIo() = default;

void RosIo::PublishTrajectory(const TrajectoryMsg& tr) {
  trajectory_msgs::JointTrajectory msg;
  msg.header.stamp = ros::Time(0);  // start now
  msg.joint_names = tr.names;
  for (size_t k = 0; k < tr.positions.size(); ++k) {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions = tr.positions[k];
    p.time_from_start = ros::Duration(tr.t_s[k]);
    msg.points.push_back(std::move(p));
  }
  impl_->trajectory.publish(msg);
}

void RosIo::PublishGripper(const GripperGoal& goal) {
  std_msgs::String msg;
  msg.data = GripperGoalJson(goal);
  (goal.kind == GripperGoal::Kind::kGrasp ? impl_->gripper_grasp : impl_->gripper_move).publish(msg);
}

void RosIo::PublishStatus(const std::string& text) {
  std_msgs::String msg;
  msg.data = text;
  impl_->status.publish(msg);
}

void RosIo::PublishMarkers(const std::vector<MarkerMsg>& markers) {
  impl_->markers.publish(MarkerArrayOf(markers, impl_->config.frames.world));
}

bool RosIo::LookupTransform(const std::string& parent, const std::string& child, Eigen::Isometry3d* X, std::string* error) {
  try {
    const geometry_msgs::TransformStamped t = impl_->tf_buffer->lookupTransform(parent, child, ros::Time(0));
    X->setIdentity();
    X->linear() = Eigen::Quaterniond(t.transform.rotation.w, t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z)
                      .normalized()
                      .toRotationMatrix();
    X->translation() = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
    return true;
  } catch (const tf2::TransformException& e) {
    *error = e.what();
    return false;
  }
}

void RosIo::PublishDepth(const DepthMsg& d) {
  sensor_msgs::Image msg;
  msg.header.stamp = ros::Time(d.stamp_s);
  msg.header.frame_id = d.frame_id;
  msg.height = static_cast<std::uint32_t>(d.depth.rows);
  msg.width = static_cast<std::uint32_t>(d.depth.cols);
  if (d.depth.type() == CV_16U) {
    msg.encoding = "16UC1";
  } else if (d.depth.type() == CV_32F) {
    msg.encoding = "32FC1";
  } else {
    throw pushtamp::Error("depth image: expected CV_16U or CV_32F");
  }
  msg.is_bigendian = 0;
  msg.step = static_cast<std::uint32_t>(d.depth.cols * d.depth.elemSize());
  msg.data.resize(static_cast<size_t>(msg.step) * d.depth.rows);
  for (int v = 0; v < d.depth.rows; ++v) std::memcpy(&msg.data[static_cast<size_t>(v) * msg.step], d.depth.ptr(v), msg.step);
  impl_->depth.publish(msg);
}

void RosIo::PublishInfo(const InfoMsg& i) {
  sensor_msgs::CameraInfo msg;
  msg.header.stamp = ros::Time(i.stamp_s);
  msg.header.frame_id = i.frame_id;
  msg.width = static_cast<std::uint32_t>(i.width);
  msg.height = static_cast<std::uint32_t>(i.height);
  msg.distortion_model = "plumb_bob";
  msg.D = {0.0, 0.0, 0.0, 0.0, 0.0};
  msg.K = {i.fx, 0.0, i.cx, 0.0, i.fy, i.cy, 0.0, 0.0, 1.0};
  msg.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  msg.P = {i.fx, 0.0, i.cx, 0.0, 0.0, i.fy, i.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  impl_->info.publish(msg);
}

void RosIo::PublishJoints(const JointsMsg& j) {
  sensor_msgs::JointState msg;
  msg.header.stamp = ros::Time(j.stamp_s);
  msg.name = j.names;
  msg.position = j.positions;
  impl_->joints.publish(msg);
}

void RosIo::PublishReport(const std::string& json) {
  std_msgs::String msg;
  msg.data = json;
  impl_->report.publish(msg);
}

bool RosIo::PointsWanted() const { return impl_->points.getNumSubscribers() > 0; }
bool RosIo::SceneWanted() const { return impl_->scene.getNumSubscribers() > 0; }

void RosIo::PublishSceneMarkers(const std::vector<MarkerMsg>& markers) {
  impl_->scene.publish(MarkerArrayOf(markers, impl_->config.frames.world));
}

void RosIo::PublishPoints(const PointsMsg& p) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = ros::Time(p.stamp_s);
  msg.header.frame_id = p.frame_id;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(p.xyz.size() / 3);
  const char* names[] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.is_bigendian = false;
  msg.point_step = 12;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(static_cast<size_t>(msg.row_step));
  if (!p.xyz.empty()) std::memcpy(msg.data.data(), p.xyz.data(), msg.data.size());
  impl_->points.publish(msg);
}

void RosIo::SetParam(const std::string& name, const std::string& value) { ros::param::set(name, value); }

void RosIo::BroadcastStaticTransform(const std::string& parent, const std::string& child, const Eigen::Isometry3d& X) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = parent;
  t.child_frame_id = child;
  const Eigen::Quaterniond q(X.rotation());
  t.transform.translation.x = X.translation().x();
  t.transform.translation.y = X.translation().y();
  t.transform.translation.z = X.translation().z();
  t.transform.rotation.w = q.w();
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  impl_->tf_static->sendTransform(t);
}

}  // namespace pushtamp::ros_bridge
