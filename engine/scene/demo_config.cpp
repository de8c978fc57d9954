#include "engine/scene/demo_config.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::scene {

DemoConfig LoadDemoConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader r(j, "", source);
  DemoConfig c;
  c.generator = r.String("generator");
  if (c.generator != "uniform" && c.generator != "interlock") {
    throw FieldError(source, "generator", "expected \"uniform\" or \"interlock\"");
  }
  const long long blocks = r.Integer("blocks");
  if (blocks < 1 || blocks > 16) throw FieldError(source, "blocks", "expected 1..16");
  c.blocks = static_cast<int>(blocks);
  const long long seed = r.Integer("seed");
  if (seed < 0) throw FieldError(source, "seed", "must not be negative");
  c.seed = static_cast<std::uint64_t>(seed);
  c.settle_s = r.Positive("settle_s");
  if (c.settle_s > 60.0) throw FieldError(source, "settle_s", "expected at most 60 s");
  if (r.Has("budget_s")) c.budget_s = r.Positive("budget_s");
  return c;
}

DemoConfig DefaultDemoConfig() { return LoadDemoConfig(AssetPath("config/demo.json")); }

}  // namespace pushtamp::scene
