#include "engine/hybrid/report.h"

#include <cstdio>

#include "engine/hybrid/contact_sheet.h"
#include "engine/perception/images.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::hybrid {

nlohmann::json HybridJson(const HybridPlanner& p, const std::string& pusher_name) {
  nlohmann::json pushes = nlohmann::json::array();
  for (const pusher::EpisodePush& e : p.pushes()) {
    pushes.push_back({{"action", {e.action.sx, e.action.sy, e.action.ex, e.action.ey}},
                      {"valid", e.valid},
                      {"valid_i", e.valid_i},
                      {"valid_e", e.valid_e},
                      {"valid_c", e.valid_c},
                      {"reason", e.reason},
                      {"scene_reset", e.scene_reset},
                      {"solver_called", e.solver_called},
                      {"push_s", e.push_s}});
  }
  return {{"success", p.status() == StepStatus::SOLVED},
          {"status", ToString(p.status())},
          {"outcome", p.outcome()},
          {"pusher", pusher_name},
          {"pushes", static_cast<int>(p.pushes().size())},
          {"invalid_pushes", p.invalid_pushes()},
          {"blocks_on_plate", p.blocks_on_plate()},
          {"blocks", static_cast<int>(p.true_scene().blocks.size())},
          {"observe", p.estimator() ? p.estimator()->name() : "truth"},
          {"estimates", p.estimates()},
          {"max_pose_error_m", p.pose_errors().max_position_error_m},
          {"max_rotation_error_rad", p.pose_errors().max_rotation_error_rad},
          {"solves", p.solves()},
          {"seconds", p.elapsed_s()},
          {"plan", p.last_solve().solved() ? nlohmann::json(p.last_solve().pddl_plan) : nlohmann::json::array()},
          {"collisions", p.execution() ? p.execution()->collisions : 0},
          {"execution_status", p.execution() ? p.execution()->status() : std::string("not_run")},
          {"execution_problems", p.execution() ? nlohmann::json(p.execution()->problems) : nlohmann::json::array()},
          {"push_list", pushes}};
}

nlohmann::json WriteHybridFiles(const std::filesystem::path& dir, const HybridPlanner& p, pusher::PushOracle& oracle,
                                const cv::Mat& start_objects, const std::string& title) {
  std::filesystem::create_directories(dir);
  nlohmann::json files = nlohmann::json::object();
  char name[64];
  for (size_t i = 0; i < p.pushes().size(); ++i) {
    std::snprintf(name, sizeof name, "push_%02zu_before.png", i + 1);
    perception::SaveBinaryPng(dir / name, p.pushes()[i].objects_before);
    std::snprintf(name, sizeof name, "push_%02zu_after.png", i + 1);
    perception::SaveBinaryPng(dir / name, p.pushes()[i].objects_after);
  }
  // what the run left, a cube fallen off the plate included (load it with placement checks off)
  scene::SaveScene(p.true_scene(), dir / "final_scene.json", /*check_placement=*/false);
  files["final_scene"] = (dir / "final_scene.json").string();
  const cv::Mat sheet = ContactSheet(start_objects, p.pushes(), p.observation().object_grid,
                                     oracle.push_config().grid, oracle.View(p.true_scene()), title);
  perception::SaveRgbPng(dir / "contact_sheet.png", sheet);
  files["contact_sheet"] = (dir / "contact_sheet.png").string();
  files["push_images"] = static_cast<int>(2 * p.pushes().size());
  return files;
}

}  // namespace pushtamp::hybrid
