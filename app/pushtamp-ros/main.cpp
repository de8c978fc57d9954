// pushtamp-ros: the hybrid planner on a robot over ros 1 (docs/ros.md). topics and frames from
// assets/config/ros.json (--config); publish std_msgs/Empty on the request topic to start.
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "engine/common/error.h"
#include "engine/ros/ros_io.h"
#include "engine/ros/bridge.h"
#include "engine/ros/sim_robot.h"

int main(int argc, char** argv) {
  pushtamp::ros_bridge::RosIo::Init(argc, argv, "pushtamp");
  CLI::App app{"pushtamp-ros: depth in, cube poses out, the hybrid planner's pushes and pick-and-place as joint trajectories"};
  std::string config, like;
  bool once = false;
  app.add_option("--config", config, "ros json (default assets/config/ros.json)");
  app.add_option("--like-scene", like, "bin, walls, plate and robot start of this scene json (default: the demo scene's)");
  app.add_flag("--once", once, "serve one request at startup, then exit (0: the plan was executed)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const auto c = config.empty() ? pushtamp::ros_bridge::DefaultRosConfig() : pushtamp::ros_bridge::LoadRosConfig(config);
    const pushtamp::robot::RobotModel model = pushtamp::robot::RobotModel::LoadDefault();
    pushtamp::scene::Scene scene = pushtamp::ros_bridge::SimScene(like.empty() ? "demo" : like, model);
    pushtamp::ros_bridge::Bridge bridge(c, scene);
    // ctrl-c ends the node between steps
    signal(SIGINT, [](int) { pushtamp::ros_bridge::RosIo::Shutdown(); });
    signal(SIGTERM, [](int) { pushtamp::ros_bridge::RosIo::Shutdown(); });
    if (once) return bridge.RunRequest() ? 0 : 1;
    bridge.Spin();
  } catch (const pushtamp::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
