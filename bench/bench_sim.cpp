// bullet step time with 8 blocks, with and without the robot's kinematic links
#include <benchmark/benchmark.h>

#include "engine/robot/robot_model.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/world.h"

namespace {

using namespace pushtamp;

void BM_StepEightBlocks(benchmark::State& state) {
  const bool with_robot = state.range(0) != 0;
  const robot::RobotModel m = robot::RobotModel::LoadDefault();
  const scene::Scene s = scene::GenerateInterlock(8, 1, scene::DefaultGeneratorConfig());
  sim::World world(s, with_robot ? &m.tree : nullptr);
  if (with_robot) {
    world.SetRobotPositions(m.FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), 0.02));
  }
  for (auto _ : state) world.Step(1);
  state.SetLabel(with_robot ? "with robot links" : "blocks and walls only");
}
BENCHMARK(BM_StepEightBlocks)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// a 2 s push-length simulation (480 steps at 240 Hz) of 8 blocks
void BM_TwoSecondsEightBlocks(benchmark::State& state) {
  const scene::Scene s = scene::GenerateInterlock(8, 1, scene::DefaultGeneratorConfig());
  for (auto _ : state) {
    sim::World world(s, nullptr);
    world.Step(480);
  }
}
BENCHMARK(BM_TwoSecondsEightBlocks)->Unit(benchmark::kMillisecond);

void BM_RobotCollisionQuery(benchmark::State& state) {
  const robot::RobotModel m = robot::RobotModel::LoadDefault();
  const scene::Scene s = scene::GenerateInterlock(8, 1, scene::DefaultGeneratorConfig());
  sim::World world(s, &m.tree);
  const Eigen::VectorXd q = m.FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), 0.02);
  for (auto _ : state) benchmark::DoNotOptimize(world.RobotContactsAt(q).size());
}
BENCHMARK(BM_RobotCollisionQuery)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
