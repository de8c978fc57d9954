// the studio's ui run headless (egl + imgui's opengl3 backend) with scripted mouse and keys.
// the golden crop of the push panel is rewritten with PUSHTAMP_UPDATE_GOLDENS=1.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/common/error.h"
#include "engine/perception/images.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/dropped_scene.h"
#include "ui/headless.h"
#include "ui/script.h"
#include "ui/studio.h"
#include "tests/support/test_support.h"
#include "tests/support/worker_gate.h"
#include "tests/ui/forwarding_plan_backend.h"
#include "tests/ui/ui_test_support.h"

namespace pushtamp::ui {
namespace {
using ui_tests::TempDir;
using ui_tests::kScene;

namespace fs = std::filesystem;

const fs::path kGolden = fs::path(PUSHTAMP_TEST_DATA_DIR) / "golden" / "push_grid.png";

// one driver and studio for the whole binary: llvmpipe start-up and mesh loading are slow
struct Shared {
  std::unique_ptr<HeadlessDriver> driver;
  std::unique_ptr<Studio> studio;
};

Shared& Get() {
  static Shared s = [] {
    Shared x;
    const StudioConfig config = DefaultStudioConfig();
    x.driver = std::make_unique<HeadlessDriver>(config.width_px, config.height_px);
    x.studio = std::make_unique<Studio>(config);
    return x;
  }();
  return s;
}

// holds the studio's jobs named `job` on their worker until the gate opens; at the end of the
// test the gate opens and the hook is cleared, whatever the test did meanwhile
struct HeldJob {
  HeldJob(Studio& studio, const std::string& job) : studio(studio) {
    studio.jobs().SetBeforeWork([gate = gate, job](const std::string& name) {
      if (name == job) gate->Hold();
    });
  }
  ~HeldJob() {
    gate->Open();
    studio.jobs().SetBeforeWork(nullptr);
  }
  HeldJob(const HeldJob&) = delete;
  HeldJob& operator=(const HeldJob&) = delete;
  Studio& studio;
  std::shared_ptr<testing_support::WorkerGate> gate = std::make_shared<testing_support::WorkerGate>();
};

ScriptResult Play(const std::string& json) {
  Shared& s = Get();
  return RunScript(ParseScript(nlohmann::json::parse(json), "test.json"), *s.driver, *s.studio);
}

std::string PlayError(const std::string& json) {
  try {
    Play(json);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool Near(const cv::Vec3b& p, const Eigen::Vector4f& rgba, int tol) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(p[k] - static_cast<int>(std::lround(rgba[k] * 255))) > tol) return false;
  }
  return true;
}

// pixels of the colour within a rectangle of the screenshot
int CountColour(const cv::Mat& rgb, const WidgetRect& r, const Eigen::Vector4f& rgba, int tol) {
  int n = 0;
  for (int y = static_cast<int>(r.y0); y < static_cast<int>(r.y1); ++y) {
    for (int x = static_cast<int>(r.x0); x < static_cast<int>(r.x1); ++x) {
      if (Near(rgb.at<cv::Vec3b>(y, x), rgba, tol)) ++n;
    }
  }
  return n;
}

TEST(HeadlessStudio, DefaultSceneShowsEveryPanel) {
  Shared& s = Get();
  Play(R"({"steps": [{"do": "generate", "generator": "interlock", "blocks": 5, "seed": 0}, {"do": "frames", "count": 2}]})");
  for (const char* w : {"scene.load", "scene.save", "scene.generate", "scene.reset", "viewport.image",
                        "observation.objects", "observation.bin", "push.grid", "push.execute", "plan.solve",
                        "log.clear"}) {
    EXPECT_NE(s.studio->widgets().Find(w), nullptr) << w;
  }
  const cv::Mat shot = s.driver->Screenshot();
  ASSERT_EQ(shot.cols, 1280);
  ASSERT_EQ(shot.rows, 720);
  // the 3d view shows red blocks; the object image shows white object pixels
  const WidgetRect view = *s.studio->widgets().Find("viewport.image");
  EXPECT_GT(CountColour(shot, view, s.studio->config().Colour("block"), 90), 200);
  const WidgetRect objects = *s.studio->widgets().Find("observation.objects");
  EXPECT_GT(CountColour(shot, objects, {1, 1, 1, 1}, 10), 300);
  EXPECT_EQ(s.studio->observation().objects.rows, 100);
  // hovering the object image reports the pixel under the mouse
  Play(R"({"steps": [{"do": "hover", "widget": "observation.objects", "at": [0.505, 0.505]}]})");
  ASSERT_TRUE(s.studio->hovered_pixel().has_value());
  const auto& px = *s.studio->hovered_pixel();
  EXPECT_EQ(px.image, "objects");
  EXPECT_EQ(px.row, 50);
  EXPECT_EQ(px.col, 50);
  EXPECT_EQ(px.value, s.studio->observation().objects.at<unsigned char>(50, 50));
  EXPECT_NEAR(px.xy_m.x(), 0.50, 0.005);
  EXPECT_NEAR(px.xy_m.y(), 0.00, 0.005);
  // and over the push grid the cell
  Play(R"({"steps": [{"do": "hover", "widget": "push.grid", "at": [0.5, 0.5]}]})");
  ASSERT_TRUE(s.studio->hovered_cell().has_value());
  EXPECT_EQ(*s.studio->hovered_cell(), Eigen::Vector2i(10, 15));
  EXPECT_GT(cv::countNonZero(s.studio->observation().objects), 500);
}

TEST(HeadlessStudio, ScriptedPushShowsArrowMatchesGoldenAndExecutes) {
  Shared& s = Get();
  const fs::path shot_path = TempDir() / "pushtamp_ui_push.png";
  // a push along +y into the interlocked 2 x 2 block at the bin centre
  Play(R"({"steps": [{"do": "load_scene", "path": ")" + kScene + R"("},
           {"do": "click_cell", "cell": [10, 3]}, {"do": "click_cell", "cell": [10, 12]},
           {"do": "screenshot", "path": ")" + shot_path.string() + R"("}]})");
  ASSERT_TRUE(s.studio->push_cells().has_value());
  EXPECT_EQ(s.studio->push_cells()->sx, 10);
  EXPECT_EQ(s.studio->push_cells()->sy, 3);
  EXPECT_EQ(s.studio->push_cells()->ey, 12);
  ASSERT_TRUE(fs::exists(shot_path));
  const cv::Mat shot = perception::LoadRgbPng(shot_path);

  // the arrow: its colour along the line between the two cell centres in the push panel
  const Eigen::Vector2f a = *s.studio->PushCellOnScreen(10, 3), b = *s.studio->PushCellOnScreen(10, 12);
  const Eigen::Vector4f arrow = s.studio->config().Colour("arrow");
  int on_arrow = 0;
  for (int k = 2; k <= 8; ++k) {
    const Eigen::Vector2f p = a + (b - a) * (k / 10.0f);
    on_arrow += Near(shot.at<cv::Vec3b>(static_cast<int>(p.y()), static_cast<int>(p.x())), arrow, 40);
  }
  EXPECT_GE(on_arrow, 6) << "arrow from (" << a.transpose() << ") to (" << b.transpose() << ")";
  // start and end cells are filled with their colours
  const WidgetRect grid = *s.studio->widgets().Find("push.grid");
  EXPECT_GT(CountColour(shot, grid, s.studio->config().Colour("arrow"), 40), 60);

  // golden: the push panel's grid image, within a tolerance
  const cv::Rect crop(static_cast<int>(grid.x0), static_cast<int>(grid.y0), static_cast<int>(grid.x1 - grid.x0),
                      static_cast<int>(grid.y1 - grid.y0));
  const cv::Mat region = shot(crop).clone();
  // with PUSHTAMP_UPDATE_GOLDENS=1 the golden is rewritten instead of compared (never with itself),
  // and the test ends as skipped so that such a run is not taken for a passed comparison
  const char* update = std::getenv("PUSHTAMP_UPDATE_GOLDENS");
  const bool rewrite_golden = update && std::string(update) == "1";
  if (rewrite_golden) {
    fs::create_directories(kGolden.parent_path());
    perception::SaveRgbPng(kGolden, region);
  } else {
    ASSERT_TRUE(fs::exists(kGolden)) << "no golden; run with PUSHTAMP_UPDATE_GOLDENS=1";
    const cv::Mat golden = perception::LoadRgbPng(kGolden);
    ASSERT_EQ(golden.size(), region.size());
    // compared at a quarter of the resolution (area averages), so a rasteriser that puts a
    // one-pixel grid line one pixel over still passes; the arrow itself is checked above
    cv::Mat small_golden, small_region, diff;
    cv::resize(golden, small_golden, cv::Size(), 0.25, 0.25, cv::INTER_AREA);
    cv::resize(region, small_region, cv::Size(), 0.25, 0.25, cv::INTER_AREA);
    cv::absdiff(small_golden, small_region, diff);
    diff = diff.reshape(1);
    EXPECT_LT(cv::mean(diff)[0], 4.0);
    EXPECT_LT(cv::countNonZero(diff > 50), static_cast<int>(0.02 * diff.total()));
  }

#ifndef PUSHTAMP_TEST_UI_HAVE_PUSH
  // built without engine/push: the button is disabled and the script says why
  ASSERT_FALSE(s.studio->push_backend().available());
  const std::string e = PlayError(R"({"steps": [{"do": "execute_push"}]})");
  EXPECT_NE(e.find("push.execute' is disabled"), std::string::npos) << e;
  return;
#endif
  ASSERT_TRUE(s.studio->push_backend().available()) << s.studio->push_backend().status();
  const scene::Scene before = s.studio->scene();
  // Execute runs the push on a worker, held there until the test lets it go: frames go on
  // meanwhile, the button is disabled and the scene stays as it was until the result is applied
  const HeldJob held(*s.studio, "push.execute");
  testing_support::WorkerGate* const gate = held.gate.get();
  Play(R"({"steps": [{"do": "click", "widget": "push.execute"}]})");
  ASSERT_TRUE(gate->WaitHeld()) << "no push.execute job started";
  const int frames = s.driver->frames();
  for (int k = 0; k < 5; ++k) {
    Play(R"({"steps": [{"do": "frames", "count": 1}]})");
    ASSERT_TRUE(s.studio->state().executing_push());
    EXPECT_EQ(s.studio->num_pushes(), 0);
    for (size_t i = 0; i < before.blocks.size(); ++i) {
      EXPECT_TRUE(s.studio->scene().blocks[i].p_WB.isApprox(before.blocks[i].p_WB, 1e-12));
    }
    ASSERT_FALSE(s.studio->widgets().Find("push.execute")->enabled);
  }
  EXPECT_EQ(s.driver->frames(), frames + 5);
  // let it go (and the pushes below run unheld): its result lands
  s.studio->jobs().SetBeforeWork(nullptr);
  gate->Open();
  Play(R"({"steps": [{"do": "wait_idle", "timeout_s": 120}]})");
  EXPECT_FALSE(s.studio->state().executing_push());
  EXPECT_TRUE(s.studio->widgets().Find("push.execute")->enabled);
  ASSERT_EQ(s.studio->num_pushes(), 1);
  const PushOutcome first = *s.studio->last_push();
  // the script step waits for it; the same push from the same scene gives the same result
  Play(R"({"steps": [{"do": "undo_push"}, {"do": "execute_push"}, {"do": "frames", "count": 2}]})");
  ASSERT_EQ(s.studio->num_pushes(), 1);
  for (size_t i = 0; i < before.blocks.size(); ++i) {
    EXPECT_TRUE(s.studio->scene().blocks[i].p_WB.isApprox(first.after.blocks[i].p_WB, 1e-12)) << i;
  }
  ASSERT_TRUE(s.studio->last_push().has_value());
  const PushOutcome& o = *s.studio->last_push();
  EXPECT_FALSE(o.objects_before.empty());
  EXPECT_FALSE(o.objects_after.empty());
  EXPECT_FALSE(o.valid_i.reason.empty());
  EXPECT_EQ(o.valid, o.valid_i.ok && o.valid_e.ok && o.valid_c.ok);
  // the flags are drawn in the push panel in the valid / invalid colours
  const cv::Mat after = s.driver->Screenshot();
  const WidgetRect panel{grid.x0, grid.y1, 1279, 719};
  EXPECT_GT(CountColour(after, panel, s.studio->config().Colour("valid"), 30) +
                CountColour(after, panel, s.studio->config().Colour("invalid"), 30),
            20);
  // undo puts every block back
  Play(R"({"steps": [{"do": "undo_push"}]})");
  EXPECT_EQ(s.studio->num_pushes(), 0);
  for (size_t i = 0; i < before.blocks.size(); ++i) {
    EXPECT_TRUE(s.studio->scene().blocks[i].p_WB.isApprox(before.blocks[i].p_WB, 1e-12));
  }
  if (rewrite_golden) GTEST_SKIP() << "wrote " << kGolden << "; not compared (PUSHTAMP_UPDATE_GOLDENS=1)";
}

TEST(HeadlessStudio, ClickingABlockInThe3dViewSelectsIt) {
  Shared& s = Get();
  Play(R"({"steps": [{"do": "load_scene", "path": ")" + kScene + R"("}, {"do": "frames", "count": 1}]})");
  const WidgetRect view = *s.studio->widgets().Find("viewport.image");
  const render::Camera cam =
      s.studio->view_camera().ToCamera(static_cast<int>(view.x1 - view.x0), static_cast<int>(view.y1 - view.y0));
  const scene::Box& target = s.studio->scene().blocks.back();
  const Eigen::Vector3d top = target.p_WB + Eigen::Vector3d(0, 0, 0.5 * target.size_m.z());
  const Eigen::Vector2d uv = cam.Project(cam.X_WC.inverse() * top);
  const double fx = (uv.x() + 0.5) / (view.x1 - view.x0), fy = (uv.y() + 0.5) / (view.y1 - view.y0);
  Play(R"({"steps": [{"do": "click", "widget": "viewport.image", "at": [)" + std::to_string(fx) + ", " +
       std::to_string(fy) + "]}]}");
  EXPECT_EQ(s.studio->selected(), target.name);
  // shift+click picks the push-grid cell under the mouse on the floor
  const Eigen::Vector2d cell_xy = s.studio->push_grid().CellCentre(3, 27);
  const Eigen::Vector2d cell_uv = cam.Project(cam.X_WC.inverse() * Eigen::Vector3d(cell_xy.x(), cell_xy.y(), 0.0));
  s.studio->ClearCells();
  Play(R"({"steps": [{"do": "click", "widget": "viewport.image", "shift": true, "at": [)" +
       std::to_string((cell_uv.x() + 0.5) / (view.x1 - view.x0)) + ", " +
       std::to_string((cell_uv.y() + 0.5) / (view.y1 - view.y0)) + "]}]}");
  ASSERT_TRUE(s.studio->push_start().has_value());
  EXPECT_EQ(*s.studio->push_start(), Eigen::Vector2i(3, 27));
  EXPECT_EQ(s.studio->selected(), target.name);
  // idle frames reuse the last render of the 3d view; a camera move renders again
  const int renders = s.studio->view_renders();
  Play(R"({"steps": [{"do": "frames", "count": 5}]})");
  EXPECT_EQ(s.studio->view_renders(), renders);
  // a drag orbits instead of selecting
  const double yaw = s.studio->view_camera().yaw_rad;
  Play(R"({"steps": [{"do": "drag", "widget": "viewport.image", "from": [0.5, 0.5], "to": [0.7, 0.5]}]})");
  EXPECT_NE(s.studio->view_camera().yaw_rad, yaw);
  EXPECT_GT(s.studio->view_renders(), renders);
  EXPECT_EQ(s.studio->selected(), target.name);
}

TEST(HeadlessStudio, KeyboardResetsAndSaves) {
  Shared& s = Get();
  const fs::path saved = TempDir() / "pushtamp_ui_saved.json";
  fs::remove(saved);
  Play(R"({"steps": [{"do": "load_scene", "path": ")" + kScene + R"("},
           {"do": "click_cell", "cell": [1, 1]}, {"do": "click_cell", "cell": [2, 2]}]})");
  ASSERT_TRUE(s.studio->push_cells().has_value());
  Play(R"({"steps": [{"do": "key", "key": "r"}]})");
  EXPECT_FALSE(s.studio->push_cells().has_value());
  s.studio->set_scene_path(saved.string());
  Play(R"({"steps": [{"do": "key", "key": "ctrl+s"}]})");
  ASSERT_TRUE(fs::exists(saved));
  EXPECT_EQ(scene::LoadScene(saved).blocks.size(), s.studio->scene().blocks.size());
  // space and arrows with no plan: a warning in the log, nothing else
  const int errors = s.studio->log().num_errors();
  Play(R"({"steps": [{"do": "key", "key": "space"}, {"do": "key", "key": "right"}]})");
  EXPECT_FALSE(s.studio->playing());
  EXPECT_EQ(s.studio->log().num_errors(), errors);
}

TEST(HeadlessStudio, GenerateOnADroppedSceneRunsAsAJobWhileFramesGoOn) {
  Shared& s = Get();
  StudioState& state = s.studio->state();
  state.generator = "dropped";
  state.generator_blocks = 4;
  state.generator_seed = 3;
  // the job is held on its worker until the test lets it go
  const HeldJob held(*s.studio, "scene.generate");
  testing_support::WorkerGate* const gate = held.gate.get();
  struct Restore {
    Shared& s;
    ~Restore() { s.studio->state().generator = "interlock"; }
  } restore{s};
  Play(R"({"steps": [{"do": "frames", "count": 2}]})");
  const std::string before = scene::ToJson(s.studio->scene()).dump();
  // a click by hand (a script's click waits for the job)
  ASSERT_NE(s.studio->widgets().Find("scene.generate"), nullptr);
  const WidgetRect button = *s.studio->widgets().Find("scene.generate");
  s.driver->MoveMouse(button.cx(), button.cy());
  s.driver->RunFrame(*s.studio);
  s.driver->SetMouseButton(0, true);
  s.driver->RunFrame(*s.studio);
  s.driver->SetMouseButton(0, false);
  s.driver->RunFrame(*s.studio);
  ASSERT_TRUE(gate->WaitHeld()) << "no scene.generate job started";
  for (int k = 0; k < 3; ++k) {
    s.driver->RunFrame(*s.studio);
    EXPECT_TRUE(s.studio->jobs().busy("scene.generate"));
    EXPECT_EQ(scene::ToJson(s.studio->scene()).dump(), before);
    EXPECT_FALSE(s.studio->widgets().Find("scene.generate")->enabled);
  }
  gate->Open();
  Play(R"({"steps": [{"do": "wait_idle", "timeout_s": 60}, {"do": "frames", "count": 1}]})");
  const scene::Scene expected = sim::GenerateScene("dropped", 4, 3, scene::DefaultGeneratorConfig());
  EXPECT_EQ(scene::ToJson(s.studio->scene()).dump(), scene::ToJson(expected).dump());
  EXPECT_TRUE(s.studio->widgets().Find("scene.generate")->enabled);
}

TEST(HeadlessStudio, BadScriptsFailClearlyAndLeaveTheStudioWorking) {
  Shared& s = Get();
  const std::string unknown = PlayError(R"({"steps": [{"do": "click", "widget": "push.exec"}]})");
  EXPECT_NE(unknown.find("test.json: steps[0]"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown widget 'push.exec'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("push.execute"), std::string::npos) << unknown;  // the known ones are listed
  const std::string missing = PlayError(R"({"steps": [{"do": "load_scene", "path": "/nonexistent/scene.json"}]})");
  EXPECT_NE(missing.find("/nonexistent/scene.json"), std::string::npos) << missing;
  const std::string cell = PlayError(R"({"steps": [{"do": "click_cell", "cell": [21, 0]}]})");
  EXPECT_NE(cell.find("outside the 21 x 31 push grid"), std::string::npos) << cell;
  if (!s.studio->plan_backend().available()) {
    const std::string plan = PlayError(R"({"steps": [{"do": "step_plan"}]})");
    EXPECT_NE(plan.find("not available"), std::string::npos) << plan;
  }
  // still alive and drawing
  Play(R"({"steps": [{"do": "load_scene", "path": ")" + kScene + R"("}, {"do": "frames", "count": 1}]})");
  EXPECT_EQ(s.studio->scene_path(), kScene);
}

}  // namespace
}  // namespace pushtamp::ui

namespace pushtamp::ui {
namespace {

// a stand-in solver for the plan panel's mechanics (the real one is engine/tamp's adapter):
// pick then place of block_0, ten trajectory points each, swinging the first arm joint
class TestPlanBackend : public PlanBackend {
 public:
  bool available() const override { return true; }
  std::string status() const override { return "test plan backend"; }
  void Start(const scene::Scene& scene) override {
    scene_ = scene;
    steps_ = 0;
  }
  // three steps, one per frame slice at most... all within one slice here
  bool Step() override { return ++steps_ >= 3; }
  std::string Progress() const override { return std::to_string(steps_) + " steps"; }
  double time_limit_s() const override { return 1.0; }
  Plan Result() override {
    const scene::Scene& scene = scene_;
    const robot::RobotModel robot = robot::RobotModel::LoadDefault();
    const Eigen::VectorXd q_arm = Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7);
    Plan plan;
    for (const char* name : {"pick", "place"}) {
      PlanAction a;
      a.name = name;
      a.arguments = {"block_0", std::string(name) == "pick" ? "g0" : "p0"};
      a.object = "block_0";
      a.has_grasp = true;
      a.X_WG.translation() = scene.blocks[0].p_WB + Eigen::Vector3d(0, 0, 0.1);
      a.has_pose = std::string(name) == "place";
      a.X_WO.translation() = Eigen::Vector3d(0.0, 0.5, 0.03);
      a.attach_index = std::string(name) == "pick" ? 5 : -1;
      a.detach_index = std::string(name) == "place" ? 5 : -1;
      a.X_TB.translation() = Eigen::Vector3d(0, 0, 0.02);
      for (int k = 0; k < 10; ++k) {
        Eigen::VectorXd q = q_arm;
        q[0] = (plan.actions.size() * 10 + k) * 0.05;
        a.trajectory.push_back(robot.FullPositions(q, 0.02));
      }
      plan.actions.push_back(a);
    }
    plan.summary = "test";
    return plan;
  }

 private:
  scene::Scene scene_;
  int steps_ = 0;
};

TEST(HeadlessStudio, PlanPanelListsStepsAndPlaysATrajectory) {
  Shared& shared = Get();
  Studio studio(DefaultStudioConfig(), kScene, MakePushBackend,
                [](const robot::RobotModel&) { return std::make_unique<TestPlanBackend>(); });
  auto play = [&](const std::string& json) {
    RunScript(ParseScript(nlohmann::json::parse(json), "plan.json"), *shared.driver, studio);
  };
  play(R"({"steps": [{"do": "click", "widget": "plan.solve"}, {"do": "wait_plan", "timeout_s": 10}]})");
  EXPECT_FALSE(studio.solving());
  ASSERT_EQ(studio.plan().actions.size(), 2u);
  ASSERT_NE(studio.widgets().Find("plan.action.1"), nullptr);
  EXPECT_EQ(studio.plan_step(), 0);
  play(R"({"steps": [{"do": "step_plan", "count": 2}, {"do": "key", "key": "right"}, {"do": "key", "key": "left"}]})");
  EXPECT_EQ(studio.plan_step(), 2);
  EXPECT_NEAR(studio.DisplayedRobotPositions()[0], 0.10, 1e-12);
  // before the grasp block_0 stands where it was; after it, it rides in the hand
  EXPECT_TRUE(studio.DisplayedScene().blocks[0].p_WB.isApprox(studio.scene().blocks[0].p_WB));
  play(R"({"steps": [{"do": "step_plan", "count": 5}]})");
  EXPECT_EQ(studio.plan_step(), 7);
  const robot::RobotModel robot = robot::RobotModel::LoadDefault();
  const Eigen::Vector3d in_hand = robot.ToolPose(studio.DisplayedRobotPositions()) * Eigen::Vector3d(0, 0, 0.02);
  EXPECT_TRUE(studio.DisplayedScene().blocks[0].p_WB.isApprox(in_hand, 1e-9));
  // selecting the second action jumps to its first step
  play(R"({"steps": [{"do": "click", "widget": "plan.action.1"}]})");
  EXPECT_EQ(studio.plan_action(), 1);
  EXPECT_EQ(studio.plan_step(), 10);
  // space plays at playback_steps_per_s and stops at the end
  play(R"({"steps": [{"do": "key", "key": "space"}, {"do": "frames", "count": 60}]})");
  EXPECT_EQ(studio.plan_step(), 19);
  EXPECT_FALSE(studio.playing());
  EXPECT_NEAR(studio.DisplayedRobotPositions()[0], 0.95, 1e-12);
  // placed: on the plate, and the real scene is untouched
  EXPECT_TRUE(studio.DisplayedScene().blocks[0].p_WB.isApprox(Eigen::Vector3d(0.0, 0.5, 0.03)));
  EXPECT_FALSE(studio.scene().blocks[0].p_WB.isApprox(Eigen::Vector3d(0.0, 0.5, 0.03)));
}

}  // namespace
}  // namespace pushtamp::ui

namespace pushtamp::ui {
namespace {

// what the held plan backend below shares with its test
struct SolveWatch {
  testing_support::WorkerGate gate;
  const std::thread::id ui = std::this_thread::get_id();  // the test's thread draws the frames
  std::atomic<bool> started{false}, on_ui_thread{false};
};

// the engine's plan backend, held at the start of its solve until the gate opens; it notes a
// call on the ui thread instead of holding there (a solve there would block the frames)
class HeldPlanBackend : public ui_tests::ForwardingPlanBackend {
 public:
  HeldPlanBackend(std::unique_ptr<PlanBackend> inner, std::shared_ptr<SolveWatch> watch)
      : ForwardingPlanBackend(std::move(inner)), watch_(std::move(watch)) {}
  void Start(const scene::Scene& scene) override {
    if (std::this_thread::get_id() == watch_->ui) watch_->on_ui_thread = true;
    watch_->started = true;
    if (!watch_->on_ui_thread) watch_->gate.Hold();
    ForwardingPlanBackend::Start(scene);
  }
  bool Step() override {
    if (std::this_thread::get_id() == watch_->ui) watch_->on_ui_thread = true;
    return ForwardingPlanBackend::Step();
  }

 private:
  std::shared_ptr<SolveWatch> watch_;
};

// the real solver (engine/tamp) through the panel: the solve runs on a worker (held there, the
// ui draws frames and says it solves), and the plan of a scene it solves (uniform, 4 blocks,
// seed 1: solved by the cli too) alternates pick and place with trajectories. no plan is a failure.
TEST(HeadlessStudio, PlanPanelRunsTheTampSolver) {
  Shared& shared = Get();
#ifndef PUSHTAMP_TEST_UI_HAVE_TAMP
  ASSERT_FALSE(shared.studio->plan_backend().available());
  return;
#endif
  // a studio of its own over the held backend
  auto watch = std::make_shared<SolveWatch>();
  Studio studio(DefaultStudioConfig(), kScene, MakePushBackend, [watch](const robot::RobotModel& robot) {
    return std::make_unique<HeldPlanBackend>(MakePlanBackend(robot), watch);
  });
  // whatever happens below, the worker is let go before the studio joins it
  struct OpenAtExit {
    std::shared_ptr<SolveWatch> watch;
    ~OpenAtExit() { watch->gate.Open(); }
  } open_at_exit{watch};
  auto play = [&](const std::string& json) {
    RunScript(ParseScript(nlohmann::json::parse(json), "tamp.json"), *shared.driver, studio);
  };
  ASSERT_TRUE(studio.plan_backend().available()) << studio.plan_backend().status();
  play(R"({"steps": [{"do": "generate", "generator": "uniform", "blocks": 4, "seed": 1},
           {"do": "show_panel", "title": "Plan"}, {"do": "click", "widget": "plan.solve"}]})");
  // the solve waits at its start, on a worker: the ui thread's frames go on and show it solving
  const auto start = std::chrono::steady_clock::now();
  while (!watch->started && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(watch->started) << "the click started no solve";
  ASSERT_FALSE(watch->on_ui_thread) << "the solve ran on the ui thread";
  ASSERT_TRUE(watch->gate.WaitHeld());
  const int frames = shared.driver->frames();
  play(R"({"steps": [{"do": "frames", "count": 10}]})");
  EXPECT_EQ(shared.driver->frames(), frames + 10);
  EXPECT_TRUE(studio.solving());
  EXPECT_NE(studio.widgets().Find("plan.cancel"), nullptr) << "the plan panel does not say it solves";
  EXPECT_TRUE(studio.plan().actions.empty());
  watch->gate.Open();
  play(R"({"steps": [{"do": "wait_plan", "timeout_s": 90}]})");
  EXPECT_FALSE(studio.solving());
  EXPECT_FALSE(watch->on_ui_thread) << "a solver step ran on the ui thread";
  ASSERT_FALSE(studio.plan().actions.empty()) << "solver found no plan: " << studio.plan().summary;
  const Plan& plan = studio.plan();
  EXPECT_EQ(plan.actions.size(), 8u);
  for (size_t i = 0; i < plan.actions.size(); ++i) {
    EXPECT_EQ(plan.actions[i].name, i % 2 == 0 ? "pick" : "place");
    EXPECT_FALSE(plan.actions[i].trajectory.empty());
  }
  const Eigen::VectorXd q0 = studio.DisplayedRobotPositions();
  play(R"({"steps": [{"do": "step_plan", "count": 3}]})");
  EXPECT_EQ(studio.plan_step(), 3);
  EXPECT_GT((studio.DisplayedRobotPositions() - q0).norm(), 1e-6);
}

}  // namespace
}  // namespace pushtamp::ui
