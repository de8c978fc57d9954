#pragma once

// pushtamp-ros: the hybrid planner on a robot over ros. on a request it waits for fresh depth,
// camera_info and joint states, estimates the cubes, steps the hybrid planner on that scene,
// sends each valid push to the robot, brings it home, observes again (closed loop) and at the
// end sends the pick-and-place plan; rviz markers of the cubes, the push and the plan.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "engine/hybrid/hybrid_planner.h"
#include "engine/hybrid/hybrid_world.h"
#include "engine/perception/cube_estimator.h"
#include "engine/pusher/pusher.h"
#include "engine/ros/ros_config.h"
#include "engine/ros/ros_convert.h"
#include "engine/ros/ros_io.h"
#include "engine/tamp/execution.h"

namespace pushtamp::ros_bridge {

class Bridge {
 public:
  Bridge(const RosConfig& config, const scene::Scene& like_scene);
  ~Bridge();
  // until ros shuts down: requests are served one at a time
  void Spin();
  // one request (what a message on the request topic starts); true when the plan was executed
  bool RunRequest();

 private:
  struct Seen {
    scene::Scene scene;
    perception::SceneEstimate estimate;
    double depth_stamp_s = 0.0;
  };
  // fresh depth (stamped after not_before and not older than the limit), camera_info and a
  // camera pose; logs why not and retries; nullopt when every retry failed
  std::optional<Seen> Observe(double not_before_s);
  // joint states no older than the limit; logs a gap and waits (up to one wait)
  bool FreshJoints(const std::string& what);
  double JointsAge() const;
  std::optional<Eigen::VectorXd> ArmNow() const;
  // send one trajectory once the arm is at its start, and wait until the arm is at its end
  bool Move(const TrajectoryMsg& trajectory, const std::string& what);
  // franka_gripper's move (to a width) and grasp (the cube, with the config's tolerances and force)
  bool Gripper(const GripperGoal& goal, const std::string& what);
  GripperGoal MoveGoal(double width_m) const;
  GripperGoal GraspGoal() const;
  // rviz: these markers join (or, a delete-all, clear a namespace of) the latched picture
  void Markers(const std::vector<MarkerMsg>& markers);
  bool ExecutePush(const push::PushResult& push);
  bool ExecutePlan(const tamp::SolveResult& plan);
  void Status(const std::string& text);
  void Fail(const std::string& text);
  // spin the callbacks for up to s seconds, or until done() is true
  bool WaitUntil(double s, const std::function<bool()>& done);

  RosConfig config_;
  scene::Scene like_scene_;
  scene::Box block_;
  hybrid::HybridWorld world_;
  std::unique_ptr<pusher::Pusher> pusher_;
  perception::ObservationConfig observation_config_;
  perception::DepthObservationOptions depth_options_;
  perception::CubeEstimatorConfig estimator_;
  std::unique_ptr<RosIo> io_;
  MarkerBoard board_;
  // the latest of each message and when it came (ros time)
  std::optional<DepthMsg> depth_;
  std::optional<InfoMsg> info_;
  double info_received_s_ = 0.0;
  std::optional<JointsMsg> joints_;
  double joints_received_s_ = 0.0;
  double motion_end_s_ = 0.0;
  bool requested_ = false;
  int trajectories_sent_ = 0;
  double request_depth_stamp_s_ = 0.0;  // the depth the request started from
  bool latency_pending_ = false;
};

}  // namespace pushtamp::ros_bridge
