// an outside program on the installed engine: a generated scene, the pusher's observation rendered
// headless, the learned pusher's best push (libtorch, through the installed plugin) and the
// solver's plan, printed as one json line
#include <cstdlib>
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/perception/observer.h"
#include "engine/pusher/pusher.h"
#include "engine/render/egl_context.h"
#include "engine/scene/scene_generators.h"
#include "engine/tamp/solver.h"

int main() {
  using namespace pushtamp;
  try {
    const scene::Scene s = scene::Generate("uniform", 3, 7, scene::DefaultGeneratorConfig());
    const auto context = render::EglContext::Create();
    perception::Observer observer(perception::DefaultObservationConfig());
    const perception::Observation o = observer.Observe(s);
    pusher::PusherOptions options;
    options.kind = "learned";
    const auto pusher = pusher::MakePusher(options, pusher::PusherGeometry::Default());
    const std::vector<pusher::PushProposal> best = pusher->Propose(o.objects, 1);
    const tamp::SolveResult plan = tamp::Solver().solve(s, 30.0);
    const char* plugin = std::getenv("PUSHTAMP_RL_TORCH_PLUGIN");
    nlohmann::json out = {{"asset_root", AssetRoot().string()},
                          {"shader_root", ShaderRoot().string()},
                          {"torch_plugin", plugin ? plugin : ""},
                          {"blocks", s.blocks.size()},
                          {"object_cells", cv::countNonZero(o.objects)},
                          {"pushes", best.size()},
                          {"solved", plan.solved()},
                          {"steps", plan.steps.size()}};
    std::cout << out.dump() << "\n";
    return plan.solved() && !best.empty() ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
