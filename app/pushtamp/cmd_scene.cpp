// pushtamp scene: generate, save and show scenes
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::app {

namespace {

struct SceneArgs {
  std::string generate;
  int blocks = 5;
  unsigned long long seed = 0;
  std::string out;
  std::string show;
  std::string config;
  bool json = false;
};

void PrintBoxRow(const scene::Box& b) {
  const Eigen::Vector3d& p = b.p_WB;
  std::printf("  %-12s  x %7.4f  y %7.4f  z %6.4f  yaw %7.2f deg  size %.3f x %.3f x %.3f\n", b.name.c_str(), p.x(),
              p.y(), p.z(), YawOf(b.q_WB.toRotationMatrix()) * 180.0 / M_PI, b.size_m.x(), b.size_m.y(), b.size_m.z());
}

void PrintScene(const scene::Scene& s) {
  std::printf("bin: centre (%.3f, %.3f), inner %.3f x %.3f m, walls %.3f thick, %.3f tall\n", s.bin.center_xy_m.x(),
              s.bin.center_xy_m.y(), s.bin.inner_size_m.x(), s.bin.inner_size_m.y(), s.bin.wall_thickness_m,
              s.bin.wall_height_m);
  std::printf("walls:\n");
  for (const auto& w : s.walls) PrintBoxRow(w);
  std::printf("blocks (%zu):\n", s.blocks.size());
  for (const auto& b : s.blocks) PrintBoxRow(b);
  std::printf("plate:\n");
  PrintBoxRow(s.plate);
  std::printf("robot start q:");
  for (double q : s.robot.q_rad) std::printf(" %.3f", q);
  std::printf("  fingers %.3f m\n", s.robot.finger_m);
  if (!s.provenance.generator.empty()) {
    std::printf("made by: %s, seed %llu\n", s.provenance.generator.c_str(), s.provenance.seed);
  }
  if (s.provenance.physics_left) {
    const scene::PhysicsLeft& l = *s.provenance.physics_left;
    auto pairs = [](const char* what, const std::vector<std::pair<std::string, std::string>>& v) {
      std::printf("  %-16s", what);
      for (const auto& [a, b] : v) std::printf(" %s-%s", a.c_str(), b.c_str());
      std::printf("%s\n", v.empty() ? " none" : "");
    };
    auto names = [](const char* what, const std::vector<std::string>& v) {
      std::printf("  %-16s", what);
      for (const auto& a : v) std::printf(" %s", a.c_str());
      std::printf("%s\n", v.empty() ? " none" : "");
    };
    std::printf("what physics left%s:\n", l.settled ? "" : " (NOT at rest when the settle stopped)");
    pairs("touching", l.touching);
    names("tilted", l.tilted);
    pairs("resting on", l.resting_on);
    pairs("leaning on wall", l.leaning_on_wall);
    names("uprighted", l.uprighted);
  }
}

void Run(const SceneArgs& a) {
  if (a.generate.empty() == a.show.empty()) throw Error("scene: give exactly one of --generate or --show");
  if (!a.show.empty()) {
    const scene::Scene s = scene::LoadScene(a.show);
    PrintResult(a.json, scene::ToJson(s), [&] { PrintScene(s); });
    return;
  }
  const scene::GeneratorConfig config =
      a.config.empty() ? scene::DefaultGeneratorConfig() : scene::LoadGeneratorConfig(a.config);
  const scene::Scene s = sim::GenerateScene(a.generate, a.blocks, a.seed, config);
  if (!a.out.empty()) scene::SaveScene(s, a.out);
  nlohmann::json result = scene::ToJson(s);
  if (!a.out.empty()) result["written_to"] = a.out;
  PrintResult(a.json, result, [&] {
    PrintScene(s);
    if (!a.out.empty()) std::printf("written to %s\n", a.out.c_str());
  });
}

}  // namespace

void RegisterSceneCommand(CLI::App& app) {
  auto args = std::make_shared<SceneArgs>();
  CLI::App* cmd = app.add_subcommand("scene", "generate a scene (--generate) or show one (--show)");
  cmd->add_option("--generate", args->generate, "generator: uniform, interlock, cluster (cubes side by side) , dropped (cubes released over the bin centre one by one and settled in physics) or authors (the paper's fig. 9 scenes: every cube spawned at once, overlapping, and 0.5 s of physics, never redrawn)");
  cmd->add_option("--blocks", args->blocks, "number of cubes")->check(CLI::Range(0, 16));
  cmd->add_option("--seed", args->seed, "random seed (same seed, same scene)");
  cmd->add_option("--out", args->out, "write the scene json here");
  cmd->add_option("--config", args->config, "generator settings json (default assets/config/scene_defaults.json)");
  cmd->add_option("--show", args->show, "print a scene json file");
  cmd->add_flag("--json", args->json, "print the result as one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
