#include "engine/tamp/solver.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::tamp {
namespace {

const Solver& TheSolver() {
  static const Solver s;
  return s;
}

scene::Box Cube(int i, double x, double y, double yaw = 0.0) {
  const auto cfg = scene::DefaultGeneratorConfig();
  scene::Box b;
  b.name = "block_" + std::to_string(i);
  b.size_m = Eigen::Vector3d::Constant(cfg.block_edge_m);
  b.mass_kg = cfg.block_mass_kg;
  b.friction = cfg.block_friction;
  b.p_WB = Eigen::Vector3d(x, y, cfg.block_edge_m / 2.0);
  b.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return b;
}

scene::Scene SceneWith(const std::vector<scene::Box>& blocks) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  s.blocks = blocks;
  return s;
}

scene::Scene SpreadOut5() {
  return SceneWith({Cube(0, 0.44, -0.10), Cube(1, 0.56, -0.10), Cube(2, 0.44, 0.10), Cube(3, 0.56, 0.10),
                    Cube(4, 0.50, 0.0, 0.4)});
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

TEST(Solver, DevTrace) {
  const char* n_env = std::getenv("TAMP_DEV_N");
  if (!n_env) GTEST_SKIP();
  scene::Scene s = SpreadOut5();
  s.blocks.resize(std::atoi(n_env));
  const SolveResult r = TheSolver().solve(s, 5.0, Algorithm::kAdaptive);
  std::cerr << ToJson(r, false).dump(1) << "\n";
  if (r.solved()) {
    const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig());
    std::cerr << "on plate " << e.blocks_on_plate << " collisions " << e.collisions << "\n";
    for (const auto& p : e.problems) std::cerr << p << "\n";
  }
}

}  // namespace
}  // namespace pushtamp::tamp
