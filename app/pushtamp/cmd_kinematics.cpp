// pushtamp fk / ik: forward and inverse kinematics of the robot
#include <cmath>
#include <cstdio>
#include <numeric>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/robot_model.h"

namespace pushtamp::app {

namespace {

std::vector<double> Numbers(const std::vector<std::string>& tokens, const std::string& what, size_t n) {
  const std::string joined = std::accumulate(tokens.begin(), tokens.end(), std::string(),
                                             [](const std::string& a, const std::string& b) { return a + " " + b; });
  std::vector<double> values = ParseNumberList(joined, what);
  if (values.size() != n) {
    throw Error(what + ": expected " + std::to_string(n) + " numbers, got " + std::to_string(values.size()));
  }
  return values;
}

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation(), rpy = RpyFromRotation(X.linear());
  const Eigen::Vector3d z = X.linear().col(2);
  return {{"p_m", {p.x(), p.y(), p.z()}}, {"rpy_rad", {rpy.x(), rpy.y(), rpy.z()}}, {"z_axis", {z.x(), z.y(), z.z()}}};
}

void PrintPose(const char* label, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d p = X.translation(), rpy = RpyFromRotation(X.linear()), z = X.linear().col(2);
  std::printf("%s: p = (%.5f, %.5f, %.5f) m  rpy = (%.4f, %.4f, %.4f) rad  z axis = (%.3f, %.3f, %.3f)\n", label,
              p.x(), p.y(), p.z(), rpy.x(), rpy.y(), rpy.z(), z.x(), z.y(), z.z());
}

struct FkArgs {
  std::vector<std::string> q;
  double finger_m = 0.02;
  std::string link;
  bool json = false;
};

void RunFk(const FkArgs& a) {
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const std::vector<double> q = Numbers(a.q, "--q", model.arm.size());
  const Eigen::VectorXd q_full =
      model.FullPositions(Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<int>(q.size())), a.finger_m);
  const std::vector<Eigen::Isometry3d> X_WL = model.tree.LinkPoses(q_full);
  const int link = a.link.empty() ? model.tool : model.tree.LinkIndex(a.link);
  nlohmann::json links = nlohmann::json::object();
  for (size_t i = 0; i < X_WL.size(); ++i) links[model.tree.links()[i].name] = PoseJson(X_WL[i]);
  const nlohmann::json result = {{"link", model.tree.links()[link].name}, {"pose", PoseJson(X_WL[link])}, {"links", links}};
  PrintResult(a.json, result, [&] { PrintPose(model.tree.links()[link].name.c_str(), X_WL[link]); });
}

struct IkArgs {
  std::vector<std::string> pose;
  std::vector<std::string> q_seed;
  unsigned long long seed = 0;
  bool json = false;
};

void RunIk(const IkArgs& a) {
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const std::vector<double> v = Numbers(a.pose, "--pose", 6);
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  X_WT.linear() = RotationFromRpy(Eigen::Vector3d(v[3], v[4], v[5]));
  Eigen::VectorXd q_seed = model.FullPositions(Eigen::VectorXd::Zero(static_cast<int>(model.arm.size())), 0.0);
  if (!a.q_seed.empty()) {
    const std::vector<double> s = Numbers(a.q_seed, "--q-seed", model.arm.size());
    q_seed = model.FullPositions(Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<int>(s.size())), 0.0);
  } else {
    // a neutral arm configuration: mid-range joints, elbow bent
    q_seed = model.FullPositions(model.ArmPositions(model.tree.MidConfiguration()), 0.0);
  }
  const robot::InverseKinematics ik(model.tree, model.base_link, model.tool_link);
  robot::IkOptions options;
  options.seed = a.seed;
  const robot::IkResult r = ik.Solve(X_WT, q_seed, options);
  const Eigen::VectorXd q_arm = model.ArmPositions(r.q);
  const nlohmann::json result = {{"success", r.success},
                                 {"q_rad", std::vector<double>(q_arm.data(), q_arm.data() + q_arm.size())},
                                 {"position_error_m", r.position_error_m},
                                 {"rotation_error_rad", r.rotation_error_rad},
                                 {"attempts", r.attempts},
                                 {"iterations", r.iterations}};
  PrintResult(a.json, result, [&] {
    std::printf("%s after %d attempt(s), %d iterations\nq =", r.success ? "solved" : "FAILED", r.attempts, r.iterations);
    for (int i = 0; i < q_arm.size(); ++i) std::printf(" %.5f", q_arm[i]);
    std::printf("\nposition error %.2e m, rotation error %.2e rad\n", r.position_error_m, r.rotation_error_rad);
  });
  if (!r.success) throw ExitStatus{1};
}

}  // namespace

void RegisterKinematicsCommands(CLI::App& app) {
  auto fk = std::make_shared<FkArgs>();
  CLI::App* fk_cmd = app.add_subcommand("fk", "forward kinematics: tool (or --link) pose for arm joints --q");
  fk_cmd->add_option("--q", fk->q, "7 arm joint angles, rad (\"0,0,0,-0.5,0,0.5,0\" or separate values)")
      ->required()
      ->expected(1, 7)
      ->allow_extra_args(false);
  fk_cmd->add_option("--finger", fk->finger_m, "finger opening each side, m");
  fk_cmd->add_option("--link", fk->link, "report this link instead of the tool");
  fk_cmd->add_flag("--json", fk->json, "print the result as one json object (all links included)");
  fk_cmd->callback([fk] { RunFk(*fk); });

  auto ik = std::make_shared<IkArgs>();
  CLI::App* ik_cmd = app.add_subcommand("ik", "inverse kinematics: arm joints for a tool pose; exits 1 if none found");
  ik_cmd->add_option("--pose", ik->pose, "x y z roll pitch yaw (m, rad), e.g. \"0.5,0,0.1,3.14159,0,0\"")
      ->required()
      ->expected(1, 6);
  ik_cmd->add_option("--q-seed", ik->q_seed, "7 arm joint angles to start from");
  ik_cmd->add_option("--seed", ik->seed, "random seed for restarts");
  ik_cmd->add_flag("--json", ik->json, "print the result as one json object");
  ik_cmd->callback([ik] { RunIk(*ik); });
}

}  // namespace pushtamp::app
