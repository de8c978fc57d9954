#pragma once

// one push judged as the paper's reward (eqs. 1-3, 7): execute it in bullet, check validity,
// and ask the tamp solver whether the scene it leaves is solvable within tau_work
#include <memory>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/motion/motion_config.h"
#include "engine/perception/observer.h"
#include "engine/push/push_config.h"
#include "engine/push/push_executor.h"
#include "engine/pusher/push_env_config.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "engine/tamp/solver.h"

namespace pushtamp::render {
class EglContext;
}

namespace pushtamp::pusher {

// what one push did and earned
struct PushOutcome {
  push::PushResult push;
  bool solver_called = false;     // only after a valid push
  tamp::SolveResult solve;        // the solver's result on the scene after a valid push
  bool solvable = false;          // the solver solved the scene after the push
  float reward = 0.0F;            // r_v + r_s
};

// how many solves of this process's oracles hit the wall-clock cap (tau_s): each is a reward the
// clock decided. training and evaluation report it; 0 means every reward was load-independent
long long WallCappedSolves();
// how many spent tau_work (not solvable within the budget: a counted, load-independent verdict)
long long WorkCappedSolves();

// owns its own headless gl context (made current only inside each call, so the oracle can move
// between threads, one at a time), an observer, a push executor and a solver.
class PushOracle {
 public:
  PushOracle(std::shared_ptr<const robot::RobotModel> model, const push::PushConfig& push,
             const motion::MotionConfig& motion, const perception::ObservationConfig& observation,
             const tamp::Solver& solver, RewardConfig reward);
  ~PushOracle();
  PushOracle(const PushOracle&) = delete;
  PushOracle& operator=(const PushOracle&) = delete;

  // the robot's home: the scene's start configuration (every push starts and ends there)
  Eigen::VectorXd Home(const scene::Scene& scene) const;
  perception::Observation Observe(const scene::Scene& scene);
  // the perspective overview of the whole scene, bin and plate (CV_8UC3, rgb)
  cv::Mat View(const scene::Scene& scene);
  // the depth camera's render of a scene (rgb, depth, body ids: what pushtamp render writes)
  render::Frame CameraFrame(const scene::Scene& scene);
  tamp::SolveResult Solve(const scene::Scene& scene) const;
  // the push from home, executed and judged valid or not, without asking the solver
  push::PushResult Execute(const scene::Scene& scene, const push::PushAction& action,
                           const perception::Observation* before = nullptr);
  // the push from home and its reward: Execute, then the solver after a valid push.
  // `before` may pass the observation of `scene`
  PushOutcome Push(const scene::Scene& scene, const push::PushAction& action,
                   const perception::Observation* before = nullptr);

  const RewardConfig& reward() const { return reward_; }
  const push::PushConfig& push_config() const { return executor_->config(); }
  const robot::RobotModel& model() const { return *model_; }
  const perception::ObservationConfig& observation_config() const { return observer_->config(); }
  const tamp::Solver& solver() const { return solver_; }
  const motion::MotionConfig& motion() const { return motion_; }

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  std::unique_ptr<render::EglContext> context_;
  std::unique_ptr<perception::Observer> observer_;
  std::unique_ptr<push::PushExecutor> executor_;
  const tamp::Solver& solver_;
  motion::MotionConfig motion_;
  RewardConfig reward_;
};

// the object image as the policy's input: 1 x rows x cols floats, 0 or 1
void ObjectsToFloats(const cv::Mat& objects, float* out);

}  // namespace pushtamp::pusher
