# meshes of scene objects through assimp (their convex parts; engine/scene/shape_mesh.h)
find_package(assimp REQUIRED)
add_library(pushtamp_scene
  scene.cpp
  scene_json.cpp
  scene_generators.cpp
  support.cpp
  demo_config.cpp
  shape_mesh.cpp
  object_set.cpp
)
target_link_libraries(pushtamp_scene PUBLIC pushtamp_common nlohmann_json::nlohmann_json PRIVATE assimp::assimp)
