#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"

namespace pushtamp::ui {

// one action of a tamp plan as the plan panel lists it
struct PlanAction {
  std::string name;                    // e.g. "pick"
  std::vector<std::string> arguments;  // e.g. {"block_2", "g0", "q3"}
  bool has_grasp = false;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  // gripper pose at the grasp
  bool has_pose = false;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // the object's placed pose
  std::string object;
  std::vector<Eigen::VectorXd> trajectory;  // full robot positions, in order
  // the object rides in the hand (X_TB: the object in the tool frame) from trajectory index
  // attach_index on (a pick), or until detach_index (a place, which then leaves it at X_WO); -1 = never
  int attach_index = -1, detach_index = -1;
  Eigen::Isometry3d X_TB = Eigen::Isometry3d::Identity();
};

struct Plan {
  std::vector<PlanAction> actions;
  std::string summary;
};

// a plan as physics ran it (engine/execute's trace, the studio's own copy): what the 3d view
// plays once the plan was executed, instead of the planned trajectory with its cube attached
struct ExecutedRun {
  struct Frame {
    double t_s = 0.0;                     // simulated time
    Eigen::VectorXd q;                    // the robot's measured full positions (fingers too)
    std::vector<Eigen::Isometry3d> X_WB;  // every body of `bodies`, in order
    int phase = -1;                       // index into phases
    int action = -1;                      // the plan action running (-1: none, the settle)
  };
  double rate_hz = 0.0;
  std::vector<std::string> bodies;  // the cubes, then the walls
  std::vector<std::string> phases;  // "pick block_1 grasp", ...
  std::vector<Frame> frames;
  std::string status;        // "success", a failure's name (e.g. "unplanned_contact"), "not_on_plate"
  std::string failure;       // "" or e.g. "unplanned_contact in place block_3 lower at 12.4 s"
  std::string failure_what;  // the failure as the engine words it (which bodies, how far)
  int failure_frame = -1;    // the first frame at or after the failure
  scene::Scene scene_after;  // the scene the execution read back (its last frame)
  // "" for none
  const std::string& PhaseOf(int frame) const;
  // the scene with every traced body where the frame has it
  scene::Scene SceneAt(const scene::Scene& scene, int frame) const;
};

// the studio's view of the tamp solver; the adapter is compiled in once engine/tamp exists
// a solve is stepped (Start, then Step until it returns true, then Result) so the ui keeps
// drawing while the solver works
class PlanBackend {
 public:
  virtual ~PlanBackend() = default;
  virtual bool available() const = 0;
  virtual std::string status() const = 0;
  // throws pushtamp::Error when unavailable
  virtual void Start(const scene::Scene& scene) = 0;
  // one step of the solver; true once it has finished (solved or not)
  virtual bool Step() = 0;
  // the finished solve; a plan with no actions = no solution found (summary says why)
  virtual Plan Result() = 0;
  // one line on how far the running solve got
  virtual std::string Progress() const = 0;
  // the running solve's optimistic plan, stream plan and last bindings (empty when the solver
  // has none); called between steps, on the thread that steps
  virtual void Introspect(std::vector<std::string>* optimistic_plan, std::vector<std::string>* stream_plan,
                          std::vector<std::string>* bindings) const {
    optimistic_plan->clear();
    stream_plan->clear();
    bindings->clear();
  }
  // the solver's own time limit, seconds
  virtual double time_limit_s() const = 0;

  // Start, Step until done, Result
  Plan Solve(const scene::Scene& scene) {
    Start(scene);
    while (!Step()) {
    }
    return Result();
  }
};

// engine/tamp's solver when built in (PUSHTAMP_UI_HAVE_TAMP), else one that says it is not available
std::unique_ptr<PlanBackend> MakePlanBackend(const robot::RobotModel& robot);
using PlanBackendFactory = std::function<std::unique_ptr<PlanBackend>(const robot::RobotModel& robot)>;

}  // namespace pushtamp::ui
