// pushtamp-ros-sim: a simulated panda and realsense-like depth camera behind the topics of
// assets/config/ros.json (docs/ros.md); --report writes where the cubes are as json.
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "engine/common/error.h"
#include "engine/ros/ros_io.h"
#include "engine/ros/sim_robot.h"

int main(int argc, char** argv) {
  pushtamp::ros_bridge::RosIo::Init(argc, argv, "pushtamp_sim");
  CLI::App app{"pushtamp-ros-sim: bullet robot and rendered noisy depth camera over ros"};
  std::string config, scene, report;
  app.add_option("--config", config, "ros json (default assets/config/ros.json)");
  app.add_option("--scene", scene, "scene json, or demo (default: the config's sim.scene)");
  app.add_option("--report", report, "write the cubes' state here (json, atomically) whenever it changes");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const auto c = config.empty() ? pushtamp::ros_bridge::DefaultRosConfig() : pushtamp::ros_bridge::LoadRosConfig(config);
    const pushtamp::robot::RobotModel model = pushtamp::robot::RobotModel::LoadDefault();
    const pushtamp::scene::Scene s = pushtamp::ros_bridge::SimScene(scene.empty() ? c.sim.scene : scene, model);
    pushtamp::ros_bridge::SimRobot sim(c, s, report);
    signal(SIGINT, [](int) { pushtamp::ros_bridge::RosIo::Shutdown(); });
    signal(SIGTERM, [](int) { pushtamp::ros_bridge::RosIo::Shutdown(); });
    sim.Spin();
  } catch (const pushtamp::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
