#include "engine/execute/trace.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/world.h"

namespace pushtamp::execute {
namespace {

// the default generator's scene with its cubes falling from 2 cm up, no robot
scene::Scene Falling() {
  scene::Scene s = scene::Generate("uniform", 2, 0, scene::DefaultGeneratorConfig());
  for (scene::Box& b : s.blocks) b.p_WB.z() += 0.02;
  return s;
}

// frames on the grid of periods, phases named once each, the cubes' poses as bullet has them
TEST(TraceRecorder, SamplesOnTheGridOfPeriodsAndNamesEachPhaseOnce) {
  const scene::Scene s = Falling();
  sim::World world(s, nullptr);
  TraceRecorder recorder(60.0, s);
  recorder.Sample(world, "fall", 0);
  for (int k = 0; k < 40; ++k) {
    world.Step(1);
    recorder.Sample(world, k < 20 ? "fall" : "rest", k < 20 ? 0 : 1);
  }
  const ExecutionTrace t = recorder.Finish(world, {});
  // 0, 1/60, ... 10/60 (40 steps of 1/240 s): 11 frames, the last at the world's time
  ASSERT_EQ(t.frames.size(), 11u);
  for (size_t i = 0; i < t.frames.size(); ++i) EXPECT_NEAR(t.frames[i].t_s, i / 60.0, 1e-9) << i;
  EXPECT_NEAR(t.frames.back().t_s, world.time_s(), 1e-9);
  ASSERT_EQ(t.phases, (std::vector<std::string>{"fall", "rest"}));
  EXPECT_EQ(t.PhaseOf(t.frames[2]), "fall");
  EXPECT_EQ(t.frames[2].action, 0);
  EXPECT_EQ(t.PhaseOf(t.frames.back()), "rest");
  EXPECT_EQ(t.frames.back().action, 1);
  // the cubes, then the walls, each where the world has it
  ASSERT_EQ(t.bodies.size(), s.blocks.size() + s.walls.size());
  EXPECT_EQ(t.BodyIndex(s.blocks[1].name), 1);
  EXPECT_EQ(t.BodyIndex(s.walls[0].name), static_cast<int>(s.blocks.size()));
  EXPECT_EQ(t.BodyIndex("nothing"), -1);
  const int cube = t.BodyIndex(s.blocks[0].name);
  EXPECT_LT(t.frames.back().X_WB[cube].translation().z(), t.frames.front().X_WB[cube].translation().z() - 0.005);
  EXPECT_TRUE(t.frames.back().X_WB[cube].isApprox(world.BodyPose(s.blocks[0].name), 1e-12));
  EXPECT_EQ(t.FrameAt(0.0), 0);
  EXPECT_EQ(t.FrameAt(2.5 / 60.0), 2);
  EXPECT_EQ(t.FrameAt(100.0), 10);
  EXPECT_FALSE(t.failure_t_s.has_value());
  EXPECT_EQ(t.failure_frame, -1);
}

// a failure between two periods gets a frame of its own; the run's end one more
TEST(TraceRecorder, AFailureBetweenPeriodsHasItsOwnFrame) {
  const scene::Scene s = Falling();
  sim::World world(s, nullptr);
  TraceRecorder recorder(30.0, s);
  recorder.Sample(world, "a", 0);
  for (int k = 0; k < 13; ++k) {
    world.Step(1);
    recorder.Sample(world, "a", 0);
  }
  const FailureEvent failure{Failure::kSlip, "a: slid", world.time_s()};  // 13/240 s, off the 1/30 s grid
  recorder.SampleNow(world, "a", 0);
  recorder.SampleNow(world, "a", 0);  // once
  world.Step(1);
  recorder.Sample(world, "settle", -1);
  const ExecutionTrace t = recorder.Finish(world, {failure});
  // 0, 8/240, the failure at 13/240, the end at 14/240
  ASSERT_EQ(t.frames.size(), 4u);
  ASSERT_TRUE(t.failure_t_s.has_value());
  EXPECT_EQ(*t.failure_t_s, failure.t_s);
  EXPECT_EQ(t.failure_frame, 2);
  EXPECT_NEAR(t.frames[2].t_s, 13.0 / 240.0, 1e-9);
  EXPECT_NEAR(t.frames[3].t_s, 14.0 / 240.0, 1e-9);
  EXPECT_EQ(t.PhaseOf(t.frames[3]), "a");  // the end frame keeps the last sampled phase
  EXPECT_THROW(TraceRecorder(0.0, s), Error);
}

}  // namespace
}  // namespace pushtamp::execute
