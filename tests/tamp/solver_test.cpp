#include "engine/tamp/execution.h"
#include "engine/tamp/solver.h"

#include <atomic>
#include <cmath>
#include <thread>
#include <gtest/gtest.h>

#include "tests/tamp/tamp_test_support.h"

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/authors_scene.h"
#include "engine/sim/world.h"

namespace pushtamp::tamp {
namespace {

using tamp_tests::Cube;
using tamp_tests::SceneWith;
using tamp_tests::TheSolver;


scene::Scene SpreadOut5() {
  return SceneWith({Cube(0, 0.44, -0.10), Cube(1, 0.56, -0.10), Cube(2, 0.44, 0.10), Cube(3, 0.56, 0.10),
                    Cube(4, 0.50, 0.0, 0.4)});
}

// the authors' scene of 4 cubes, seed 7 (tests/sim/authors_scene_test.cpp pins it): block_2
// rests on block_0. the plan picks the top cube first and the physical execution earns it
TEST(Solver, ACubeOnAnotherIsPickedFirstAndThePlanExecutesInPhysics) {
  const scene::Scene s = sim::GenerateAuthors(4, 7, scene::DefaultGeneratorConfig());
  ASSERT_EQ(s.provenance.physics_left->resting_on, (std::vector<std::pair<std::string, std::string>>{{"block_2", "block_0"}}));
  const SolveResult r = TheSolver().solve(s, 20.0, Algorithm::kAdaptive);
  ASSERT_EQ(r.status, Status::SOLVED) << StatsJson(r.stats).dump();
  auto pick_index = [&](const std::string& block) {
    for (size_t i = 0; i < r.steps.size(); ++i) {
      if (r.steps[i].action == "pick" && r.steps[i].block == block) return static_cast<int>(i);
    }
    return -1;
  };
  ASSERT_GE(pick_index("block_2"), 0);
  EXPECT_LT(pick_index("block_2"), pick_index("block_0"));
  execute::ExecuteConfig physical = execute::DefaultExecuteConfig();
  physical.mode = execute::ExecutionMode::kPhysical;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig(), physical);
  EXPECT_TRUE(e.succeeded()) << (e.problems.empty() ? "" : e.problems.front());
  EXPECT_EQ(e.blocks_on_plate, 4);

  // the bottom cube first, as a plan that did not see the top one: physics lifts the top cube
  // along or knocks it off, and the execution says so
  scene::Scene without_top = s;
  without_top.blocks.erase(without_top.blocks.begin() + 2);
  const SolveResult blind = TheSolver().solve(without_top, 20.0, Algorithm::kAdaptive);
  ASSERT_TRUE(blind.solved());
  ASSERT_EQ(blind.steps.front().block, "block_0") << "the blind plan must start under the top cube";
  const ExecutionResult knocked = ExecutePlan(TheSolver().model(), s, blind, motion::DefaultMotionConfig(), physical);
  EXPECT_FALSE(knocked.succeeded());
  // the fingers or the lifted cube meet the top cube: the first failure names it
  ASSERT_FALSE(knocked.problems.empty());
  EXPECT_TRUE(knocked.status() == "unplanned_contact" || knocked.status() == "neighbour_disturbed") << knocked.status();
  EXPECT_NE(knocked.problems.front().find("block_2"), std::string::npos) << knocked.problems.front();
}

// a cube leaning on its edge (as a fall could leave one against a wall or another cube): beyond
// max_grasp_tilt_rad it gets no grasp, and the solve fails saying which cube and why; a cube
// tilted less is grasped along its own axes
TEST(Solver, ACubeTiltedBeyondWhatThePadsCloseOnFailsTheSolveSayingWhy) {
  auto tilted = [](double tilt_rad) {
    scene::Box b = Cube(0, 0.45, -0.05);
    const double h = b.size_m.z() / 2.0;
    b.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitY()));
    b.p_WB.z() = h * (std::cos(tilt_rad) + std::sin(tilt_rad));  // its lowest edge on the floor
    return SceneWith({b, Cube(1, 0.55, 0.08)});
  };
  ASSERT_DOUBLE_EQ(TheSolver().config().max_grasp_tilt_rad, 0.3);
  const SolveResult steep = TheSolver().solve(tilted(0.45), 20.0);
  EXPECT_EQ(steep.status, Status::FAILED);
  ASSERT_EQ(steep.notes.size(), 1u);
  EXPECT_NE(steep.notes[0].find("block_0 is tilted 0.45 rad"), std::string::npos) << steep.notes[0];
  EXPECT_NE(steep.notes[0].find("max_grasp_tilt_rad"), std::string::npos) << steep.notes[0];
  EXPECT_EQ(ToJson(steep, false)["notes"], nlohmann::json(steep.notes));
  // within the bound: no note, and the grasp in the cube's frame tilts the hand with it
  const SolveResult mild = TheSolver().solve(tilted(0.1), 20.0);
  EXPECT_TRUE(mild.notes.empty());
  ASSERT_TRUE(mild.solved());
  for (const PlanStep& p : mild.steps) {
    if (p.action != "pick" || p.block != "block_0") continue;
    const Eigen::Vector3d tool_z_W = (p.X_WB * p.X_TB.inverse()).linear().col(2);
    EXPECT_NEAR(std::acos(-tool_z_W.z()), 0.1, 1e-6);
  }
}

TEST(Solver, SpreadOutFiveBlocksAreSolvedAndTheExecutedPlanLeavesThemOnThePlate) {
  const scene::Scene s = SpreadOut5();
  const SolveResult r = TheSolver().solve(s, 20.0, Algorithm::kAdaptive);
  ASSERT_EQ(r.status, Status::SOLVED) << StatsJson(r.stats).dump();
  ASSERT_EQ(r.steps.size(), 10u);
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig());
  for (const auto& p : e.problems) ADD_FAILURE() << p;
  EXPECT_EQ(e.collisions, 0);
  EXPECT_EQ(e.blocks_on_plate, 5);
}

// the counted budget decides where the solve stops, the same in every run; the clock plays no part
TEST(Solver, AWorkLimitEndsTheSolveAtTheSamePointWhateverTheClock) {
  const scene::Scene s = SpreadOut5();
  const SolveResult full = TheSolver().solve(s, 60.0, Algorithm::kAdaptive, 1e9);
  ASSERT_EQ(full.status, Status::SOLVED);
  EXPECT_FALSE(full.stats.work_capped);
  EXPECT_FALSE(full.stats.wall_capped);
  const double spent = full.stats.search_work + full.stats.sample_work;
  ASSERT_GT(spent, 10.0);
  // a budget that the first step (the first search) spends: TIMEOUT by work, twice at the same
  // iteration. (one step may add much work at once: the budget is checked between steps)
  const SolveResult a = TheSolver().solve(s, 60.0, Algorithm::kAdaptive, 1.0);
  const SolveResult b = TheSolver().solve(s, 60.0, Algorithm::kAdaptive, 1.0);
  EXPECT_EQ(a.status, Status::TIMEOUT);
  EXPECT_TRUE(a.stats.work_capped);
  EXPECT_FALSE(a.stats.wall_capped);
  EXPECT_LT(a.stats.search_work + a.stats.sample_work, spent);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.search_work, b.stats.search_work);
  EXPECT_EQ(a.stats.sample_work, b.stats.sample_work);
  // the budget the solve needs, exactly: it is reached only after the plan, so the plan stands
  EXPECT_EQ(TheSolver().solve(s, 60.0, Algorithm::kAdaptive, spent + 1.0).status, Status::SOLVED);
  // a wall clock that cannot be met is the other cap, flagged as the clock's
  const SolveResult w = TheSolver().solve(s, 1e-9, Algorithm::kAdaptive, 1e9);
  EXPECT_EQ(w.status, Status::TIMEOUT);
  EXPECT_TRUE(w.stats.wall_capped);
  EXPECT_FALSE(w.stats.work_capped);
  EXPECT_THROW(TheSolver().solve(s, 60.0, Algorithm::kAdaptive, -1.0), Error);
}

TEST(Solver, InterlockIsUnsolvableAndBecomesSolvableWithItsBlocksMovedApart) {
  const scene::Scene s = scene::GenerateInterlock(4, 3, scene::DefaultGeneratorConfig());
  const SolveResult r = TheSolver().solve(s, 10.0, Algorithm::kAdaptive);
  EXPECT_NE(r.status, Status::SOLVED);
  // every grasp of every cube fails its approach test against a neighbour: a proof, not a timeout
  EXPECT_EQ(r.status, Status::FAILED) << StatsJson(r.stats).dump();

  // the same lattice at twice the pitch (7 cm gaps)
  scene::Scene apart = s;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& b : s.blocks) centre += b.p_WB / 4.0;
  for (auto& b : apart.blocks) b.p_WB = centre + 2.0 * (b.p_WB - centre);
  const SolveResult r2 = TheSolver().solve(apart, 20.0, Algorithm::kAdaptive);
  ASSERT_EQ(r2.status, Status::SOLVED) << StatsJson(r2.stats).dump();
  const ExecutionResult e = ExecutePlan(TheSolver().model(), apart, r2, motion::DefaultMotionConfig());
  EXPECT_EQ(e.blocks_on_plate, 4);
  EXPECT_EQ(e.collisions, 0);
}

TEST(Solver, AnOrderOnlySolvableSceneIsSolvedInThatOrder) {
  // block_0 has block_1 1.2 cm off its +x face and block_2 1.2 cm off its +y face: no grasp of
  // block_0 fits until one of them is gone; both of them can be grasped across the other axis
  const scene::Scene s = SceneWith({Cube(0, 0.50, 0.0), Cube(1, 0.562, 0.0), Cube(2, 0.50, 0.062)});
  const SolveResult r = TheSolver().solve(s, 20.0, Algorithm::kAdaptive);
  ASSERT_EQ(r.status, Status::SOLVED) << StatsJson(r.stats).dump();
  std::vector<std::string> picks;
  for (const PlanStep& step : r.steps) {
    if (step.action == "pick") picks.push_back(step.block);
  }
  ASSERT_EQ(picks.size(), 3u);
  EXPECT_NE(picks[0], "block_0");
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig());
  EXPECT_EQ(e.blocks_on_plate, 3);
  EXPECT_EQ(e.collisions, 0);

  // with only block_1 in the way (block_2 far off) block_0 can go first: the order is not forced
  const scene::Scene free = SceneWith({Cube(0, 0.50, 0.0), Cube(1, 0.562, 0.0), Cube(2, 0.45, -0.12)});
  EXPECT_EQ(TheSolver().solve(free, 20.0, Algorithm::kAdaptive).status, Status::SOLVED);
}

TEST(Solver, PlansForRandomScenesExecuteWithoutCollisions) {
  const auto cfg = scene::DefaultGeneratorConfig();
  int solved = 0;
  for (std::uint64_t seed : {3u, 7u, 11u}) {
    const scene::Scene s = scene::GenerateUniform(5, seed, cfg);
    const SolveResult r = TheSolver().solve(s, 20.0, Algorithm::kAdaptive);
    ASSERT_NE(r.status, Status::TIMEOUT) << "seed " << seed;
    if (!r.solved()) continue;
    ++solved;
    const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig());
    for (const auto& p : e.problems) ADD_FAILURE() << "seed " << seed << ": " << p;
    EXPECT_EQ(e.blocks_on_plate, 5) << "seed " << seed;
  }
  // all three are solvable (docs/tamp.md): a solver that solves none would otherwise pass
  EXPECT_EQ(solved, 3);
}

TEST(Solver, ASceneWithoutBlocksIsSolvedByTheEmptyPlan) {
  const scene::Scene s = SceneWith({});
  for (Algorithm a : {Algorithm::kAdaptive, Algorithm::kIncremental}) {
    const SolveResult r = TheSolver().solve(s, 5.0, a);
    EXPECT_EQ(r.status, Status::SOLVED);
    EXPECT_TRUE(r.steps.empty());
  }
}

TEST(Solver, AdaptiveAndIncrementalAgreeOnRandomScenes) {
  // a small sample here (the 50-scene comparison is bench_tamp --agree 50, docs/benchmarks/tamp.md)
  const auto cfg = scene::DefaultGeneratorConfig();
  int solved = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const scene::Scene s = scene::GenerateUniform(3, seed, cfg);
    const SolveResult a = TheSolver().solve(s, 30.0, Algorithm::kAdaptive);
    const SolveResult i = TheSolver().solve(s, 30.0, Algorithm::kIncremental);
    ASSERT_NE(a.status, Status::TIMEOUT) << "seed " << seed;
    ASSERT_NE(i.status, Status::TIMEOUT) << "seed " << seed;
    EXPECT_EQ(a.solved(), i.solved()) << "seed " << seed;
    solved += a.solved();
  }
  EXPECT_GT(solved, 0);
  // and on an unsolvable one: a five-cube interlock (uniform 7 blocks seed 12, unsolvable with
  // centred grasps only, is solved since the grasp offsets)
  const scene::Scene s = scene::GenerateInterlock(5, 3, cfg);
  EXPECT_EQ(TheSolver().solve(s, 30.0, Algorithm::kAdaptive).status, Status::FAILED);
  EXPECT_EQ(TheSolver().solve(s, 30.0, Algorithm::kIncremental).status, Status::FAILED);
}

TEST(Solver, NegatedTestsGiveTheVerdictsOfThePositiveCFreeFacts) {
  // the planner sees failed collision tests instead of passed ones: the same answers
  TampConfig positive = DefaultTampConfig();
  positive.negate_tests = false;
  const Solver plain(TheSolver().model(), BinPickingFiles::LoadDefault(), positive, motion::DefaultMotionConfig());
  const auto cfg = scene::DefaultGeneratorConfig();
  const std::vector<scene::Scene> scenes = {scene::GenerateUniform(7, 12, cfg), scene::GenerateInterlock(4, 3, cfg),
                                            scene::GenerateUniform(5, 3, cfg), SpreadOut5()};
  int solved = 0;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const SolveResult a = TheSolver().solve(scenes[i], 30.0, Algorithm::kAdaptive);
    const SolveResult b = plain.solve(scenes[i], 30.0, Algorithm::kAdaptive);
    ASSERT_NE(a.status, Status::TIMEOUT) << "scene " << i;
    EXPECT_EQ(a.status, b.status) << "scene " << i;
    if (!a.solved()) continue;
    ++solved;
    const ExecutionResult e = ExecutePlan(TheSolver().model(), scenes[i], a, motion::DefaultMotionConfig());
    EXPECT_EQ(e.collisions, 0) << "scene " << i;
    EXPECT_TRUE(e.all_on_plate()) << "scene " << i;
  }
  // uniform 7 seed 12 (solvable only with a grasp offset), uniform 5 seed 3 and the spread-out
  // scene are solved; the interlock is not
  EXPECT_EQ(solved, 3);
}

TEST(Solver, SteppingExposesTheOptimisticPlanStreamPlanAndBindings) {
  auto session = TheSolver().start(SpreadOut5(), 20.0, Algorithm::kAdaptive);
  session->initialize();
  bool saw_plan = false, saw_streams = false;
  Status st = Status::IN_PROGRESS;
  while ((st = session->step()) == Status::IN_PROGRESS) {
    saw_plan |= !session->solver().optimistic_plan().empty();
    saw_streams |= !session->solver().stream_plan().empty();
  }
  EXPECT_EQ(st, Status::SOLVED);
  EXPECT_TRUE(saw_plan);
  EXPECT_TRUE(saw_streams);
  EXPECT_FALSE(session->result().pddl_plan.empty());
}

// a uniform 5-cube scene with its footprints in a 0.17 m square (check-verdicts' square for 5)
scene::Scene Dense5(unsigned long long seed) {
  auto cfg = scene::DefaultGeneratorConfig();
  cfg.centre_region_m = Eigen::Vector2d(0.17, 0.17);
  return scene::GenerateUniform(5, seed, cfg);
}

// the default solver's plan for s, which must execute with every cube on the plate
SolveResult SolvedAndExecuted(const scene::Scene& s) {
  const SolveResult r = TheSolver().solve(s, 20.0);
  EXPECT_EQ(r.status, Status::SOLVED) << StatsJson(r.stats).dump();
  if (r.status != Status::SOLVED) return r;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig());
  for (const auto& p : e.problems) ADD_FAILURE() << p;
  EXPECT_EQ(e.collisions, 0);
  EXPECT_EQ(e.blocks_on_plate, static_cast<int>(s.blocks.size()));
  return r;
}

TEST(Solver, ASceneSolvableOnlyWithAGraspOffsetIsSolved) {
  // seed 0 (check-verdicts found it: the old centred-only grasps gave FAILED, the reference
  // solved it)
  const scene::Scene s = Dense5(0);
  const SolveResult r = SolvedAndExecuted(s);
  ASSERT_EQ(r.status, Status::SOLVED);
  // some pick holds its cube off-centre (the tool's origin is not above the cube's centre)
  int off_centre = 0;
  for (const PlanStep& step : r.steps) off_centre += step.X_TB.inverse().translation().head<2>().norm() > 1e-6;
  EXPECT_GT(off_centre, 0);
  // and without the offsets the samplers are exhausted: the offsets are what solve it
  TampConfig centred = DefaultTampConfig();
  centred.grasp_offsets_m = {0.0};
  centred.grasp_yaw_offsets_rad = {0.0};
  const Solver old(TheSolver().model(), BinPickingFiles::LoadDefault(), centred, motion::DefaultMotionConfig());
  EXPECT_EQ(old.solve(s, 20.0).status, Status::FAILED);
}

// how far a grasp's hand is turned from the nearest multiple of 90 deg about the cube's z
double HandTurnRad(const PlanStep& step) {
  const Eigen::Vector3d x_B = step.X_TB.inverse().linear().col(0);
  const double yaw = std::atan2(x_B.y(), x_B.x());
  return std::abs(std::remainder(yaw, M_PI / 2.0));
}

TEST(Solver, ASceneSolvableOnlyWithATurnedHandIsSolved) {
  // seed 1042: check-verdicts found it (the default with offsets but no hand yaws said FAILED,
  // the reference solved it)
  const scene::Scene s = Dense5(1042);
  const SolveResult r = SolvedAndExecuted(s);
  ASSERT_EQ(r.status, Status::SOLVED);
  int turned = 0;
  for (const PlanStep& step : r.steps) turned += step.action == "pick" && HandTurnRad(step) > 0.05;
  EXPECT_GT(turned, 0);
  // without the hand yaws the samplers are exhausted
  TampConfig straight = DefaultTampConfig();
  straight.grasp_yaw_offsets_rad = {0.0};
  const Solver old(TheSolver().model(), BinPickingFiles::LoadDefault(), straight, motion::DefaultMotionConfig());
  EXPECT_EQ(old.solve(s, 20.0).status, Status::FAILED);
}

TEST(Solver, LeavingOutDominatedGraspsKeepsTheVerdictsAndSamplesLess) {
  // the turned-hand scene above, an interlock and a dense 7-cube scene: the same verdict with and
  // without the pruning (docs/tamp.md), and fewer stream calls with it where grasps beyond the
  // centred ones are asked for
  auto dense = scene::DefaultGeneratorConfig();
  dense.centre_region_m = Eigen::Vector2d(0.19, 0.19);
  const std::vector<scene::Scene> scenes = {Dense5(1042), scene::GenerateInterlock(5, 3, scene::DefaultGeneratorConfig()),
                                            scene::GenerateUniform(7, 1001, dense)};
  TampConfig all = DefaultTampConfig();
  ASSERT_TRUE(all.grasp_prune_dominated);
  all.grasp_prune_dominated = false;
  const Solver unpruned(TheSolver().model(), BinPickingFiles::LoadDefault(), all, motion::DefaultMotionConfig());
  const Status expected[] = {Status::SOLVED, Status::FAILED, Status::SOLVED};
  for (size_t i = 0; i < scenes.size(); ++i) {
    const SolveResult a = TheSolver().solve(scenes[i], 20.0), b = unpruned.solve(scenes[i], 20.0);
    EXPECT_EQ(a.status, expected[i]) << "scene " << i << " " << StatsJson(a.stats).dump();
    EXPECT_EQ(b.status, expected[i]) << "scene " << i << " " << StatsJson(b.stats).dump();
    EXPECT_LT(a.stats.stream_calls, b.stats.stream_calls) << "scene " << i;
  }
}

// the plan as far as execution sees it: actions, poses, grasps and every path sample
void ExpectSamePlan(const SolveResult& a, const SolveResult& b, const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.pddl_plan, b.pddl_plan) << what;
  EXPECT_EQ(a.stats.searches, b.stats.searches) << what;
  EXPECT_EQ(a.stats.stream_calls, b.stats.stream_calls) << what;
  ASSERT_EQ(a.steps.size(), b.steps.size()) << what;
  for (size_t i = 0; i < a.steps.size(); ++i) {
    const PlanStep &x = a.steps[i], &y = b.steps[i];
    EXPECT_TRUE(x.X_WB.isApprox(y.X_WB, 0.0) && x.X_TB.isApprox(y.X_TB, 0.0)) << what << " step " << i;
    auto same = [](const std::vector<Eigen::VectorXd>& p, const std::vector<Eigen::VectorXd>& q) {
      if (p.size() != q.size()) return false;
      for (size_t k = 0; k < p.size(); ++k) {
        if (p[k] != q[k]) return false;
      }
      return true;
    };
    EXPECT_TRUE(same(x.to, y.to) && same(x.approach, y.approach) && same(x.back, y.back)) << what << " step " << i;
  }
}

TEST(Solver, TheSameSceneGivesTheSameVerdictAndPlanWithTheOtherCoreBusy) {
  // the reference configuration runs ompl (around the cubes too) on a dense scene: its stopping
  // rule is a budget of validity checks, and the search/sample split weighs work, not time
  const Solver reference(TheSolver().model(), BinPickingFiles::LoadDefault(), ReferenceTampConfig(),
                         motion::DefaultMotionConfig());
  auto cfg = scene::DefaultGeneratorConfig();
  cfg.centre_region_m = Eigen::Vector2d(0.17, 0.17);
  const std::vector<std::pair<const Solver*, scene::Scene>> cases = {
      {&TheSolver(), SpreadOut5()},
      {&TheSolver(), scene::GenerateUniform(5, 0, cfg)},
      {&TheSolver(), scene::GenerateInterlock(5, 3, scene::DefaultGeneratorConfig())},
      {&reference, scene::GenerateUniform(5, 0, cfg)}};
  std::vector<SolveResult> quiet;
  for (const auto& [solver, s] : cases) quiet.push_back(solver->solve(s, 60.0));
  std::atomic<bool> stop{false};
  std::atomic<long long> spins{0};
  std::thread busy([&] {
    while (!stop.load(std::memory_order_relaxed)) spins.fetch_add(1, std::memory_order_relaxed);
  });
  std::vector<SolveResult> loaded;
  for (const auto& [solver, s] : cases) loaded.push_back(solver->solve(s, 60.0));
  stop = true;
  busy.join();
  EXPECT_GT(spins.load(), 0);
  // the verdicts themselves (uniform 5 seed 0 in a 0.17 m square needs a grasp offset, below)
  const std::vector<Status> expected = {Status::SOLVED, Status::SOLVED, Status::FAILED, Status::SOLVED};
  for (size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(quiet[i].status, expected[i]) << "case " << i;
    ExpectSamePlan(quiet[i], loaded[i], "case " + std::to_string(i));
  }
}

}  // namespace
}  // namespace pushtamp::tamp
