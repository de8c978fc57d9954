#include "ui/script.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"

namespace pushtamp::ui {
namespace {

std::string ParseError(const nlohmann::json& j) {
  try {
    ParseScript(j, "ui.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Script, ParsesEveryAction) {
  const nlohmann::json j = nlohmann::json::parse(R"({"steps": [
    {"do": "load_scene", "path": "s.json"},
    {"do": "generate", "generator": "uniform", "blocks": 4, "seed": 2},
    {"do": "click_cell", "cell": [3, 4]},
    {"do": "click", "widget": "push.execute"},
    {"do": "click", "widget": "viewport.image", "at": [0.5, 0.25], "button": "left"},
    {"do": "execute_push"}, {"do": "undo_push"}, {"do": "step_plan", "count": 2},
    {"do": "key", "key": "ctrl+s"}, {"do": "key", "key": "space"},
    {"do": "drag", "widget": "viewport.image", "from": [0.5, 0.5], "to": [0.6, 0.5], "button": "right"},
    {"do": "wheel", "widget": "viewport.image", "delta": -1},
    {"do": "frames", "count": 3}, {"do": "screenshot", "path": "out.png"},
    {"do": "save_scene", "path": "t.json"}
  ]})");
  const Script s = ParseScript(j, "ui.json");
  ASSERT_EQ(s.steps.size(), 15u);
  EXPECT_EQ(s.steps[2].action, "click_cell");
  EXPECT_EQ(s.steps[2].where, "ui.json: steps[2]");
}

TEST(Script, UnknownActionNamesTheStepAndListsActions) {
  const std::string e = ParseError({{"steps", {{{"do", "frames"}, {"count", 1}}, {{"do", "klick"}}}}});
  EXPECT_NE(e.find("ui.json"), std::string::npos) << e;
  EXPECT_NE(e.find("steps[1].do"), std::string::npos) << e;
  EXPECT_NE(e.find("klick"), std::string::npos) << e;
  EXPECT_NE(e.find("click_cell"), std::string::npos) << e;
}

TEST(Script, FieldsAreChecked) {
  EXPECT_NE(ParseError({{"steps", {{{"do", "click"}}}}}).find("steps[0].widget"), std::string::npos);
  EXPECT_NE(ParseError({{"steps", {{{"do", "click"}, {"widget", 3}}}}}).find("steps[0].widget"), std::string::npos);
  EXPECT_NE(ParseError({{"steps", {{{"do", "execute_push"}, {"cell", {1, 2}}}}}}).find("takes no field 'cell'"),
            std::string::npos);
  EXPECT_NE(ParseError({{"steps", {{{"do", "key"}, {"key", "hyper"}}}}}).find("unknown key 'hyper'"),
            std::string::npos);
  EXPECT_NE(ParseError({{"steps", {{{"do", "click"}, {"widget", "a"}, {"at", {0.5, 1.5}}}}}}).find("steps[0].at"),
            std::string::npos);
  EXPECT_NE(ParseError({{"steps", {{{"do", "click"}, {"widget", "a"}, {"button", "thumb"}}}}}).find("steps[0].button"),
            std::string::npos);
  EXPECT_NE(ParseError({{"nothing", 1}}).find("steps"), std::string::npos);
  EXPECT_NE(ParseError({{"steps", {1}}}).find("steps[0]"), std::string::npos);
}

TEST(Script, MissingFileNamesIt) {
  try {
    LoadScript("/nonexistent/ui_script.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ui_script.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pushtamp::ui
