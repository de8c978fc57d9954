// pushtamp render: the bin camera's rgb, depth and binary observations, plus an overview
#include <cstdio>
#include <filesystem>
#include <memory>

#include <opencv2/core.hpp>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/perception/images.h"
#include "engine/perception/observer.h"
#include "engine/render/egl_context.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::app {

namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string scene;
  std::string out;
  std::string config;
  std::string egl = "auto";
  int size = 0;  // binary image rows = cols; 0 = from the config
  bool no_robot = false;
  bool json = false;
};

void Run(const RenderArgs& a) {
  const scene::Scene scene = scene::LoadScene(a.scene);
  perception::ObservationConfig config =
      a.config.empty() ? perception::DefaultObservationConfig() : perception::LoadObservationConfig(a.config);
  if (a.size > 0) config.rows = config.cols = a.size;
  std::unique_ptr<robot::RobotModel> robot;
  if (!a.no_robot) robot = std::make_unique<robot::RobotModel>(robot::RobotModel::LoadDefault());

  // throws NoGlContextError (a pushtamp::Error: message, exit 1) when there is no gl at all
  render::EglOptions egl;
  egl.platform = render::ParseEglPlatform(a.egl);
  const auto context = render::EglContext::Create(egl);

  perception::Observer observer(config);
  const perception::Observation obs = observer.Observe(scene);
  // rgb.png and depth.png: the paper's depth camera (the binary images may come from grid cameras)
  const render::Frame camera_frame = observer.CameraFrame(scene);
  Eigen::VectorXd q;
  if (robot) {
    const Eigen::VectorXd q_arm = Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7);
    q = robot->FullPositions(q_arm, scene.robot.finger_m);
  }
  const render::Frame view = observer.View(scene, robot ? &robot->tree : nullptr, q);

  fs::create_directories(a.out);
  const fs::path out(a.out);
  perception::SaveRgbPng(out / "rgb.png", perception::RgbImage(camera_frame));
  perception::SaveDepthPng16(out / "depth.png", perception::DepthImage(camera_frame));
  perception::SaveBinaryPng(out / "objects.png", obs.objects);
  perception::SaveBinaryPng(out / "bin.png", obs.bin);
  perception::SaveRgbPng(out / "view.png", perception::RgbImage(view));

  nlohmann::json result;
  result["scene"] = a.scene;
  result["out"] = a.out;
  result["files"] = {"rgb.png", "depth.png", "objects.png", "bin.png", "view.png"};
  result["gl"] = context->description();
  result["camera"] = render::CameraToJson(config.camera);
  result["image_size"] = {config.rows, config.cols};
  result["object_pixels"] = cv::countNonZero(obs.objects);
  result["bin_pixels"] = cv::countNonZero(obs.bin);
  result["object_grid"] = {{"min_xy_m", {obs.object_grid.min_xy_m.x(), obs.object_grid.min_xy_m.y()}},
                           {"max_xy_m", {obs.object_grid.max_xy_m.x(), obs.object_grid.max_xy_m.y()}}};
  result["bin_grid"] = {{"min_xy_m", {obs.bin_grid.min_xy_m.x(), obs.bin_grid.min_xy_m.y()}},
                        {"max_xy_m", {obs.bin_grid.max_xy_m.x(), obs.bin_grid.max_xy_m.y()}}};
  result["body_ids"] = obs.bodies.body_names;
  PrintResult(a.json, result, [&] {
    std::printf("rendered %s with %s\n", a.scene.c_str(), context->description().c_str());
    std::printf("wrote rgb.png depth.png (16-bit mm) objects.png bin.png view.png to %s\n", a.out.c_str());
    std::printf("objects: %d of %d x %d cells set; bin walls: %d cells\n", cv::countNonZero(obs.objects), config.rows,
                config.cols, cv::countNonZero(obs.bin));
  });
}

}  // namespace

void RegisterRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "render a scene headless: rgb.png, depth.png (16-bit mm), objects.png, bin.png, view.png");
  cmd->add_option("scene", args->scene, "scene json")->required();
  cmd->add_option("--out", args->out, "output folder (made if missing)")->required();
  cmd->add_option("--config", args->config, "camera and observation json (default assets/config/camera.json)");
  cmd->add_option("--size", args->size, "binary image rows = cols (default from the config: 100)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--egl", args->egl, "egl platform: auto, device (gpu) or surfaceless (mesa)")
      ->check(CLI::IsMember({"auto", "device", "surfaceless"}));
  cmd->add_flag("--no-robot", args->no_robot, "leave the robot out of view.png");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
