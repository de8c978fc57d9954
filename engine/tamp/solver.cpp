#include "engine/tamp/solver.h"

#include <cmath>
#include <cstdio>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/pddl/parser.h"

namespace pushtamp::tamp {

BinPickingFiles BinPickingFiles::Load(const std::filesystem::path& domain_file, const std::filesystem::path& stream_file) {
  BinPickingFiles f;
  f.domain = pddl::ParseDomainFile(domain_file);
  f.streams = ParseStreamFile(stream_file);
  CheckStreams(f.streams, f.domain);
  return f;
}

BinPickingFiles BinPickingFiles::LoadDefault() {
  return Load(AssetPath("pddl/bin_picking/domain.pddl"), AssetPath("pddl/bin_picking/stream.pddl"));
}

SolveSession::SolveSession(const robot::RobotModel& model, const BinPickingFiles& files, const TampConfig& config,
                           const motion::MotionConfig& motion, const scene::Scene& scene, Algorithm algorithm,
                           double time_limit_s, double work_limit)
    : streams_(model, scene, config, motion), registry_(streams_.Registry()), algorithm_(algorithm),
      time_limit_s_(time_limit_s) {
  if (!(work_limit >= 0.0)) throw Error("tamp: the work limit must be >= 0 (0: none)");
  AlgorithmOptions options = MakeAlgorithmOptions(config, algorithm, time_limit_s);
  options.work_limit = work_limit;
  solver_ = std::make_unique<StreamSolver>(files.domain, files.streams, registry_, streams_.Problem(), options);
}

Status SolveSession::initialize() {
  const auto now = std::chrono::steady_clock::now();
  if (time_limit_s_ > 0) {
    streams_.set_deadline(now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(time_limit_s_)));
  }
  return solver_->initialize();
}

SolveResult SolveSession::result() const {
  SolveResult r;
  r.status = solver_->status();
  r.stats = solver_->statistics();
  r.algorithm = algorithm_;
  r.home = streams_.home();
  r.notes = streams_.notes();
  if (r.status != Status::SOLVED) return r;
  auto value = [&](int id) -> const Value& {
    const ValuePtr& v = solver_->object(id).value;
    if (!v) throw Error("tamp: plan object '" + solver_->object(id).name + "' has no value");
    return *v;
  };
  for (const GAction& a : solver_->plan()) {
    r.pddl_plan.push_back(solver_->FormatAction(a));
    if (a.action != "pick" && a.action != "place") continue;
    PlanStep s;
    s.action = a.action;
    s.block = value(a.args[0]).name;
    s.X_WB = value(a.args[1]).X;
    s.X_TB = value(a.args[2]).X;
    s.finger_m = value(a.args[2]).finger_m;
    s.q_above = value(a.args[3]).q;
    s.approach = value(a.args[4]).path;
    if (a.action == "pick") s.lift = value(a.args[4]).lift;
    s.to = value(a.args[5]).path;
    s.back = value(a.args[6]).path;
    r.steps.push_back(std::move(s));
  }
  return r;
}

Solver::Solver()
    : owned_model_(std::make_shared<const robot::RobotModel>(robot::RobotModel::LoadDefault())),
      model_(owned_model_.get()),
      files_(BinPickingFiles::LoadDefault()),
      config_(DefaultTampConfig()),
      motion_(motion::DefaultMotionConfig()) {}

Solver::Solver(const robot::RobotModel& model, BinPickingFiles files, TampConfig config, motion::MotionConfig motion)
    : model_(&model), files_(std::move(files)), config_(std::move(config)), motion_(std::move(motion)) {}

std::unique_ptr<SolveSession> Solver::start(const scene::Scene& scene, double time_limit_s, Algorithm algorithm,
                                            double work_limit) const {
  return std::make_unique<SolveSession>(*model_, files_, config_, motion_, scene, algorithm, time_limit_s, work_limit);
}

SolveResult Solver::solve(const scene::Scene& scene, double time_limit_s, Algorithm algorithm, double work_limit) const {
  const auto t0 = std::chrono::steady_clock::now();
  auto session = start(scene, time_limit_s, algorithm, work_limit);
  session->initialize();
  while (session->step() == Status::IN_PROGRESS) {
  }
  SolveResult r = session->result();
  r.stats.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return {{"p_m", {X.translation().x(), X.translation().y(), X.translation().z()}}, {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json QJson(const Eigen::VectorXd& q) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < q.size(); ++i) a.push_back(q[i]);
  return a;
}

nlohmann::json PathJson(const std::vector<Eigen::VectorXd>& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& q : p) a.push_back(QJson(q));
  return a;
}

}  // namespace

nlohmann::json StatsJson(const Statistics& s) {
  nlohmann::json by = nlohmann::json::object();
  for (const auto& [k, v] : s.calls_by_stream) by[k] = v;
  return {{"iterations", s.iterations},       {"searches", s.searches},
          {"failed_searches", s.failed_searches}, {"skeletons", s.skeletons},
          {"bindings_processed", s.bindings_processed}, {"stream_calls", s.stream_calls},
          {"calls_by_stream", by},            {"complexity_limit", s.complexity_limit},
          {"instances", s.instances},         {"real_facts", s.real_facts},
          {"last_problem_facts", s.last_problem_facts}, {"search_s", s.search_s},
          {"sample_s", s.sample_s},           {"total_s", s.total_s},
          {"search_work", s.search_work},     {"sample_work", s.sample_work},
          {"work_capped", s.work_capped},     {"wall_capped", s.wall_capped}};
}

std::vector<Eigen::VectorXd> LiftPath(const PlanStep& step) {
  if (step.action == "pick" && !step.lift.empty()) return step.lift;
  return {step.approach.rbegin(), step.approach.rend()};
}

nlohmann::json ToJson(const SolveResult& r, bool with_paths) {
  nlohmann::json steps = nlohmann::json::array();
  for (const PlanStep& s : r.steps) {
    nlohmann::json j = {{"action", s.action}, {"block", s.block}, {"pose", PoseJson(s.X_WB)},
                        {"grasp_X_TB", PoseJson(s.X_TB)}, {"finger_m", s.finger_m}, {"q_above", QJson(s.q_above)}};
    if (with_paths) {
      j["to"] = PathJson(s.to);
      j["approach"] = PathJson(s.approach);
      if (!s.lift.empty()) j["lift"] = PathJson(s.lift);
      j["back"] = PathJson(s.back);
    }
    steps.push_back(std::move(j));
  }
  return {{"status", ToString(r.status)}, {"solved", r.solved()}, {"algorithm", ToString(r.algorithm)},
          {"pddl_plan", r.pddl_plan},      {"steps", steps},        {"home", QJson(r.home)},
          {"stats", StatsJson(r.stats)},   {"notes", r.notes}};
}

}  // namespace pushtamp::tamp
