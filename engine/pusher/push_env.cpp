#include "engine/pusher/push_env.h"

#include <set>
#include <sstream>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/rl/config.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/dropped_scene.h"

namespace pushtamp::pusher {

namespace {

// a start scene is drawn at most this many times over before the dataset counts as all solvable
constexpr int kMaxStartDraws = 1000;

std::string ConfigOr(const std::string& path, const char* asset) {
  return path.empty() ? AssetPath(asset).string() : path;
}

}  // namespace

std::shared_ptr<const PushEnvShared> PushEnvShared::Load(const PushEnvConfig& config) {
  auto s = std::make_shared<PushEnvShared>();
  s->config = config;
  s->config.starts = EffectiveStarts(config);
  s->model = std::make_shared<const robot::RobotModel>(robot::RobotModel::LoadDefault());
  s->generator = scene::DefaultGeneratorConfig();
  // every dataset source's scenes in one list (two sources may not share a scene), with each
  // source's range in it
  std::vector<std::string> files;
  for (const StartSource& source : s->config.starts) files.insert(files.end(), source.datasets.begin(), source.datasets.end());
  if (!files.empty()) s->scenes = LoadSceneDatasets(files);
  std::vector<std::pair<size_t, size_t>> ranges;
  size_t next = 0;
  for (const StartSource& source : s->config.starts) {
    const size_t first = next;
    for (const std::string& file : source.datasets) {
      while (next < s->scenes.size() && s->scenes[next].source.rfind(file + ":", 0) == 0) ++next;
    }
    ranges.emplace_back(first, next);
    scene::GeneratorConfig g = s->generator;
    if (source.region_m > 0) g.centre_region_m = {source.region_m, source.region_m};
    s->source_generators.push_back(g);
  }
  s->sampler = std::make_shared<const StartSampler>(s->config.starts, ranges);
  s->push = push::LoadPushConfig(ConfigOr(config.push_config, "config/push.json"));
  s->motion = motion::LoadMotionConfig(ConfigOr(config.motion_config, "config/motion.json"));
  s->observation = perception::LoadObservationConfig(ConfigOr(config.camera_config, "config/camera.json"));
  s->tamp = tamp::LoadTampConfig(ConfigOr(config.tamp_config, "config/tamp.json"));
  s->files = std::make_shared<const tamp::BinPickingFiles>(tamp::BinPickingFiles::LoadDefault());
  // the policy sees a 1 x rows x cols image of the push grid's bin
  return s;
}

PushEnv::PushEnv(std::shared_ptr<const PushEnvShared> shared)
    : shared_(std::move(shared)), solver_(*shared_->model, *shared_->files, shared_->tamp, shared_->motion) {
  oracle_ = std::make_unique<PushOracle>(shared_->model, shared_->push, shared_->motion, shared_->observation, solver_,
                                         shared_->config.reward);
  // until the first reset: the first dataset scene, or the first generator's empty bin (a generator
  // may not be able to make every seed's scene)
  set_scene(!shared_->scenes.empty() ? shared_->scenes.front().scene : scene::EmptyScene(shared_->source_generators.front()));
}

PushEnv::~PushEnv() = default;

rl::ObsSpec PushEnv::obs_spec() const {
  return {{1, shared_->observation.rows, shared_->observation.cols}};
}

rl::ActionSpec PushEnv::action_spec() const {
  const push::PushGrid& g = shared_->push.grid;
  return {{g.cells_x, g.cells_y, g.cells_x, g.cells_y}};
}

void PushEnv::seed(uint64_t seed) {
  rng_.seed(seed);
  reset();
}

void PushEnv::set_scene(const scene::Scene& scene) {
  scene_ = scene;
  observation_ = oracle_->Observe(scene_);
}

scene::Scene PushEnv::DrawStart(const DatasetScene** from, int* source) {
  const StartDraw d = shared_->sampler->Draw(rng_, progress_);
  *source = d.source;
  const StartSource& s = shared_->config.starts[static_cast<size_t>(d.source)];
  if (s.generator.empty()) {
    *from = &shared_->scenes[d.scene];
    generated_seed_ = -1;
    return (*from)->scene;
  }
  // a drawn seed, so a seeded env makes the same starts
  *from = nullptr;
  generated_seed_ = static_cast<int64_t>(d.seed);
  return sim::GenerateScene(s.generator, d.blocks, d.seed, shared_->source_generators[static_cast<size_t>(d.source)]);
}

std::optional<scene::Scene> PushEnv::TryDrawStart(const DatasetScene** from, int* source) {
  try {
    return DrawStart(from, source);
  } catch (const Error& e) {
    // a generator that cannot place its cubes for a drawn seed (the cluster generator gives up after
    // 200 attempts for some seeds): that draw makes no start, the next one is drawn
    if (*source < 0 || shared_->config.starts[static_cast<size_t>(*source)].generator.empty()) throw;
    ++unplaceable_starts_;
    last_unplaceable_ = e.what();
    return std::nullopt;
  }
}

void PushEnv::reset() {
  for (int draw = 0; draw < kMaxStartDraws; ++draw) {
    const DatasetScene* from = nullptr;
    int source = -1;
    const std::optional<scene::Scene> drawn = TryDrawStart(&from, &source);
    if (!drawn) continue;
    const scene::Scene& start = *drawn;
    if (shared_->config.skip_solvable_starts && oracle_->Solve(start).solved()) {
      ++skipped_starts_;
      continue;
    }
    start_ = from;
    start_source_ = source;
    pushes_ = 0;
    last_ = PushOutcome{};
    set_scene(start);
    return;
  }
  if (!last_unplaceable_.empty()) {
    throw Error("push env: " + std::to_string(kMaxStartDraws) + " start scenes drawn in a row were solvable or could not be made (" +
                std::to_string(unplaceable_starts_) + " could not be made so far; the last: " + last_unplaceable_ + ")");
  }
  throw Error("push env: " + std::to_string(kMaxStartDraws) + " start scenes drawn in a row were all solvable; " +
              (shared_->config.starts.size() > 1 ? std::string("the start sources make no unsolvable scene")
               : shared_->config.starts.front().generator.empty()
                   ? std::string("the datasets hold no unsolvable scene for this solver")
                   : "the generator '" + shared_->config.starts.front().generator +
                         "' makes no unsolvable scene with " +
                         std::to_string(shared_->config.starts.front().blocks.front()) + " cubes"));
}

void PushEnv::reset_to(const scene::Scene& scene) {
  start_ = nullptr;
  start_source_ = -1;
  generated_seed_ = -1;
  pushes_ = 0;
  last_ = PushOutcome{};
  set_scene(scene);
}

rl::StepResult PushEnv::step(const int* action) {
  const push::PushAction a{action[0], action[1], action[2], action[3]};
  last_ = oracle_->Push(scene_, a, &observation_);
  ++pushes_;
  // after a wall hit the executor has put the scene back; either way scene_after is where we are
  scene_ = last_.push.scene_after;
  observation_ = last_.push.observation_after;
  rl::StepResult r;
  r.reward = last_.reward;
  r.terminated = last_.solvable;
  r.success = last_.solvable;
  r.truncated = !r.terminated && pushes_ >= shared_->config.max_pushes;
  return r;
}

void PushEnv::observe(float* out) const { ObjectsToFloats(observation_.objects, out); }

std::string PushEnv::save_state() const {
  nlohmann::json j;
  std::ostringstream rng;
  rng << rng_;
  j["rng"] = rng.str();
  j["pushes"] = pushes_;
  j["skipped_starts"] = skipped_starts_;
  j["unplaceable_starts"] = unplaceable_starts_;
  j["scene"] = scene::ToJson(scene_);
  j["start"] = start_ ? static_cast<int64_t>(start_ - shared_->scenes.data()) : -1;
  j["generated_seed"] = generated_seed_;
  j["start_source"] = start_source_;
  return j.dump();
}

void PushEnv::load_state(const std::string& state) {
  try {
    const nlohmann::json j = nlohmann::json::parse(state);
    std::istringstream rng(j.at("rng").get<std::string>());
    rng >> rng_;
    if (!rng) throw Error("push env state: bad generator state");
    const int64_t start = j.at("start").get<int64_t>();
    if (start >= static_cast<int64_t>(shared_->scenes.size())) throw Error("push env state: start scene out of range");
    start_ = start < 0 ? nullptr : &shared_->scenes[static_cast<size_t>(start)];
    set_scene(scene::FromJson(j.at("scene"), "push env state"));
    pushes_ = j.at("pushes").get<int>();
    // states saved before generated starts have none
    generated_seed_ = j.value("generated_seed", int64_t{-1});
    start_source_ = j.value("start_source", start < 0 && generated_seed_ < 0 ? -1 : 0);
    if (start_source_ >= static_cast<int>(shared_->config.starts.size())) {
      throw Error("push env state: start source out of range");
    }
    skipped_starts_ = j.at("skipped_starts").get<int>();
    // states saved before unplaceable draws were counted have none
    unplaceable_starts_ = j.value("unplaceable_starts", 0);
    last_ = PushOutcome{};
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("push env state is corrupt: ") + e.what());
  }
}

void RegisterPushEnv() {
  rl::RegisterEnvMaker("push", [](const nlohmann::json& params, const std::string& source) -> rl::EnvFactory {
    const PushEnvConfig config = ParsePushEnvConfig(params, source);
    // the datasets and configs are read once per factory and shared by its environments
    auto shared = std::make_shared<std::shared_ptr<const PushEnvShared>>();
    return [config, shared]() -> std::unique_ptr<rl::Env> {
      if (!*shared) *shared = PushEnvShared::Load(config);
      return std::make_unique<PushEnv>(*shared);
    };
  });
}

}  // namespace pushtamp::pusher
