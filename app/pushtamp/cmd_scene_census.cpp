// pushtamp scene-census: what each generator's scenes hold, per cube count: the share of scenes
// with touching cubes, tilted cubes, a cube resting on another, one leaning on a wall, and the
// histogram of each cube's nearest face-to-face gap (docs/foundation.md)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/plot/plot.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/sim/scene_census.h"

namespace pushtamp::app {

namespace {

struct CensusArgs {
  std::string generators = "uniform,cluster,dropped,authors";
  std::string blocks = "4,5,6,7,8";
  int scenes = 100;
  unsigned long long seed = 0;
  std::string out;
  bool json = false;
};

// the gap histogram's bin edges, millimetres (the last bin is open)
const std::vector<double>& GapEdgesMm() {
  static const std::vector<double> edges = {0, 0.5, 1, 2, 5, 10, 20, 50};
  return edges;
}

std::string BinLabel(size_t i) {
  const auto& e = GapEdgesMm();
  std::ostringstream s;
  if (i + 1 < e.size()) {
    s << e[i] << "-" << e[i + 1];
  } else {
    s << ">=" << e[i];
  }
  return s.str();
}

struct Tally {
  int scenes = 0, touching = 0, tilted = 0, resting_on = 0, leaning = 0, uprighted = 0, unsettled = 0;
  std::vector<int> gap_bins = std::vector<int>(GapEdgesMm().size(), 0);
  int cubes = 0;
};

void Count(const scene::Scene& s, Tally& t) {
  const scene::PhysicsLeft l = s.provenance.physics_left ? *s.provenance.physics_left : sim::Census(s);
  ++t.scenes;
  t.touching += l.touching.empty() ? 0 : 1;
  t.tilted += l.tilted.empty() ? 0 : 1;
  t.resting_on += l.resting_on.empty() ? 0 : 1;
  t.leaning += l.leaning_on_wall.empty() ? 0 : 1;
  t.uprighted += l.uprighted.empty() ? 0 : 1;
  t.unsettled += l.settled ? 0 : 1;
  for (double g : sim::NearestGaps_m(s)) {
    const double mm = g * 1000.0;
    size_t bin = GapEdgesMm().size() - 1;
    for (size_t i = 0; i + 1 < GapEdgesMm().size(); ++i) {
      if (mm < GapEdgesMm()[i + 1]) {
        bin = i;
        break;
      }
    }
    ++t.gap_bins[bin];
    ++t.cubes;
  }
}

void Run(const CensusArgs& a) {
  if (a.out.empty()) throw Error("scene-census: --out is required");
  const std::vector<std::string> generators = ParseWordList(a.generators);
  std::vector<int> counts;
  for (double b : ParseNumberList(a.blocks, "--blocks")) {
    if (b != std::floor(b) || b < 1 || b > 16) throw Error("--blocks: expected whole numbers in [1, 16]");
    counts.push_back(static_cast<int>(b));
  }
  const scene::GeneratorConfig config = scene::DefaultGeneratorConfig();
  std::map<std::pair<std::string, int>, Tally> tallies;
  for (const std::string& g : generators) {
    for (int n : counts) {
      Tally& t = tallies[{g, n}];
      for (int i = 0; i < a.scenes; ++i) Count(sim::GenerateScene(g, n, a.seed + static_cast<unsigned long long>(i), config), t);
      std::fprintf(stderr, "\r[census] %-9s %d cubes: %d scenes", g.c_str(), n, t.scenes);
    }
  }
  std::fprintf(stderr, "\n");

  // census.csv: one row per generator and count; census.json: the same with the histogram
  std::filesystem::create_directories(a.out);
  std::ostringstream csv;
  csv << "generator,cubes,scenes,touching,tilted,resting_on,leaning_on_wall,uprighted,not_at_rest";
  for (size_t i = 0; i < GapEdgesMm().size(); ++i) csv << ",gap_mm_" << BinLabel(i);
  csv << "\n";
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [key, t] : tallies) {
    csv << key.first << "," << key.second << "," << t.scenes << "," << t.touching << "," << t.tilted << ","
        << t.resting_on << "," << t.leaning << "," << t.uprighted << "," << t.unsettled;
    nlohmann::json hist = nlohmann::json::object();
    for (size_t i = 0; i < t.gap_bins.size(); ++i) {
      csv << "," << t.gap_bins[i];
      hist[BinLabel(i)] = t.gap_bins[i];
    }
    csv << "\n";
    rows.push_back({{"generator", key.first}, {"cubes", key.second}, {"scenes", t.scenes},
                    {"share_touching", static_cast<double>(t.touching) / t.scenes},
                    {"share_tilted", static_cast<double>(t.tilted) / t.scenes},
                    {"share_resting_on", static_cast<double>(t.resting_on) / t.scenes},
                    {"share_leaning_on_wall", static_cast<double>(t.leaning) / t.scenes},
                    {"share_uprighted", static_cast<double>(t.uprighted) / t.scenes},
                    {"not_at_rest", t.unsettled}, {"nearest_gap_mm_histogram", hist}, {"cubes_counted", t.cubes}});
  }
  const std::filesystem::path out(a.out);
  WriteTextFileAtomic(out / "census.csv", csv.str());
  const nlohmann::json result = {{"seed", a.seed}, {"scenes", a.scenes}, {"rows", rows}};
  WriteTextFileAtomic(out / "census.json", result.dump(2) + "\n");

  // gaps.png: per count, each generator's share of cubes in each gap bin
  std::vector<plot::Panel> panels;
  const plot::Colour colours[] = {plot::Colour::kBlue, plot::Colour::kRed, plot::Colour::kGreen, plot::Colour::kOrange,
                                  plot::Colour::kPurple, plot::Colour::kGrey};
  for (int n : counts) {
    plot::Panel p{std::to_string(n) + " cubes: nearest face-to-face gap", "gap bin: 0 <0.5 mm, 1 0.5-1, 2 1-2, 3 2-5, 4 5-10, 5 10-20, 6 20-50, 7 >=50",
                  "share of cubes", {}};
    for (size_t gi = 0; gi < generators.size(); ++gi) {
      const Tally& t = tallies[{generators[gi], n}];
      plot::Series s{generators[gi], {}, {}, {}, {}, colours[gi % 6]};
      s.markers = true;
      for (size_t i = 0; i < t.gap_bins.size(); ++i) {
        s.x.push_back(static_cast<double>(i));
        s.y.push_back(t.cubes ? static_cast<double>(t.gap_bins[i]) / t.cubes : 0.0);
      }
      p.series.push_back(s);
    }
    p.y_lo = 0;
    p.y_hi = 1;
    panels.push_back(p);
  }
  plot::SavePng(out / "gaps.png", panels, 2, 1400, 420 * static_cast<int>((counts.size() + 1) / 2));

  PrintResult(a.json, result, [&] {
    std::printf("share of scenes with each case, %d scenes per generator and count (seeds %llu..):\n", a.scenes, a.seed);
    std::printf("%-9s %5s %9s %7s %11s %8s %10s %7s\n", "generator", "cubes", "touching", "tilted", "resting on",
                "leaning", "uprighted", "moving");
    for (const auto& [key, t] : tallies) {
      std::printf("%-9s %5d %9.2f %7.2f %11.2f %8.2f %10.2f %7d\n", key.first.c_str(), key.second,
                  static_cast<double>(t.touching) / t.scenes, static_cast<double>(t.tilted) / t.scenes,
                  static_cast<double>(t.resting_on) / t.scenes, static_cast<double>(t.leaning) / t.scenes,
                  static_cast<double>(t.uprighted) / t.scenes, t.unsettled);
    }
    std::printf("nearest face-to-face gap of each cube, share per bin (mm):\n%-9s %5s", "generator", "cubes");
    for (size_t i = 0; i < GapEdgesMm().size(); ++i) std::printf(" %7s", BinLabel(i).c_str());
    std::printf("\n");
    for (const auto& [key, t] : tallies) {
      std::printf("%-9s %5d", key.first.c_str(), key.second);
      for (int c : t.gap_bins) std::printf(" %7.2f", t.cubes ? static_cast<double>(c) / t.cubes : 0.0);
      std::printf("\n");
    }
    std::printf("written: %s/census.csv, census.json, gaps.png\n", a.out.c_str());
  });
}

}  // namespace

void RegisterSceneCensusCommand(CLI::App& app) {
  auto args = std::make_shared<CensusArgs>();
  CLI::App* cmd = app.add_subcommand("scene-census", "what each generator's scenes hold: touching, tilted, stacked and leaning cubes, nearest gaps");
  cmd->add_option("--generators", args->generators, "comma separated: uniform, interlock, cluster, dropped, authors");
  cmd->add_option("--blocks", args->blocks, "cube counts, e.g. 4,5,6,7,8");
  cmd->add_option("--scenes", args->scenes, "scenes per generator and count")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "first scene seed (scenes use seed, seed + 1, ...)");
  cmd->add_option("--out", args->out, "census.csv, census.json, gaps.png")->required();
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
