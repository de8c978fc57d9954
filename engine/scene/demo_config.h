#pragma once

// assets/config/demo.json: the default scene of `pushtamp demo` and pushtamp-ros-sim (a generator,
// a cube count, a seed and how long it settles) and the demo's planning budget
#include <cstdint>
#include <filesystem>
#include <string>

namespace pushtamp::scene {

struct DemoConfig {
  std::string generator = "interlock";  // "uniform" or "interlock"
  int blocks = 5;                       // 1..16 (the generator may ask for more)
  std::uint64_t seed = 0;
  double settle_s = 1.0;                // simulated seconds, at most 60
  double budget_s = 20.0;               // optional in the file
};

// throws pushtamp::Error naming the file and the field
DemoConfig LoadDemoConfig(const std::filesystem::path& path);
DemoConfig DefaultDemoConfig();  // assets/config/demo.json

}  // namespace pushtamp::scene
