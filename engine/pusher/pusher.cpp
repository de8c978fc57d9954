#include "engine/pusher/pusher.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/perception/observer.h"
#include "engine/pusher/heuristic_pusher.h"
#include "engine/pusher/learned_pusher.h"
#include "engine/pusher/random_pusher.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::pusher {

PusherGeometry PusherGeometry::Default() {
  PusherGeometry g;
  const scene::GeneratorConfig scene = scene::DefaultGeneratorConfig();
  const perception::ObservationConfig observation = perception::DefaultObservationConfig();
  g.bin = scene.bin;
  g.block_edge_m = scene.block_edge_m;
  g.object_grid = perception::BinInteriorGrid(scene.bin, observation.rows, observation.cols);
  g.push_grid = push::DefaultPushConfig().grid;
  return g;
}

std::string DefaultPolicyPath() { return (AssetRoot() / "models/pusher-5cubes.pt").string(); }

std::unique_ptr<Pusher> MakePusher(const PusherOptions& options, const PusherGeometry& geometry) {
  if (options.kind == "learned") {
    return std::make_unique<LearnedPusher>(options.policy.empty() ? DefaultPolicyPath() : options.policy, geometry,
                                           options.sample);
  }
  if (options.kind == "random") return std::make_unique<RandomPusher>(geometry.push_grid);
  if (options.kind == "heuristic") return std::make_unique<HeuristicPusher>(geometry);
  throw Error("unknown pusher '" + options.kind + "' (expected learned, random or heuristic)");
}

}  // namespace pushtamp::pusher
