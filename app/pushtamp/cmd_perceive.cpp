// pushtamp perceive: the real-robot perception on rendered depth. renders a scene's depth as the
// bin camera sees it, adds the sensor noise model, estimates every cube's pose and the binary
// images from that depth alone, and compares with the truth: per-cube errors, cubes missed or
// extra, and whether the solver gives the estimated scene the true scene's verdict
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>

#include <opencv2/core.hpp>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/perception/cube_estimator.h"
#include "engine/perception/images.h"
#include "engine/perception/observer.h"
#include "engine/render/egl_context.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/scene/scene_json.h"
#include "engine/tamp/solver.h"

namespace pushtamp::app {

namespace {

namespace fs = std::filesystem;

struct PerceiveArgs {
  std::string scene;       // one scene file, or
  int scenes = 0;          // this many generated scenes (interlock, uniform and touching in turn)
  std::string generator = "mixed";  // or one generator for every scene
  std::string blocks = "4,8";
  unsigned long long seed = 1;
  std::string noise;       // depth_noise.json
  bool no_noise = false;
  bool verdicts = true;
  double time_limit_s = 0;
  std::string out;
  bool json = false;
};

// a row of two or three cubes touching face to face (each shifted sideways along the shared
// face) near the bin centre at a random yaw, the other cubes where the uniform generator put
// them or, if that is too close, anywhere in the centre region (the uniform generator's gap clear)
scene::Scene TouchingScene(int n, unsigned long long seed, const scene::GeneratorConfig& gen) {
  scene::Scene s = scene::GenerateUniform(n, seed, gen);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double e = gen.block_edge_m;
  const double yaw = (unit(rng) - 0.5) * M_PI / 2.0;
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw)), across(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d c = s.bin.center_xy_m + 0.02 * Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5);
  const int k = std::min(n, 2 + static_cast<int>(unit(rng) * 2.0));
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector2d p = c + (i - 0.5 * (k - 1)) * e * along + 0.8 * (unit(rng) - 0.5) * e * across;
    s.blocks[i].p_WB = Eigen::Vector3d(p.x(), p.y(), 0.5 * e);
    s.blocks[i].q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  }
  // the others one by one; where one finds no room, all of them again (up to 200 times)
  auto clear = [&](int i) {
    for (int j = 0; j < i; ++j) {
      if (scene::FootprintsOverlap(s.blocks[i], s.blocks[j], gen.uniform_min_gap_m)) return false;
    }
    return true;
  };
  bool placed = false;
  for (int restart = 0; restart < 200 && !placed; ++restart) {
    placed = true;
    for (int i = k; i < n && placed; ++i) {
      bool ok = restart == 0 && clear(i);  // first: where the uniform generator put it
      for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
        const Eigen::Vector2d p = s.bin.center_xy_m + Eigen::Vector2d((unit(rng) - 0.5) * (gen.centre_region_m.x() - e),
                                                                      (unit(rng) - 0.5) * (gen.centre_region_m.y() - e));
        s.blocks[i].p_WB = Eigen::Vector3d(p.x(), p.y(), 0.5 * e);
        s.blocks[i].q_WB = Eigen::Quaterniond(Eigen::AngleAxisd((unit(rng) - 0.5) * M_PI / 2.0, Eigen::Vector3d::UnitZ()));
        ok = clear(i);
      }
      placed = ok;
    }
  }
  if (!placed) throw Error("perceive: no room for the cubes beside the touching row (seed " + std::to_string(seed) + ")");
  s.provenance = scene::Provenance{"touching", seed, std::nullopt};
  return s;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double Max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
// nearest rank: the smallest value with at least 95 % of them at or below it
double Percentile95(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  return v[std::max<size_t>(rank, 1) - 1];
}

void Run(const PerceiveArgs& a) {
  if (a.scene.empty() == (a.scenes == 0)) throw Error("perceive: give a scene file or --scenes N (not both)");
  const std::vector<double> range = ParseNumberList(a.blocks, "--blocks");
  if (range.size() != 2 || range[0] < 4 || range[1] < range[0] || range[0] != std::floor(range[0]) ||
      range[1] != std::floor(range[1])) {
    throw Error("perceive: --blocks expects MIN,MAX whole numbers with 4 <= MIN <= MAX");
  }
  const perception::ObservationConfig obs_config = perception::DefaultObservationConfig();
  const perception::DepthNoiseConfig noise =
      a.noise.empty() ? perception::DefaultDepthNoiseConfig() : perception::LoadDepthNoiseConfig(a.noise);
  const scene::GeneratorConfig gen = scene::DefaultGeneratorConfig();
  const perception::CubeEstimatorConfig est = a.noise.empty()
                                                  ? perception::DefaultCubeEstimatorConfig()
                                                  : perception::LoadCubeEstimatorConfig(a.noise, gen.block_edge_m);
  const perception::DepthObservationOptions depth_options = perception::DepthObservationOptionsOf(obs_config);
  std::unique_ptr<tamp::Solver> solver;
  if (a.verdicts) solver = std::make_unique<tamp::Solver>();
  const double limit = solver ? (a.time_limit_s > 0 ? a.time_limit_s : solver->config().time_limit_s) : 0.0;

  const auto context = render::EglContext::Create(render::EglOptions{});
  perception::Observer observer(obs_config);

  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> pos_err, yaw_err, times, l2s;
  int cubes = 0, missed = 0, extra = 0, agree = 0, compared = 0, scenes_all_found = 0;
  const int n_scenes = a.scene.empty() ? a.scenes : 1;
  for (int i = 0; i < n_scenes; ++i) {
    scene::Scene truth;
    if (!a.scene.empty()) {
      truth = scene::LoadScene(a.scene);
    } else {
      const int span = static_cast<int>(range[1] - range[0]) + 1;
      const int n = static_cast<int>(range[0]) + i % span;
      const std::string kind = a.generator != "mixed" ? a.generator : i % 3 == 0 ? "interlock" : i % 3 == 1 ? "uniform" : "touching";
      truth = kind == "touching" ? TouchingScene(n, a.seed + i, gen) : sim::GenerateScene(kind, n, a.seed + i, gen);
    }
    // what the sensor sends: noisy, in millimetres
    const cv::Mat depth_mm = perception::SensorDepthMm(observer.CameraFrame(truth), a.no_noise ? nullptr : &noise, a.seed * 7919 + i);
    scene::Box block = truth.blocks.empty() ? scene::Box{} : truth.blocks.front();
    const perception::SceneEstimate e =
        perception::EstimateScene(depth_mm, obs_config.camera, truth, block, depth_options, est);
    const perception::Observation rendered = observer.Observe(truth);
    const double l2 = perception::ImageDifferenceL2(rendered.objects, e.observation.objects);
    l2s.push_back(l2);
    const perception::CubeMatching m = perception::MatchCubes(truth.blocks, e.cubes.cubes, 0.5 * est.edge_m, &est);
    nlohmann::json per_cube = nlohmann::json::array();
    for (const perception::CubeMatch& c : m.matches) {
      pos_err.push_back(c.position_error_m);
      yaw_err.push_back(c.yaw_error_rad);
      per_cube.push_back({{"cube", truth.blocks[c.truth].name},
                          {"position_error_mm", 1000.0 * c.position_error_m},
                          {"yaw_error_deg", c.yaw_error_rad * 180.0 / M_PI},
                          {"blob_cubes", e.cubes.cubes[c.estimate].blob_cubes},
                          {"level", e.cubes.cubes[c.estimate].level}});
    }
    cubes += static_cast<int>(truth.blocks.size());
    missed += static_cast<int>(m.missed.size());
    extra += static_cast<int>(m.extra.size());
    scenes_all_found += m.missed.empty() && m.extra.empty();
    times.push_back(e.observe_s + e.estimate_s);
    nlohmann::json row = {{"scene", a.scene.empty() ? truth.provenance.generator + " " + std::to_string(truth.blocks.size()) +
                                                          " seed " + std::to_string(truth.provenance.seed)
                                                    : a.scene},
                          {"cubes", truth.blocks.size()},
                          {"estimated", e.cubes.cubes.size()},
                          {"missed", m.missed.size()},
                          {"extra", m.extra.size()},
                          {"per_cube", per_cube},
                          {"objects_l2_vs_render", l2},
                          {"observe_ms", 1000.0 * e.observe_s},
                          {"estimate_ms", 1000.0 * e.estimate_s}};
    if (solver) {
      const tamp::SolveResult vt = solver->solve(truth, limit);
      const tamp::SolveResult ve = solver->solve(e.scene, limit);
      row["verdict_truth"] = tamp::ToString(vt.status);
      row["verdict_estimate"] = tamp::ToString(ve.status);
      ++compared;
      agree += vt.solved() == ve.solved();
    }
    if (!a.out.empty() && !a.scene.empty()) {
      fs::create_directories(a.out);
      const fs::path out(a.out);
      perception::SaveDepthPng16(out / "depth_noisy.png", perception::DepthToMetres(depth_mm));
      perception::SaveBinaryPng(out / "top_mask.png", e.cubes.top_mask);
      perception::SaveBinaryPng(out / "objects.png", e.observation.objects);
      perception::SaveBinaryPng(out / "bin.png", e.observation.bin);
      scene::SaveScene(e.scene, (out / "estimated_scene.json").string());
      row["out"] = a.out;
    }
    rows.push_back(row);
    if (!a.json && n_scenes > 1) {
      std::printf("%3d %-22s cubes %d found %zu missed %zu extra %zu  worst %.2f mm  %s/%s  %.1f ms\n", i,
                  row["scene"].get<std::string>().c_str(), row["cubes"].get<int>(), m.matches.size(), m.missed.size(),
                  m.extra.size(), per_cube.empty() ? 0.0 : Max([&] {
                    std::vector<double> v;
                    for (const auto& c : m.matches) v.push_back(1000.0 * c.position_error_m);
                    return v;
                  }()),
                  row.value("verdict_truth", "-").c_str(), row.value("verdict_estimate", "-").c_str(),
                  1000.0 * (e.observe_s + e.estimate_s));
      std::fflush(stdout);
    }
  }
  const double deg = 180.0 / M_PI;
  nlohmann::json result = {
      {"scenes", n_scenes},
      {"cubes", cubes},
      {"missed", missed},
      {"extra", extra},
      {"scenes_every_cube_found_no_extra", scenes_all_found},
      {"generator", a.scene.empty() ? a.generator : "file"},
      {"position_error_mm",
       {{"median", 1000.0 * Median(pos_err)}, {"p95", 1000.0 * Percentile95(pos_err)}, {"max", 1000.0 * Max(pos_err)}}},
      {"yaw_error_deg", {{"median", deg * Median(yaw_err)}, {"p95", deg * Percentile95(yaw_err)}, {"max", deg * Max(yaw_err)}}},
      {"objects_l2_vs_render", {{"median", Median(l2s)}, {"max", Max(l2s)}}},
      {"depth_to_scene_ms", {{"median", 1000.0 * Median(times)}, {"max", 1000.0 * Max(times)}}},
      {"noise", a.no_noise ? "none" : (a.noise.empty() ? "assets/config/depth_noise.json" : a.noise)},
      {"gl", context->description()},
      {"rows", rows}};
  if (solver) {
    result["verdicts_compared"] = compared;
    result["verdicts_agree"] = agree;
    result["verdict_agreement"] = compared ? static_cast<double>(agree) / compared : 0.0;
  }
  PrintResult(a.json, result, [&] {
    if (n_scenes == 1) {
      for (const auto& c : rows[0]["per_cube"]) {
        std::printf("%-8s position error %.2f mm  yaw error %.2f deg%s\n", c["cube"].get<std::string>().c_str(),
                    c["position_error_mm"].get<double>(), c["yaw_error_deg"].get<double>(),
                    c["blob_cubes"].get<int>() > 1 ? "  (split from a blob)" : "");
      }
      if (solver) {
        std::printf("verdict: true scene %s, estimated scene %s\n", rows[0]["verdict_truth"].get<std::string>().c_str(),
                    rows[0]["verdict_estimate"].get<std::string>().c_str());
      }
    }
    std::printf("%d scene(s), %d cubes: %d missed, %d extra; position error median %.2f mm, 95th percentile %.2f mm, "
                "worst %.2f mm; yaw error median %.2f deg, 95th percentile %.2f deg, worst %.2f deg\n",
                n_scenes, cubes, missed, extra, 1000.0 * Median(pos_err), 1000.0 * Percentile95(pos_err),
                1000.0 * Max(pos_err), deg * Median(yaw_err), deg * Percentile95(yaw_err), deg * Max(yaw_err));
    std::printf("object image vs the rendered one: L2 median %.2f, worst %.2f; depth -> scene %.1f ms median, %.1f ms worst\n",
                Median(l2s), Max(l2s), 1000.0 * Median(times), 1000.0 * Max(times));
    if (solver) std::printf("solver verdicts agree on %d of %d scenes\n", agree, compared);
  });
  // 1: a cube missed or extra
  if (missed || extra) throw ExitStatus{1};
}

}  // namespace

void RegisterPerceiveCommand(CLI::App& app) {
  auto args = std::make_shared<PerceiveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "perceive", "estimate cube poses from a scene's rendered noisy depth; per-cube errors and the solver's verdicts");
  cmd->add_option("scene", args->scene, "scene json (or --scenes)")->check(CLI::ExistingFile);
  cmd->add_option("--scenes", args->scenes, "generate this many scenes: interlock, uniform and touching (a row of 2-3 cubes face to face) in turn")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--generator", args->generator,
                  "generated scenes: mixed (default: interlock, uniform and touching in turn), or every one interlock, "
                  "uniform, touching, dropped, cluster or authors")
      ->check(CLI::IsMember({"mixed", "interlock", "uniform", "touching", "dropped", "cluster", "authors"}));
  cmd->add_option("--blocks", args->blocks, "MIN,MAX cubes of generated scenes (default 4,8)");
  cmd->add_option("--seed", args->seed, "first scene seed and the noise seed (default 1)");
  cmd->add_option("--noise", args->noise, "depth noise and estimator json (default assets/config/depth_noise.json)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-noise", args->no_noise, "the rendered depth as it is");
  cmd->add_flag("!--no-verdicts", args->verdicts, "skip the solver verdict comparison");
  cmd->add_option("--time-limit", args->time_limit_s, "solver seconds (default: tamp.json)")->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "one scene: write depth_noisy.png, top_mask.png, objects.png, bin.png, estimated_scene.json");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
