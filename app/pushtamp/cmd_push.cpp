// pushtamp push: one push action on a scene, executed in physics, with its validity flags
#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/motion/motion_config.h"
#include "engine/perception/images.h"
#include "engine/push/push_executor.h"
#include "engine/render/egl_context.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::app {

namespace {

namespace fs = std::filesystem;

struct PushArgs {
  std::string scene;
  int sx = 0, sy = 0, ex = 0, ey = 0;
  std::string out;
  std::string images;
  std::string push_config, motion_config;
  bool json = false;
};

// before | after object images side by side, enlarged, with the push arrow drawn on both
cv::Mat PushPicture(const push::PushResult& r, const perception::GridSpec& grid) {
  constexpr int kScale = 4;
  auto panel = [&](const cv::Mat& binary) {
    cv::Mat big;
    cv::resize(binary * 255, big, {}, kScale, kScale, cv::INTER_NEAREST);
    cv::Mat rgb;
    cv::cvtColor(big, rgb, cv::COLOR_GRAY2RGB);
    int r0, c0, r1, c1;
    const bool a = grid.CellOf(r.p_start_W.head<2>(), &r0, &c0);
    const bool b = grid.CellOf(r.p_end_W.head<2>(), &r1, &c1);
    if (a && b) {
      const cv::Scalar colour = r.valid() ? cv::Scalar(40, 200, 60) : cv::Scalar(230, 50, 40);
      cv::arrowedLine(rgb, {c0 * kScale + kScale / 2, r0 * kScale + kScale / 2},
                      {c1 * kScale + kScale / 2, r1 * kScale + kScale / 2}, colour, 2, cv::LINE_AA, 0, 0.15);
    }
    return rgb;
  };
  cv::Mat both;
  cv::hconcat(panel(r.objects_before), panel(r.objects_after), both);
  return both;
}

void Run(const PushArgs& a) {
  const scene::Scene scene = scene::LoadScene(a.scene);
  const push::PushConfig config =
      a.push_config.empty() ? push::DefaultPushConfig() : push::LoadPushConfig(a.push_config);
  const push::PushAction action{a.sx, a.sy, a.ex, a.ey};
  push::CheckAction(config.grid, action);
  const motion::MotionConfig motion =
      a.motion_config.empty() ? motion::DefaultMotionConfig() : motion::LoadMotionConfig(a.motion_config);
  const robot::RobotModel model = robot::RobotModel::LoadDefault();

  const auto context = render::EglContext::Create();
  perception::Observer observer(perception::DefaultObservationConfig());
  push::PushExecutor executor(model, observer, config, motion);
  const Eigen::VectorXd q = model.FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7),
                                                scene.robot.finger_m);
  const push::PushResult r = executor.Execute(scene, action, q);

  if (!a.out.empty()) scene::SaveScene(r.scene_after, a.out);
  if (!a.images.empty()) {
    fs::create_directories(a.images);
    const fs::path dir(a.images);
    perception::SaveBinaryPng(dir / "objects_before.png", r.objects_before);
    perception::SaveBinaryPng(dir / "objects_after.png", r.objects_after);
    perception::SaveBinaryPng(dir / "bin_before.png", r.bin_before);
    perception::SaveBinaryPng(dir / "bin_after.png", r.bin_after);
    const perception::Observation obs = observer.Observe(scene);
    perception::SaveRgbPng(dir / "push.png", PushPicture(r, obs.object_grid));
  }
  const nlohmann::json result = {
      {"action", {a.sx, a.sy, a.ex, a.ey}},
      {"start_m", {r.p_start_W.x(), r.p_start_W.y(), r.p_start_W.z()}},
      {"end_m", {r.p_end_W.x(), r.p_end_W.y(), r.p_end_W.z()}},
      {"valid", r.valid()},
      {"valid_i", r.valid_i},
      {"valid_e", r.valid_e},
      {"valid_c", r.valid_c},
      {"reason_i", r.reason_i},
      {"reason_e", r.reason_e},
      {"reason_c", r.reason_c},
      {"objects_l2", r.objects_l2},
      {"bin_l2", r.bin_l2},
      {"epsilon", r.epsilon},
      {"scene_reset", r.scene_reset},
      {"simulated_s", r.simulated_s},
      {"trajectory_points", r.trajectory.q.size()},
      {"timing_s", {{"plan", r.plan_s}, {"simulate", r.simulate_s}, {"observe", r.observe_s}}},
      {"written_to", a.out},
  };
  PrintResult(a.json, result, [&] {
    std::printf("push (%d, %d) -> (%d, %d): from (%.3f, %.3f) to (%.3f, %.3f)\n", a.sx, a.sy, a.ex, a.ey,
                r.p_start_W.x(), r.p_start_W.y(), r.p_end_W.x(), r.p_end_W.y());
    std::printf("  Valid_i (motion plan)       %-5s %s\n", r.valid_i ? "yes" : "NO", r.reason_i.c_str());
    std::printf("  Valid_e (objects changed)   %-5s L2 %.2f vs epsilon %.2f %s\n", r.valid_e ? "yes" : "NO",
                r.objects_l2, r.epsilon, r.reason_e.c_str());
    std::printf("  Valid_c (bin unchanged)     %-5s L2 %.2f %s\n", r.valid_c ? "yes" : "NO", r.bin_l2,
                r.reason_c.c_str());
    std::printf("  valid: %s%s\n", r.valid() ? "yes (r_v = 0)" : "no (r_v = -2)",
                r.scene_reset ? "; the scene was reset to its state before the push" : "");
    std::printf("  time: plan %.1f ms, physics %.1f ms (%.2f s simulated), observe %.1f ms\n", r.plan_s * 1e3,
                r.simulate_s * 1e3, r.simulated_s, r.observe_s * 1e3);
    if (!a.out.empty()) std::printf("  scene after the push written to %s\n", a.out.c_str());
    if (!a.images.empty()) std::printf("  images written to %s\n", a.images.c_str());
  });
}

}  // namespace

void RegisterPushCommand(CLI::App& app) {
  auto args = std::make_shared<PushArgs>();
  CLI::App* cmd = app.add_subcommand("push", "execute one push (start cell SX SY, end cell EX EY) and print its validity");
  cmd->add_option("scene", args->scene, "scene json")->required();
  cmd->add_option("sx", args->sx, "start cell x index")->required();
  cmd->add_option("sy", args->sy, "start cell y index")->required();
  cmd->add_option("ex", args->ex, "end cell x index")->required();
  cmd->add_option("ey", args->ey, "end cell y index")->required();
  cmd->add_option("--out", args->out, "write the scene after the push here");
  cmd->add_option("--images", args->images, "write before/after object and bin images and push.png here");
  cmd->add_option("--push-config", args->push_config, "push settings (default assets/config/push.json)");
  cmd->add_option("--motion-config", args->motion_config, "motion settings (default assets/config/motion.json)");
  cmd->add_flag("--json", args->json, "print the result as one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
