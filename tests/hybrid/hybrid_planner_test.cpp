#include "engine/hybrid/hybrid_planner.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/hybrid/evaluation.h"
#include "engine/hybrid/hybrid_world.h"
#include "engine/perception/images.h"
#include "engine/pusher/heuristic_pusher.h"
#include "tests/pusher/pusher_fixture.h"
#include "tests/support/test_support.h"

namespace pushtamp::hybrid {
namespace {

HybridWorld& World() {
  static HybridWorld world = HybridWorld::Default();
  return world;
}

TEST(HybridPlanner, InterlockWithTheHeuristicPusherEndsWithEveryCubeOnThePlate) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_EQ(planner.search(), StepStatus::SOLVED) << planner.outcome();
  EXPECT_GE(planner.pushes().size(), 1u);
  ASSERT_TRUE(planner.execution().has_value());
  // the simulator's word: every cube on the plate, no colliding sample
  EXPECT_EQ(planner.blocks_on_plate(), 4);
  EXPECT_EQ(planner.execution()->collisions, 0);
  // and the scene read back from bullet agrees: each footprint on the plate (2 mm tolerance), resting on it
  const scene::Box& plate = planner.scene().plate;
  for (const scene::Box& b : planner.scene().blocks) {
    EXPECT_TRUE(scene::FootprintOnPlate(b, plate, 0.002)) << b.name;
    EXPECT_NEAR(b.p_WB.z(), plate.p_WB.z() + plate.size_m.z() / 2 + b.size_m.z() / 2, 0.005) << b.name;
  }
}

TEST(HybridPlanner, SolvableSceneIsPickedWithoutAPush) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::OneBlock(0.5, 0.0));
  EXPECT_EQ(planner.search(), StepStatus::SOLVED);
  EXPECT_TRUE(planner.pushes().empty());
  EXPECT_EQ(planner.solves(), 1);
  EXPECT_EQ(planner.blocks_on_plate(), 1);
}

TEST(HybridPlanner, StagesRunInOrder) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_EQ(planner.stage(), Stage::kSolve);
  EXPECT_EQ(planner.step(), StepStatus::IN_PROGRESS);
  EXPECT_EQ(planner.stage(), Stage::kPropose);  // the interlock is unsolvable
  planner.step();
  EXPECT_EQ(planner.stage(), Stage::kPush);
  ASSERT_TRUE(planner.chosen().has_value());
  EXPECT_FALSE(planner.proposals().empty());
  planner.step();
  EXPECT_EQ(planner.pushes().size(), 1u);
  EXPECT_TRUE(planner.stage() == Stage::kSolve || planner.stage() == Stage::kPropose);
}

// the closed loop of a robot: the push as executed is kept, and a re-observed scene replaces
// the simulated outcome; the next solve works on it (a spread cube: solvable at once)
TEST(HybridPlanner, ReobserveReplacesThePushedSceneForTheNextSolve) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridConfig config;
  config.execute = false;
  HybridPlanner planner(*World().oracle, &heuristic, config, 1);
  EXPECT_THROW(planner.Reobserve(pusher::testing::OneBlock(0.5, 0.0)), Error);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_FALSE(planner.last_push().has_value());
  planner.step();  // solve: unsolvable
  planner.step();  // propose
  planner.step();  // push, in bullet
  ASSERT_EQ(planner.pushes().size(), 1u);
  ASSERT_TRUE(planner.last_push().has_value());
  EXPECT_EQ(planner.last_push()->valid(), planner.pushes().back().valid);
  if (planner.last_push()->valid_i) {
    EXPECT_FALSE(planner.last_push()->trajectory.empty());
  }
  const scene::Scene seen = pusher::testing::OneBlock(0.5, 0.0);
  planner.Reobserve(seen);
  ASSERT_EQ(planner.scene().blocks.size(), 1u);
  EXPECT_EQ(planner.scene().blocks[0].p_WB, seen.blocks[0].p_WB);
  EXPECT_EQ(perception::ImageDifferenceL2(planner.observation().objects, World().oracle->Observe(seen).objects), 0.0);
  // a valid push goes on to solve the scene given; an invalid one proposes again first
  while (planner.step() == StepStatus::IN_PROGRESS) {
  }
  EXPECT_EQ(planner.status(), StepStatus::SOLVED) << planner.outcome();
  EXPECT_EQ(planner.last_solve().steps.size(), 2u);  // pick and place of the one cube
}

TEST(HybridPlanner, TooSmallABudgetIsATimeoutNotASuccess) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridConfig config;
  config.budget_s = 1e-6;
  HybridPlanner planner(*World().oracle, &heuristic, config, 1);
  planner.initialize(pusher::testing::OneBlock(0.5, 0.0));
  EXPECT_EQ(planner.search(), StepStatus::TIMEOUT);
  EXPECT_EQ(planner.blocks_on_plate(), 0);
}

// the workstation steps stage by stage with pauses between: only time inside the planner's
// calls counts against the budget, so a pause spends none of it
TEST(HybridPlanner, PausesBetweenStepsDoNotSpendTheBudget) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  ASSERT_EQ(planner.step(), StepStatus::IN_PROGRESS);  // the first solve
  const double after_solve = planner.elapsed_s();
  EXPECT_GT(after_solve, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(planner.elapsed_s(), after_solve);
  planner.step();  // the proposal: its time counts
  EXPECT_GT(planner.elapsed_s(), after_solve);
  // between initialize() and the first step too
  HybridPlanner paused(*World().oracle, &heuristic, HybridConfig{}, 1);
  paused.initialize(pusher::testing::OneBlock(0.5, 0.0));
  const double before_pause = paused.elapsed_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(paused.elapsed_s(), before_pause);
}

TEST(HybridPlanner, TheSolverAloneFailsOnAnInterlock) {
  HybridPlanner planner(*World().oracle, nullptr, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_EQ(planner.search(), StepStatus::FAILED);
  EXPECT_TRUE(planner.pushes().empty());
  EXPECT_FALSE(planner.execution().has_value());
}

TEST(HybridPlanner, BadSettingsAndStepBeforeInitializeAreErrors) {
  HybridConfig config;
  config.budget_s = 0;
  EXPECT_THROW(HybridPlanner(*World().oracle, nullptr, config, 1), Error);
  HybridPlanner planner(*World().oracle, nullptr, HybridConfig{}, 1);
  EXPECT_THROW(planner.step(), Error);
}

// the execute stage fails when the execution has a problem, and says which: here the cube moved
// between the plan and its execution (a robot's re-observed scene), so the pick finds it 5 cm
// from the planned grasp and does not carry it. asked for a trace, the planner keeps the
// execution's, with the failure's moment marked (the studio replays it)
TEST(HybridPlanner, AnExecutionWithAProblemIsAFailureNamingTheProblem) {
  HybridConfig config;
  config.trace_rate_hz = 60.0;
  HybridPlanner planner(*World().oracle, nullptr, config, 1);
  planner.initialize(pusher::testing::OneBlock(0.5, 0.0));
  ASSERT_EQ(planner.step(), StepStatus::IN_PROGRESS);
  ASSERT_EQ(planner.stage(), Stage::kExecute);
  // 5 cm across the fingers' axis (the tool's y), clear of the open fingers coming down
  ASSERT_EQ(planner.last_solve().steps.size(), 2u);
  const tamp::PlanStep& pick = planner.last_solve().steps[0];
  Eigen::Vector3d across = (pick.X_WB * pick.X_TB.inverse()).linear().col(0);
  across.z() = 0.0;
  const Eigen::Vector3d p_W = Eigen::Vector3d(0.5, 0.0, 0.0) + 0.05 * across.normalized();
  planner.Reobserve(pusher::testing::OneBlock(p_W.x(), p_W.y()));
  EXPECT_EQ(planner.step(), StepStatus::FAILED);
  ASSERT_TRUE(planner.execution().has_value());
  EXPECT_FALSE(planner.execution()->succeeded());
  // in physics the fingers close on nothing where the plan has the cube (engine/execute)
  EXPECT_EQ(planner.execution()->status(), "grasp_missed") << planner.outcome();
  EXPECT_NE(planner.outcome().find("grasp_missed: pick block_0 grasp: the fingers closed"), std::string::npos)
      << planner.outcome();
  EXPECT_EQ(planner.blocks_on_plate(), 0);
  const std::optional<execute::ExecutionTrace>& trace = planner.execution()->trace;
  ASSERT_TRUE(trace.has_value());
  EXPECT_EQ(trace->rate_hz, 60.0);
  ASSERT_TRUE(trace->failure_t_s.has_value());
  EXPECT_EQ(*trace->failure_t_s, planner.execution()->failures.front().t_s);
  ASSERT_GE(trace->failure_frame, 0);
  EXPECT_EQ(trace->PhaseOf(trace->frames[trace->failure_frame]), "pick block_0 grasp");
  EXPECT_GT(trace->frames.back().t_s, *trace->failure_t_s);
}

// the budget covers the execution too: a clock that stands still until the plan has been executed
// and then reads 100 s later makes the execution spend it, whatever the machine. 60 s: TIMEOUT,
// though the execution itself succeeded; 200 s: SOLVED
TEST(HybridPlanner, ABudgetSpentDuringTheExecutionIsATimeout) {
  for (const double budget_s : {60.0, 200.0}) {
    HybridConfig config;
    config.budget_s = budget_s;
    HybridPlanner planner(*World().oracle, nullptr, config, 1);
    const auto t0 = std::chrono::steady_clock::now();
    planner.set_clock([&planner, t0] { return planner.execution() ? t0 + std::chrono::seconds(100) : t0; });
    planner.initialize(pusher::testing::OneBlock(0.5, 0.0));
    const StepStatus status = planner.search();
    ASSERT_TRUE(planner.execution().has_value()) << planner.outcome();
    EXPECT_TRUE(planner.execution()->succeeded());
    EXPECT_FALSE(planner.execution()->trace.has_value());  // none unless asked for
    EXPECT_DOUBLE_EQ(planner.elapsed_s(), 100.0);
    if (budget_s < 100.0) {
      EXPECT_EQ(status, StepStatus::TIMEOUT) << planner.outcome();
      EXPECT_EQ(planner.outcome(), "the budget ran out during the execution");
    } else {
      EXPECT_EQ(status, StepStatus::SOLVED) << planner.outcome();
    }
  }
}

// an estimator for the tests: every cube shifted by offset (or the last one left out), counting its calls
class ShiftedEstimator : public SceneEstimator {
 public:
  explicit ShiftedEstimator(Eigen::Vector3d offset_m, bool miss_last = false) : offset_m_(offset_m), miss_last_(miss_last) {}
  scene::Scene Estimate(const scene::Scene& truth) override {
    ++calls;
    scene::Scene s = truth;
    for (scene::Box& b : s.blocks) b.p_WB += offset_m_;
    if (miss_last_ && !s.blocks.empty()) s.blocks.pop_back();
    return s;
  }
  std::string name() const override { return "shifted"; }
  int calls = 0;

 private:
  Eigen::Vector3d offset_m_;
  bool miss_last_;
};

// with an estimator the planner plans on the estimate and executes in the truth: the belief is 3 mm
// off, so the plan's pick grasps the true cube 3 mm from where it planned (within the grasp
// tolerance), and the cube comes to rest 3 mm from the plan's place pose. had the plan run in the
// believed scene, it would rest on the place pose
TEST(HybridPlanner, WithAnEstimatorItPlansOnTheEstimateAndExecutesInTheTruth) {
  ShiftedEstimator shifted(Eigen::Vector3d(0.003, 0.0, 0.0));
  HybridPlanner planner(*World().oracle, nullptr, HybridConfig{}, 1);
  planner.set_estimator(&shifted);
  planner.initialize(pusher::testing::OneBlock(0.5, 0.0));
  ASSERT_EQ(planner.step(), StepStatus::IN_PROGRESS) << planner.outcome();
  ASSERT_EQ(planner.stage(), Stage::kExecute);
  EXPECT_EQ(shifted.calls, 1);
  EXPECT_EQ(planner.estimates(), 1);
  EXPECT_NEAR(planner.scene().blocks[0].p_WB.x(), 0.503, 1e-12);
  EXPECT_NEAR(planner.true_scene().blocks[0].p_WB.x(), 0.5, 1e-12);
  EXPECT_NEAR(planner.pose_errors().max_position_error_m, 0.003, 1e-12);
  // the plan was made on the belief
  ASSERT_EQ(planner.last_solve().steps.size(), 2u);
  EXPECT_NEAR(planner.last_solve().steps[0].X_WB.translation().x(), 0.503, 1e-9);
  EXPECT_EQ(planner.step(), StepStatus::SOLVED) << planner.outcome();
  ASSERT_TRUE(planner.execution().has_value());
  const Eigen::Vector3d planned = planner.last_solve().steps[1].X_WB.translation();
  const Eigen::Vector3d rest = planner.execution()->scene_after.blocks[0].p_WB;
  EXPECT_NEAR((rest - planned).head<2>().norm(), 0.003, 0.001) << rest.transpose() << " vs planned " << planned.transpose();
  EXPECT_EQ(planner.true_scene().blocks[0].p_WB, rest);
  // Reobserve is the closed loop's, where the caller estimates: not with an estimator
  EXPECT_THROW(planner.Reobserve(pusher::testing::OneBlock(0.5, 0.0)), Error);
}

// a push runs in the true scene, and the belief is estimated again from the scene it left
TEST(HybridPlanner, WithAnEstimatorAPushRunsInTheTruthAndTheSceneIsEstimatedAgain) {
  ShiftedEstimator shifted(Eigen::Vector3d(0.002, -0.001, 0.0));
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridConfig config;
  config.execute = false;
  HybridPlanner planner(*World().oracle, &heuristic, config, 1);
  planner.set_estimator(&shifted);
  planner.initialize(pusher::testing::Interlock2x2());
  planner.step();  // solve: unsolvable
  ASSERT_EQ(planner.stage(), Stage::kPropose) << planner.outcome();
  planner.step();  // propose
  planner.step();  // push
  ASSERT_TRUE(planner.last_push().has_value());
  EXPECT_EQ(shifted.calls, 2);
  EXPECT_EQ(planner.estimates(), 2);
  const scene::Scene& after = planner.last_push()->scene_after;
  ASSERT_EQ(planner.true_scene().blocks.size(), after.blocks.size());
  for (size_t i = 0; i < after.blocks.size(); ++i) {
    EXPECT_EQ(planner.true_scene().blocks[i].p_WB, after.blocks[i].p_WB);
    EXPECT_NEAR((planner.scene().blocks[i].p_WB - after.blocks[i].p_WB - Eigen::Vector3d(0.002, -0.001, 0.0)).norm(), 0.0, 1e-12);
  }
  // the push started from the true scene: its image before is the truth's render
  EXPECT_EQ(perception::ImageDifferenceL2(planner.pushes().back().objects_before,
                                          World().oracle->Observe(pusher::testing::Interlock2x2()).objects),
            0.0);
}

// an estimate that misses a cube ends the run before anything is planned on it, naming perception
TEST(HybridPlanner, AnEstimateThatMissesACubeIsAPerceptionFailure) {
  ShiftedEstimator missing(Eigen::Vector3d::Zero(), /*miss_last=*/true);
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.set_estimator(&missing);
  EXPECT_EQ(planner.initialize(pusher::testing::Interlock2x2()), StepStatus::FAILED);
  EXPECT_EQ(planner.search(), StepStatus::FAILED);
  EXPECT_TRUE(planner.perception_failed());
  EXPECT_EQ(planner.solves(), 0);
  EXPECT_NE(planner.outcome().find("perception: estimate 1 missed 1 of 4 cube(s)"), std::string::npos) << planner.outcome();
  EXPECT_EQ(planner.pose_errors().missed, 1);
}

// the real estimator: one cube seen in noisy depth is planned on where it was seen (measurably off
// the truth, by the error reported), and picked in the truth. (off the estimator's 1 mm grid and
// turned: a cube square on the grid's cells is found exactly)
TEST(HybridPlanner, ObservedFromDepthASpreadCubeIsPlannedOnTheEstimateAndPicked) {
  HybridPlanner planner(*World().oracle, nullptr, HybridConfig{}, 1);
  DepthEstimator depth(*World().oracle, 3);
  planner.set_estimator(&depth);
  scene::Scene truth = pusher::testing::OneBlock(0.5037, 0.0123);
  truth.blocks[0].q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  planner.initialize(truth);
  ASSERT_EQ(planner.scene().blocks.size(), 1u);
  const double off_m = (planner.scene().blocks[0].p_WB - planner.true_scene().blocks[0].p_WB).norm();
  EXPECT_GT(off_m, 1e-5);
  EXPECT_LT(off_m, 0.004);
  EXPECT_DOUBLE_EQ(planner.pose_errors().max_position_error_m, off_m);
  EXPECT_EQ(planner.search(), StepStatus::SOLVED) << planner.outcome();
  EXPECT_EQ(planner.blocks_on_plate(), 1);
  EXPECT_EQ(depth.images(), 1);
}

// evaluate's rows are keyed by (cubes, seed, method), but a uniform count's square depends on every
// seed of the run: options.json keeps the squares used, and a resume with another --scenes that
// would change one is refused naming it. (a 1e-6 s budget ends each run at once: TIMEOUT rows)
TEST(Evaluate, AResumeThatWouldChangeACountsSquareIsRefusedNamingIt) {
  namespace fs = std::filesystem;
  const int cubes = 6;
  std::vector<uint64_t> one = {SceneSeed(0, cubes, 0)}, many;
  for (int i = 0; i < 40; ++i) many.push_back(SceneSeed(0, cubes, i));
  const double small = RegionFor(cubes, one, 0.10), large = RegionFor(cubes, many, 0.10);
  ASSERT_LT(small, large);  // what the test is about: --scenes changes the square
  int scenes = 1;
  while (RegionFor(cubes, std::vector<uint64_t>(many.begin(), many.begin() + scenes + 1), 0.10) == small) ++scenes;
  EvaluateOptions o;
  o.blocks = {cubes};
  o.scenes = 1;
  o.methods = {"solver"};
  o.budget_s = 1e-6;
  o.settle_s = 0.0;
  o.progress = false;
  o.out_dir = testing_support::TestTempDir() / "evaluate_regions";
  fs::remove_all(o.out_dir);
  const nlohmann::json first = Evaluate(o);
  EXPECT_EQ(first["regions_m"][std::to_string(cubes)].get<double>(), small);
  const nlohmann::json written = nlohmann::json::parse(std::ifstream(o.out_dir / "options.json"));
  EXPECT_EQ(written["regions_m"][std::to_string(cubes)].get<double>(), small);
  // more scenes in the same square: a resume
  o.scenes = scenes;
  EXPECT_NO_THROW(Evaluate(o));
  // one more scene widens the square: refused, naming the file, the count and both squares
  o.scenes = scenes + 1;
  const double wider = RegionFor(cubes, std::vector<uint64_t>(many.begin(), many.begin() + o.scenes), 0.10);
  std::ostringstream expected;
  expected << "region for " << cubes << " cubes was " << small << " m, this run would use " << wider << " m";
  const std::string error = testing_support::ErrorOf([&] { Evaluate(o); });
  EXPECT_NE(error.find("options.json"), std::string::npos) << error;
  EXPECT_NE(error.find(expected.str()), std::string::npos) << error << "\nexpected: " << expected.str();
  // a count new to the folder adds its square and runs
  o.scenes = 1;
  o.blocks = {cubes, 4};
  EXPECT_NO_THROW(Evaluate(o));
  const nlohmann::json merged = nlohmann::json::parse(std::ifstream(o.out_dir / "options.json"));
  EXPECT_EQ(merged["regions_m"][std::to_string(cubes)].get<double>(), small);
  EXPECT_TRUE(merged["regions_m"].contains("4"));
}

}  // namespace
}  // namespace pushtamp::hybrid
