add_library(pushtamp_scene
  scene.cpp
  scene_json.cpp
  scene_generators.cpp
  support.cpp
  demo_config.cpp
)
target_link_libraries(pushtamp_scene PUBLIC pushtamp_common nlohmann_json::nlohmann_json)
