#include "engine/push/push_config.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::push {
namespace {

TEST(PushConfig, DefaultGridIsThePapers) {
  const PushConfig c = DefaultPushConfig();
  EXPECT_EQ(c.grid.cells_x, 21);
  EXPECT_EQ(c.grid.cells_y, 31);
  EXPECT_TRUE(c.grid.CellCentre(0, 0).isApprox(Eigen::Vector2d(0.40, -0.15)));
  EXPECT_TRUE(c.grid.CellCentre(20, 30).isApprox(Eigen::Vector2d(0.60, 0.15)));
  EXPECT_NO_THROW(CheckAction(c.grid, {20, 30, 0, 0}));
  EXPECT_THROW(CheckAction(c.grid, {0, 31, 0, 0}), Error);
}

TEST(PushConfig, BadFieldIsNamed) {
  const auto path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_push_bad.json";
  std::ofstream(path) << R"({"grid": {"origin_xy_m": [0.4, -0.15], "cell_m": 0.01, "cells": [21.5, 31]}})";
  try {
    LoadPushConfig(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid.cells"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(PushConfig, TheTransitWallCapIsReadAndMustBePositive) {
  const auto dir = ::pushtamp::testing_support::TestTempDir();
  std::ifstream in(AssetPath("config/push.json"));
  nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["transit_wall_cap_s"], 60.0);
  j["transit_wall_cap_s"] = 7.5;
  std::ofstream(dir / "push_cap.json") << j.dump();
  EXPECT_EQ(LoadPushConfig(dir / "push_cap.json").transit_wall_cap_s, 7.5);
  j["transit_wall_cap_s"] = 0.0;
  std::ofstream(dir / "push_cap_zero.json") << j.dump();
  const std::string error = ::pushtamp::testing_support::ErrorOf([&] { LoadPushConfig(dir / "push_cap_zero.json"); });
  EXPECT_NE(error.find("transit_wall_cap_s"), std::string::npos) << error;
  EXPECT_NE(error.find("push_cap_zero.json"), std::string::npos) << error;
}

}  // namespace
}  // namespace pushtamp::push
